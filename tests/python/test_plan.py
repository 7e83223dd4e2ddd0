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


def test_transition_and_yield_are_the_clis(tmp_path):
    # a fixture changes position by a transition (the remount time is not used), and
    # a yield makes the targets a spec: plan.yaml carries it and the check counts it
    target = "accelerometer.bias<=0.5mg"
    args = ["--rig", "fixture", "--transition-s", 3, "--remount-s", 50, "--yield", 95,
            "--trials", 40]
    run_cli("plan", CONFIGS / "table1.yaml", "--target", target, *args, "--out", tmp_path)
    p = mpcal.plan(table1(), targets=[target], rig="fixture", transition_s=3, remount_s=50,
                   yield_pct=95, trials=40)
    assert p.reached
    assert p.markdown == (tmp_path / "plan.md").read_text()
    assert "transitions of 3 s" in p.markdown
    n = p.best["positions"].shape[0]
    assert p.best["total_s"] == pytest.approx(
        n * p.best["samples_per_position"] / 819.2 + (n - 1) * 3, rel=1e-12)
    # 95 % of sensors within 0.5 mg on each of the three axes: 1-sigma at most
    # 0.5 / z with z = Phi^-1((1 + 0.95^(1/3)) / 2) = 2.388
    assert p.best["bounds"][target] <= 0.5 / 2.388
    assert "spec:" in (tmp_path / "plan.yaml").read_text()
    y = p.yields["accelerometer"]
    assert y["trials"] == 40 and 0 <= y["within"] <= 40
    assert y["interval"][0] <= y["pct"] <= y["interval"][1]
    assert y["pct"] == pytest.approx(100 * y["within"] / 40)


def test_the_turntables_rate_and_senses_are_the_clis(tmp_path):
    # the table at the fastest rate --max-rate-dps allows, one sense or both: the
    # same choice, plan.md and study as the command's
    target = "gyroscope.scale_factor<=300ppm"
    run_cli("plan", CONFIGS / "table1.yaml", "--target", target, "--max-rate-dps", 60,
            "--reverse-s", 1, "--trials", 0, "--out", tmp_path)
    p = mpcal.plan(table1(), targets=[target], max_rate_dps=60, reverse_s=1, trials=0)
    assert p.reached
    assert p.best["turntable_rate_dps"] == pytest.approx(60, rel=1e-12)
    assert p.markdown == (tmp_path / "plan.md").read_text()
    assert "turntable_rate_dps: 60" in (tmp_path / "plan.yaml").read_text()
    assert ("both_directions: true" in p.study_yaml) == p.best["both_senses"]


def test_the_gyroscope_by_hand_is_the_clis(tmp_path):
    # rig="handheld" with a gyroscope target: the gyroscope by integration, the same
    # plan.md and study as the command's; the move by hand replaces the log's motion_s
    # and the total counts the 45 s first rest and one move per transition
    target = "gyroscope.bias<=0.01dps"
    args = ["--rig", "handheld", "--transition-s", 3, "--max-total-s", 200, "--trials", 10]
    run_cli("plan", CONFIGS / "log_imu.yaml", "--target", target, *args, "--out", tmp_path)
    study = mpcal.Study.from_yaml(CONFIGS / "log_imu.yaml")
    p = mpcal.plan(study, targets=[target], rig="handheld", transition_s=3,
                   max_total_s=200, trials=10)
    assert p.reached
    assert p.best["methods"]["gyroscope"] == "integration"
    assert p.markdown == (tmp_path / "plan.md").read_text()
    assert "method: integration" in p.study_yaml and "motion_s: 3" in p.study_yaml
    n = p.best["positions"].shape[0]
    assert p.best["total_s"] == pytest.approx(
        45 + n * p.best["samples_per_position"] / 100 + (n - 1) * 3, rel=1e-12)
    assert 0 < p.best["bounds"][target] <= 0.01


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
        (dict(targets=["accelerometer.bias<=1mg"], yield_pct=100), "--yield 100"),
        (dict(targets=["accelerometer.bias<=1mg"], transition_s=-1), "--transition-s -1"),
        (dict(targets=["gyroscope.bias<=1dps"], max_rate_dps=0), "--max-rate-dps 0"),
        (dict(targets=["gyroscope.bias<=1dps"], reverse_s=-1), "--reverse-s -1"),
    ]:
        with pytest.raises(mpcal.ConfigError, match=match):
            mpcal.plan(table1(), **kwargs)
