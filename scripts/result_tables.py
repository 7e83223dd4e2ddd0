"""Reading mpcal's CSV outputs in the report scripts: rows as dicts, an empty cell
as None, numbers printed to three significant digits; and running mpcal with every
command recorded for the report."""
import csv
import subprocess


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(text):
    return float(text) if text not in ("", None) else None


def fmt(x, digits=3):
    return "–" if x is None else f"{x:.{digits}g}"


class Mpcal:
    """`mpcal run CONFIG --out OUT --set ...`, each command kept for the report."""

    def __init__(self, binary, config):
        self.binary, self.config, self.commands = binary, config, []

    def run(self, out, sets):
        args = [self.binary, "run", self.config, "--out", out]
        for kv in sets:
            args += ["--set", kv]
        subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
        self.commands.append(" ".join(args))
