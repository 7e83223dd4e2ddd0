# SPDX-License-Identifier: BSD-3-Clause
"""mpcal's output files as Python values: CSV tables as lists of dicts (one per row,
the cells as text), numbers by `num`, manifest.json with its resolved study file
parsed, and the selections of rows the reports make."""
import csv
import json
import os
import shlex

import yaml


def table(path):
    """The rows of a CSV file, each a dict from column name to cell text."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def folder_table(folder, name="summary.csv"):
    """The rows of `name` in an output folder."""
    return table(os.path.join(folder, name))


def num(text):
    """A cell as a float; an empty cell (not applicable) as None."""
    return float(text) if text not in ("", None) else None


def json_file(path):
    with open(path) as f:
        return json.load(f)


def manifest(folder):
    """manifest.json of an output folder."""
    return json_file(os.path.join(folder, "manifest.json"))


def resolved_study(folder):
    """The study file of a run as mpcal resolved it (every --set applied), parsed."""
    return yaml.safe_load(manifest(folder)["config_resolved"])


def overrides(folder):
    """The `--set` values of the command recorded in a folder's manifest, in order."""
    words = shlex.split(manifest(folder)["command"])
    return [words[k + 1] for k, w in enumerate(words[:-1]) if w == "--set"]


def tab_lines(path):
    """A file of tab-separated fields, one record a line (e.g. monte_carlo.txt)."""
    with open(path) as f:
        return [line.rstrip("\n").split("\t") for line in f if line.strip()]


def positions_text(path):
    """The directions of a positions CSV, without its comment lines: what tells two
    orders apart."""
    with open(path) as f:
        return [line for line in f.read().splitlines() if line and not line.startswith("#")]


def where(rows, **cells):
    """The rows whose cells equal the given values (as text)."""
    return [r for r in rows if all(r[k] == v for k, v in cells.items())]


def one(rows, **cells):
    """The one row with the given cells; KeyError naming them when there is none or
    more than one."""
    found = where(rows, **cells)
    if len(found) != 1:
        raise KeyError(f"{len(found)} rows with {cells}")
    return found[0]


def leading_column(rows):
    """The first column of a table: a sweep's swept key."""
    return next(iter(rows[0]))


def distinct(rows, column):
    """The values of a column in the order they first appear."""
    seen = []
    for r in rows:
        if r[column] not in seen:
            seen.append(r[column])
    return seen


def by_samples(rows, sensor, parameter, axis):
    """A sample-size sweep's rows of one parameter, keyed by samples_per_position."""
    return {int(r["samples_per_position"]): r
            for r in where(rows, sensor=sensor, parameter=parameter, axis=axis)}
