# SPDX-License-Identifier: BSD-3-Clause
"""Tables as the mpcal CLI writes them (CSV, RFC 4180), read into Python values.

Each column becomes one numpy array: int64 when every cell is an integer, float64
when every cell is a number or empty (an empty cell, "not applicable", is NaN), text
otherwise. Numbers are read by Python's float(), which rounds correctly, so a value
is the same double as any exact reader of the CLI's file gets (pandas' own fast
parser is not exact to the last bit, and is not used).
"""

import csv
import io
import re

import numpy as np

_INTEGER = re.compile(r"[+-]?[0-9]+\Z")


def _column(cells):
    if cells and all(_INTEGER.match(c) for c in cells):
        return np.array([int(c) for c in cells], dtype=np.int64)
    try:
        return np.array([float(c) if c != "" else np.nan for c in cells], dtype=np.float64)
    except ValueError:
        return np.array(cells, dtype=object)


def columns(csv_text):
    """The columns of a CSV text, by header name, in order: a dict of numpy arrays."""
    rows = [r for r in csv.reader(io.StringIO(csv_text)) if r and not r[0].startswith("#")]
    if not rows:
        return {}
    header, body = rows[0], rows[1:]
    return {name: _column([row[i] for row in body]) for i, name in enumerate(header)}


def table(csv_text):
    """A pandas DataFrame of columns(csv_text), or the dict itself without pandas."""
    data = columns(csv_text)
    try:
        import pandas
    except ImportError:
        return data
    return pandas.DataFrame(data)
