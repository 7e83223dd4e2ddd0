# SPDX-License-Identifier: BSD-3-Clause
"""The report scripts on the committed outputs, as scripts/reproduce runs them (its
arguments), give the committed reports byte for byte: the reports are a function of
mpcal's outputs alone. (The figures and the other reports are checked the same way by
scripts/reproduce leaving `git status` clean.)"""
import os
import subprocess
import sys

from conftest import ROOT


def run(script, *args):
    subprocess.run([sys.executable, os.path.join("scripts", script), *args], cwd=ROOT,
                   check=True)


def committed(path):
    with open(os.path.join(ROOT, path), encoding="utf-8") as f:
        return f.read()


def test_table1_report(tmp_path):
    out = tmp_path / "report.md"
    run("table1_report.py", "--paper", "experiments/data/paper_table1.csv",
        "--fit", "results/table1/fit/fit.json", "--fitted", "results/table1/fitted",
        "--datasheet", "results/table1/datasheet", "--out", str(out))
    assert out.read_text(encoding="utf-8") == committed("results/table1/report.md")


def test_claims_report(tmp_path):
    out = tmp_path / "claims.md"
    run("claims_report.py", "--informativeness", "results/claims/informativeness",
        "--white", "results/convergence/white", "--drift", "results/convergence/drift",
        "--drift-full", "results/drift/full",
        "--allan", "results/convergence/drift_allan_accelerometer",
        "results/convergence/drift_allan_gyroscope",
        "--table2", "experiments/data/paper_table2.csv",
        "--table3", "experiments/data/paper_table3.csv",
        "--rig", "results/rig_errors", "--out", str(out))
    assert out.read_text(encoding="utf-8") == committed("results/claims.md")
