# SPDX-License-Identifier: BSD-3-Clause
"""The tests of the Python module run against the build's module (PYTHONPATH, set
by the CTest in tests/python/CMakeLists.txt) and compare it with the build's CLI
(MPCAL_BINARY): the same study, the same numbers, the same messages."""
import csv
import io
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(os.environ.get("MPCAL_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
CONFIGS = ROOT / "experiments" / "configs"


def mpcal_binary():
    binary = os.environ.get("MPCAL_BINARY")
    if not binary:
        pytest.fail("MPCAL_BINARY is not set: run these tests through ctest")
    return binary


def run_cli(*args, expect=0):
    """Runs the CLI; returns (stdout, stderr), checking its exit status."""
    done = subprocess.run([mpcal_binary(), *map(str, args)], capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == expect, (args, done.returncode, done.stderr)
    return done.stdout, done.stderr


def cli_error(*args):
    """The message of a CLI that exits 2: its 'mpcal: error: ' line, without it."""
    _, err = run_cli(*args, expect=2)
    prefix = "mpcal: error: "
    assert err.startswith(prefix), err
    return err[len(prefix):].rstrip("\n")


def csv_cells(text):
    """A CSV text's rows (comments and blank lines left out) as lists of cells."""
    return [r for r in csv.reader(io.StringIO(text)) if r and not r[0].startswith("#")]


def exact_columns(path_or_text):
    """A CLI table parsed independently of the module: header -> list of values; a
    column of numbers read by float() (exact to the last bit), '' as None; any other
    column as its texts."""
    text = path_or_text.read_text() if isinstance(path_or_text, pathlib.Path) else path_or_text
    rows = csv_cells(text)
    header, body = rows[0], rows[1:]

    def column(cells):
        try:
            return [None if c == "" else float(c) for c in cells]
        except ValueError:
            return cells

    return {name: column([r[i] for r in body]) for i, name in enumerate(header)}


def frame_columns(table):
    """The module's table (DataFrame or dict of arrays) in exact_columns' form."""
    import math

    def value(v):
        if isinstance(v, str):
            return v
        v = float(v)
        return None if math.isnan(v) else v

    names = list(table.columns) if hasattr(table, "columns") else list(table)
    return {n: [value(v) for v in list(table[n])] for n in names}
