# SPDX-License-Identifier: BSD-3-Clause
"""mpcal.calibrate on arrays gives `mpcal calibrate`'s calibration.json numbers on the
same log, and Calibration.apply `mpcal apply`'s readings; mpcal.simulate_log is the
log `mpcal simulate-log` writes. The log is a lab's: raw 16-bit counts, 100 Hz with
+-10 % timestamp jitter, 50 s static first, handheld moves between the poses, plus a
stretch of one move clipped at the ADC rail and one glitch row in a dwell."""
import json
import re

import numpy as np
import pytest

import mpcal
from conftest import CONFIGS, csv_cells, run_cli

HANDHELD = CONFIGS / "log_handheld.yaml"
SEED = 11
RAIL = 65535


@pytest.fixture(scope="module")
def lab_log(tmp_path_factory):
    """The simulated log with a rail-clipped move and a glitch: (path, t, acc, gyro),
    made once for the tests of this file (none changes it)."""
    tmp_path = tmp_path_factory.mktemp("lab_log")
    path = tmp_path / "imu.csv"
    run_cli("simulate-log", HANDHELD, "--out", path, "--seed", SEED)
    truth = json.loads((tmp_path / "imu.truth.json").read_text())
    lines = path.read_text().splitlines(keepends=True)
    first_row = next(i for i, line in enumerate(lines) if line[0].isdigit() or line[0] == "-")
    moving = next(s for s in truth["segments"] if s["kind"] == "moving")
    dwell = [s for s in truth["segments"] if s["kind"] == "static"][5]

    def edit(row, column, value):
        cells = lines[first_row + row].rstrip("\n").split(",")
        cells[column] = str(value)
        lines[first_row + row] = ",".join(cells) + "\n"

    for row in range(moving["begin"] + 40, moving["begin"] + 60):
        edit(row, 3, RAIL)  # az clipped while the hand swings the sensor
    edit((dwell["begin"] + dwell["end"]) // 2, 1, RAIL)  # one glitch row
    path.write_text("".join(lines))
    rows = np.array([[float(c) for c in r] for r in csv_cells(path.read_text())[1:]])
    return path, rows[:, 0], rows[:, 1:4], rows[:, 4:7]


def same_numbers(python_json, cli_json, keys):
    for key in keys:
        assert python_json[key] == cli_json[key], key


def test_accelerometer_calibration_is_the_clis(tmp_path, lab_log):
    path, t, acc, _ = lab_log
    run_cli("calibrate", path, "--sensor", "accelerometer", "--units", "counts",
            "--trials", 0, "--out", tmp_path / "cal")
    cli = json.loads((tmp_path / "cal" / "calibration.json").read_text())
    cal = mpcal.calibrate(t, acc, units="counts")
    assert cal.sensor == "accelerometer"
    # calibration.json holds every double in its shortest round-trip text: equal
    # numbers are equal bits
    same_numbers(cal.json, cli, ["parameters", "standard_deviation",
                                 "standard_deviation_a_priori", "covariance",
                                 "correction", "units", "method"])
    assert np.array_equal(cal.covariance, np.array(cli["covariance"]))
    assert cal.covariance.shape == (9, 9)
    assert any("glitch" in note for note in cal.notes), cal.notes
    # a note names the row as its line: the log file's line there, the array's row
    # (from 1) here; the rest is the same text
    strip = lambda notes: [re.sub(r"^line [0-9]+ ", "", n) for n in notes]
    assert strip(cal.notes) == strip(cli["log_notes"])
    row = int(re.match(r"line ([0-9]+) ", next(n for n in cal.notes if "glitch" in n))[1])
    assert acc[row - 1, 0] == RAIL
    # apply: `mpcal apply` prints %.9g, so the two agree to half a unit of the 9th
    # significant digit
    run_cli("apply", tmp_path / "cal" / "calibration.json", path, "--out",
            tmp_path / "applied.csv")
    applied = np.array([[float(c) for c in r[1:4]]
                        for r in csv_cells((tmp_path / "applied.csv").read_text())[1:]])
    mine = cal.apply(acc)
    assert mine.shape == acc.shape
    np.testing.assert_allclose(mine, applied, rtol=5e-9, atol=0)
    assert json.loads(cal.to_json()) == cal.json


def test_imu_calibration_is_the_clis(tmp_path, lab_log):
    path, t, acc, gyro = lab_log
    run_cli("calibrate", path, "--sensor", "imu", "--units", "counts", "--nominal-scale",
            300, "--gyro-nominal-scale", 100, "--trials", 0, "--out", tmp_path / "cal")
    cli = json.loads((tmp_path / "cal" / "calibration.json").read_text())
    cal = mpcal.calibrate(t, acc, gyro, units="counts", nominal_scale=300,
                          gyro_nominal_scale=[100, 100, 100])
    assert cal.sensor == "imu"
    for sensor in ["accelerometer", "gyroscope"]:
        same_numbers(cal.json[sensor], cli[sensor],
                     ["parameters", "standard_deviation", "covariance", "correction"])
    assert cal.json["gyroscope"]["time_offset"] == cli["gyroscope"]["time_offset"]
    acc_cov, gyro_cov = cal.covariance
    assert acc_cov.shape == (9, 9) and gyro_cov.shape == (12, 12)
    acc_si, gyro_si = cal.apply(acc, gyro)
    assert acc_si.shape == gyro_si.shape == acc.shape
    # --gyro-time-offset: a known delay is applied as given, as the CLI does
    run_cli("calibrate", path, "--sensor", "imu", "--units", "counts", "--nominal-scale",
            300, "--gyro-nominal-scale", 100, "--gyro-time-offset", "0.02", "--trials", 0,
            "--out", tmp_path / "late")
    late_cli = json.loads((tmp_path / "late" / "calibration.json").read_text())
    late = mpcal.calibrate(t, acc, gyro, units="counts", nominal_scale=300,
                           gyro_nominal_scale=100, gyro_time_offset=0.02)
    assert late.json["gyroscope"]["time_offset"]["applied_s"] == 0.02
    same_numbers(late.json["gyroscope"], late_cli["gyroscope"],
                 ["parameters", "time_offset"])
    with pytest.raises(mpcal.ConfigError, match="--gyro-time-offset 'later'"):
        mpcal.calibrate(t, acc, gyro, units="counts", nominal_scale=300,
                        gyro_nominal_scale=100, gyro_time_offset="later")
    # --latitude-deg: the Earth's rate modelled, the same numbers as the CLI's
    run_cli("calibrate", path, "--sensor", "imu", "--units", "counts", "--nominal-scale",
            300, "--gyro-nominal-scale", 100, "--latitude-deg", 48, "--trials", 0,
            "--out", tmp_path / "earth")
    earth_cli = json.loads((tmp_path / "earth" / "calibration.json").read_text())
    earth = mpcal.calibrate(t, acc, gyro, units="counts", nominal_scale=300,
                            gyro_nominal_scale=100, latitude_deg=48)
    assert earth.json["gyroscope"]["earth_rate"]["latitude_deg"] == pytest.approx(48)
    same_numbers(earth.json["gyroscope"], earth_cli["gyroscope"],
                 ["parameters", "earth_rate"])
    with pytest.raises(mpcal.ConfigError, match="--latitude-deg needs --gyro-bias all-rests"):
        mpcal.calibrate(t, acc, gyro, units="counts", nominal_scale=300,
                        gyro_nominal_scale=100, latitude_deg=48, gyro_bias="initial-rest")


def test_bad_arguments_name_the_argument_or_the_flag(lab_log):
    _, t, acc, _ = lab_log
    with pytest.raises(mpcal.ConfigError, match="units='furlongs': must be one of counts"):
        mpcal.calibrate(t, acc, units="furlongs")
    with pytest.raises(mpcal.ConfigError, match="--gravity-mps2"):
        mpcal.calibrate(t, acc, gravity_mps2=-9.8)
    with pytest.raises(mpcal.ConfigError, match=r"acc must have the shape \(n, 3\)"):
        mpcal.calibrate(t, acc[:, :2])
    with pytest.raises(mpcal.ConfigError, match=r"acc must have the shape"):
        mpcal.calibrate(t[:-1], acc)
    backwards = t.copy()
    backwards[100] = backwards[99]
    with pytest.raises(mpcal.ConfigError, match=r"t\[100\] must be finite and greater"):
        mpcal.calibrate(backwards, acc)
    broken = acc.copy()
    broken[7, 1] = np.nan
    with pytest.raises(mpcal.ConfigError, match=r"acc\[7, 1\] is not a finite number"):
        mpcal.calibrate(t, broken)
    with pytest.raises(mpcal.ConfigError, match="needs the gyro readings"):
        mpcal.calibrate(t, acc, sensor="imu", nominal_scale=300, gyro_nominal_scale=100)
    with pytest.raises(mpcal.ConfigError, match="nominal_scale takes one value or three"):
        mpcal.calibrate(t, acc, nominal_scale=[1, 2])
    still = np.tile(acc[:1], (len(t), 1))  # a sensor that never moved
    with pytest.raises((mpcal.ConfigError, mpcal.CalibrationError)):
        mpcal.calibrate(t, still)


def test_simulate_log_is_the_clis_log(tmp_path):
    path = tmp_path / "sim.csv"
    run_cli("simulate-log", HANDHELD, "--out", path, "--seed", SEED)
    log = mpcal.simulate_log(mpcal.Study.from_yaml(HANDHELD), seed=SEED)
    # the same text after the first comment (which names the command that made it)
    assert log.text.split("\n", 1)[1] == path.read_text().split("\n", 1)[1]
    rows = np.array([[float(c) for c in r] for r in csv_cells(path.read_text())[1:]])
    assert np.array_equal(log.t, rows[:, 0])
    assert np.array_equal(log.acc, rows[:, 1:4]) and np.array_equal(log.gyro, rows[:, 4:7])
    assert log.truth["seed"] == SEED and log.truth["units"] == "counts"
    assert log.truth["samples"] == len(log.t)
    other = mpcal.simulate_log(mpcal.Study.from_yaml(HANDHELD))  # the study's seed 7
    assert not np.array_equal(other.acc, log.acc)
    with pytest.raises(mpcal.ConfigError, match="seed"):
        mpcal.simulate_log(mpcal.Study.from_yaml(HANDHELD), seed=2**32)
