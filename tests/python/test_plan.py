# SPDX-License-Identifier: BSD-3-Clause
"""mpcal.plan: the search and check of `mpcal plan`, the same files."""
import pytest

import mpcal
from conftest import CONFIGS, run_cli

def table1():
    return mpcal.Study.from_yaml(CONFIGS / "table1.yaml")


def test_plan_is_the_clis(tmp_path):
    limits = {"accelerometer.nonorthogonality<=0.01deg": 0.01, "gyroscope.bias.y<=0.02dps": 0.02}
    targets = list(limits)
    args = ["--max-tilt-deg", 120, "--remount-s", 4, "--trials", 30]
    flags = [a for t in targets for a in ("--target", t)]
    run_cli("plan", CONFIGS / "table1.yaml", *flags, *args, "--out", tmp_path)
    p = mpcal.plan(table1(), targets=targets, max_tilt_deg=120, remount_s=4, trials=30,
                   threads=2)
    assert p.reached
    def body(yaml):  # the study, without the comment of how it was made
        return [line for line in yaml.splitlines() if not line.startswith("#")]

    assert body(p.study_yaml) == body((tmp_path / "plan.yaml").read_text())
    assert body(p.study.to_yaml()) == body(p.study_yaml)
    assert p.markdown == (tmp_path / "plan.md").read_text()
    assert p.positions_csv == (tmp_path / "positions.csv").read_text()
    assert p.best["positions"].shape[1] == 3
    assert (p.best["positions"][:, 2] >= -0.5).all()  # cos 120 deg
    for t in targets:
        assert 0 < p.best["bounds"][t] <= limits[t]
        assert p.checks[t]["fits"] == 30
    assert all(a["total_s"] >= p.best["total_s"] for a in p.alternatives)


def test_a_target_out_of_reach_is_reported_not_raised():
    p = mpcal.plan(table1(), targets=["accelerometer.bias<=0.0001mg"], max_total_s=600,
                   trials=0)
    assert not p.reached and p.best is None and p.study is None
    assert p.closest["accelerometer.bias<=0.0001mg"] > 0.0001
    assert "no plan meets the targets" in p.text
    _, err = run_cli("plan", CONFIGS / "table1.yaml", "--target",
                     "accelerometer.bias<=0.0001mg", "--max-total-s", 600, expect=1)
    assert "accelerometer.bias<=0.0001mg: not met" in err


def test_bad_plan_arguments_are_config_errors():
    for kwargs, match in [
        (dict(targets=["accelerometer.bais<=1mg"]), "did you mean 'accelerometer.bias'"),
        (dict(targets=["gyroscope.bias<=1mg"]), "not a number with a unit"),
        (dict(targets=["accelerometer.bias<=1mg"], rig="bench"), "rig='bench'"),
        (dict(targets=["accelerometer.bias<=1mg"], trials=-1), "trials -1"),
        (dict(targets=[]), "at least one --target"),
    ]:
        with pytest.raises(mpcal.ConfigError, match=match):
            mpcal.plan(table1(), **kwargs)
