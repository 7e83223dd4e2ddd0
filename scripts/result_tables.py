"""Reading mpcal's CSV outputs in the report scripts: rows as dicts, an empty cell
as None, numbers printed to three significant digits."""
import csv


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(text):
    return float(text) if text not in ("", None) else None


def fmt(x, digits=3):
    return "–" if x is None else f"{x:.{digits}g}"
