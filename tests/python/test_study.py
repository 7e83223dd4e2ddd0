# SPDX-License-Identifier: BSD-3-Clause
"""Study: read from a file or a dict, set() by the typed path --set takes, written
back by to_yaml(); every bad key or value a mpcal.ConfigError with the CLI's message."""
import math

import pytest

import mpcal
from conftest import CONFIGS, cli_error

TABLE1 = CONFIGS / "table1.yaml"

MINIMAL = {
    "study": "monte_carlo",
    "name": "minimal",
    "trials": 20,
    "seed": 3,
    "noise_generation": "aggregate",
    "positions": "cube26",
    "samples_per_position": 100,
    "sample_rate_hz": 100.0,
    "accelerometer": {
        "method": "mpm",
        "scale_factor": [5.0e-4, 5.0e-4, 5.0e-4],
        "bias_mg": [2.0, 2.0, 2.0],
        "nonorthogonality_deg": [0.05, 0.05, 0.05],
        "noise": {"white_sigma_mg": 4.7},
    },
}

MINIMAL_YAML = """study: monte_carlo
name: minimal
trials: 20
seed: 3
noise_generation: aggregate
positions: cube26
samples_per_position: 100
sample_rate_hz: 100.0
accelerometer:
  method: mpm
  scale_factor: [5.0e-4, 5.0e-4, 5.0e-4]
  bias_mg: [2.0, 2.0, 2.0]
  nonorthogonality_deg: [0.05, 0.05, 0.05]
  noise:
    white_sigma_mg: 4.7
"""


def test_config_error_is_a_value_error():
    assert issubclass(mpcal.ConfigError, ValueError)
    assert issubclass(mpcal.CalibrationError, RuntimeError)


def test_yaml_round_trip_is_the_identity(tmp_path):
    study = mpcal.Study.from_yaml(TABLE1)
    assert (study.name, study.kind, study.trials, study.seed) == ("table1", "monte_carlo",
                                                                  10000, 1)
    again = tmp_path / "again.yaml"
    again.write_text(study.to_yaml())
    assert mpcal.Study.from_yaml(again) == study
    assert mpcal.Study.from_yaml(str(again)) == study  # a str and a Path alike


def test_from_dict_is_the_file_of_the_same_keys(tmp_path):
    path = tmp_path / "minimal.yaml"
    path.write_text(MINIMAL_YAML)
    assert mpcal.Study.from_dict(MINIMAL) == mpcal.Study.from_yaml(path)
    # numpy values and tuples read as the numbers and lists they hold
    import numpy as np

    d = dict(MINIMAL, trials=np.int64(20), sample_rate_hz=np.float64(100.0))
    d["accelerometer"] = dict(MINIMAL["accelerometer"], bias_mg=np.array([2.0, 2.0, 2.0]),
                              scale_factor=(5.0e-4, 5.0e-4, 5.0e-4))
    assert mpcal.Study.from_dict(d) == mpcal.Study.from_yaml(path)


def test_set_is_the_override_of_the_same_key(tmp_path):
    study = mpcal.Study.from_yaml(TABLE1)
    returned = study.set("gyroscope.turntable_rate_dps", 60)
    assert returned is study
    edited = tmp_path / "edited.yaml"
    edited.write_text(TABLE1.read_text().replace("turntable_rate_dps: 30.0",
                                                 "turntable_rate_dps: 60"))
    assert study == mpcal.Study.from_yaml(edited)
    assert "turntable_rate_dps: 60" in study.to_yaml()
    # a vector, a list of positions, a bool and a text
    study.set("accelerometer.bias_mg", [1.0, -2.5, 3])
    study.set("positions", [[1, 0, 0], [0, 1, 0], [0, 0, 1], [-1, 0, 0], [0, -1, 0],
                            [0, 0, -1], [0.6, 0.8, 0], [0, 0.6, 0.8], [0.8, 0, 0.6]])
    study.set("write_trials", True)
    study.set("name", "edited")
    text = study.to_yaml()
    assert "bias_mg: [1, -2.5, 3]" in text and "write_trials: true" in text
    assert study.name == "edited"


def test_copy_is_independent():
    study = mpcal.Study.from_yaml(TABLE1)
    other = study.copy().set("trials", 5)
    assert (study.trials, other.trials) == (10000, 5)
    assert study != other


def test_a_bad_key_in_a_file_names_the_file_line_and_key_as_the_cli(tmp_path):
    for wrong, line in [("  bias_mgg: [2.0, 2.0, 2.0]\n", 12),
                        ("  bias_mg: [2.0, 2.0]\n", 12),
                        ("  bias_mg: [2.0, 2.0, .inf]\n", 12)]:
        path = tmp_path / "bad.yaml"
        text = MINIMAL_YAML.replace("  bias_mg: [2.0, 2.0, 2.0]\n", wrong)
        path.write_text(text)
        with pytest.raises(mpcal.ConfigError) as error:
            mpcal.Study.from_yaml(path)
        message = str(error.value)
        assert message.startswith(f"{path}:{line}:"), message
        assert "bias_mg" in message
        assert message == cli_error("crlb", path)


def test_a_bad_value_through_set_names_the_key_and_value_as_the_cli():
    cases = [("gyroscope.turntable_rate_dps", -0.0, "-0"),
             ("trials", 0, "0"),
             ("trials", 1.5, "1.5"),
             ("accelerometer.bias_mg", [1, 2], "[1, 2]"),
             ("samples_per_position", "100", "\"100\""),
             ("accelerometer.noise.white_sigma_mg", math.inf, "inf")]
    for key, value, text in cases:
        study = mpcal.Study.from_yaml(TABLE1)
        before = study.to_yaml()
        with pytest.raises(mpcal.ConfigError) as error:
            study.set(key, value)
        message = str(error.value)
        assert f"key '{key}" in message, message
        assert message.startswith(f"{TABLE1}: set('{key}', {value!r}): key "), message
        assert f"value '{text}'" in message, message
        assert study.to_yaml() == before  # unchanged
    # the same value by --set: the same rule and value in the message
    with pytest.raises(mpcal.ConfigError) as error:
        mpcal.Study.from_yaml(TABLE1).set("trials", 0)
    cli = cli_error("crlb", TABLE1, "--set", "trials=0")
    assert str(error.value).split(": key ", 1)[1] == cli.split(": key ", 1)[1]


def test_unknown_keys_name_the_key_in_every_door():
    with pytest.raises(mpcal.ConfigError, match="unknown key 'gyroscope.turntable_rate'"):
        mpcal.Study.from_yaml(TABLE1).set("gyroscope.turntable_rate", 60)
    bad = dict(MINIMAL, accelerometer=dict(MINIMAL["accelerometer"], biass_mg=[1, 2, 3]))
    with pytest.raises(mpcal.ConfigError) as error:
        mpcal.Study.from_dict(bad)
    assert str(error.value).startswith("Study.from_dict: unknown key 'accelerometer.biass_mg'")
    with pytest.raises(mpcal.ConfigError, match="key 'trials'"):
        mpcal.Study.from_dict(dict(MINIMAL, trials=-3))
    missing = {k: v for k, v in MINIMAL.items() if k != "positions"}
    with pytest.raises(mpcal.ConfigError, match="key 'positions': missing"):
        mpcal.Study.from_dict(missing)
    with pytest.raises(mpcal.ConfigError, match="key 'accelerometer'"):
        mpcal.Study.from_dict(dict(MINIMAL, accelerometer={1: 2}))
    with pytest.raises(mpcal.ConfigError, match="key 'seed'"):
        mpcal.Study.from_dict(dict(MINIMAL, seed=object()))
    with pytest.raises(mpcal.ConfigError, match="expected a map"):
        mpcal.Study.from_dict([])  # not a dict at all


def test_a_missing_file_is_a_config_error(tmp_path):
    with pytest.raises(mpcal.ConfigError, match="nowhere.yaml"):
        mpcal.Study.from_yaml(tmp_path / "nowhere.yaml")
    with pytest.raises(mpcal.ConfigError, match="cannot read"):
        mpcal.Study.from_yaml(tmp_path)  # a folder
