# SPDX-License-Identifier: BSD-3-Clause
"""Study.crlb() and Study.run(): the tables of `mpcal crlb --out` and `mpcal run`,
the same columns and the same values to the last bit (both are the CLI's writer's
text, read exactly), with nothing written unless asked."""
import os

import pytest

import mpcal
from conftest import CONFIGS, exact_columns, frame_columns, run_cli

TABLE1 = CONFIGS / "table1.yaml"


def test_crlb_is_crlb_csv(tmp_path):
    # every kind: a sweep's and a set comparison's at every point, led by its columns
    leading = {"convergence": ["samples_per_position"], "position_sets": ["position_set"]}
    for config in [TABLE1, CONFIGS / "rig_pose_error.yaml", CONFIGS / "drift.yaml",
                   CONFIGS / "convergence.yaml", CONFIGS / "position_sets.yaml"]:
        run_cli("crlb", config, "--out", tmp_path / config.stem)
        cli = exact_columns(tmp_path / config.stem / "crlb.csv")
        table = mpcal.Study.from_yaml(config).crlb()
        assert list(table.columns) == list(cli)
        assert frame_columns(table) == cli, config
        for name in leading.get(config.stem, []):
            assert list(table.columns)[0] == name and table[name].nunique() > 1


def test_without_pandas_a_table_is_a_dict_of_numpy_arrays(monkeypatch):
    import sys

    import numpy as np

    study = mpcal.Study.from_yaml(TABLE1)
    frame = study.crlb()
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas fails
    columns = study.crlb()
    assert isinstance(columns, dict) and list(columns) == list(frame.columns)
    assert all(isinstance(v, np.ndarray) for v in columns.values())
    assert np.array_equal(columns["crlb_std"], frame["crlb_std"].to_numpy())
    summary = study.run(trials=4, threads=1, progress=False).summary
    assert isinstance(summary, dict) and summary["trials_ok"].dtype == np.int64


def test_the_table_reader_keeps_types_and_quoted_cells():
    from mpcal import _tables

    text = "sensor,axis,n,value\naccelerometer,x,3,0.5\ngyroscope,y,4,\n"
    columns = _tables.columns(text)
    assert list(columns) == ["sensor", "axis", "n", "value"]
    assert columns["n"].dtype.kind == "i" and list(columns["n"]) == [3, 4]
    assert columns["value"][0] == 0.5 and columns["value"][1] != columns["value"][1]
    assert list(columns["sensor"]) == ["accelerometer", "gyroscope"]
    # a quoted cell with a comma stays one cell (RFC 4180, as the CLI writes it)
    assert list(_tables.columns('a,b\n"x, y",1\n')["a"]) == ["x, y"]


def run_both(tmp_path, config, trials, settings=()):
    """The CLI's run into a folder (2 threads) and the module's in memory (1 thread)
    of the same study; settings: (key, value) pairs, given to the CLI as --set."""
    out = tmp_path / "cli"
    sets = []
    for key, value in settings:
        sets += ["--set", f"{key}={str(value).lower() if isinstance(value, bool) else value}"]
    run_cli("run", config, "--out", out, "--trials", trials, "--threads", 2, *sets)
    study = mpcal.Study.from_yaml(config)
    for key, value in settings:
        study.set(key, value)
    return out, study.run(trials=trials, threads=1, progress=False)


def test_summary_is_summary_csv_bit_for_bit(tmp_path):
    out, result = run_both(tmp_path, TABLE1, 40)
    cli = exact_columns(out / "summary.csv")
    assert list(result.summary.columns) == list(cli)
    assert frame_columns(result.summary) == cli
    assert result.files["summary.csv"] == (out / "summary.csv").read_text()
    assert result.trials_done == 40 and result.failed_fits == 0
    assert result.navigation is None and result.trials is None
    assert result.report.startswith("# ")


def test_every_kind_and_its_trials_and_navigation(tmp_path):
    keep = [("write_trials", True)]
    for config, trials, settings in [
        (CONFIGS / "rig_pose_error.yaml", 12, keep),
        (CONFIGS / "adis16354_population.yaml", 16, keep),
        (CONFIGS / "position_sets.yaml", 10, []),
    ]:
        out, result = run_both(tmp_path / config.stem, config, trials, settings)
        for name, table in [("summary.csv", result.summary),
                            ("trials.csv", result.trials),
                            ("navigation.csv", result.navigation)]:
            if not (out / name).exists():
                assert table is None, (config, name)
                continue
            assert frame_columns(table) == exact_columns(out / name), (config, name)
        if settings:
            assert len(result.trials) > 0
    assert result.summary is not None


def test_nothing_is_written_without_out_and_the_cli_files_with_it(tmp_path):
    before = set(os.listdir(tmp_path))
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        mpcal.Study.from_yaml(TABLE1).run(trials=8, threads=1, progress=False)
    finally:
        os.chdir(cwd)
    assert set(os.listdir(tmp_path)) == before
    for out in [tmp_path / "run", str(tmp_path / "as_text")]:  # a Path or a str
        result = mpcal.Study.from_yaml(TABLE1).run(trials=8, threads=2, progress=False,
                                                   out=out)
        for name in ["summary.csv", "report.md", "manifest.json", "run.json"]:
            assert (tmp_path / out / name).exists(), name
        assert result.files["summary.csv"] == (tmp_path / out / "summary.csv").read_text()


def test_bad_run_arguments_are_config_errors():
    study = mpcal.Study.from_yaml(TABLE1)
    with pytest.raises(mpcal.ConfigError, match=r"run\(trials=0\).*key 'trials'"):
        study.run(trials=0)
    with pytest.raises(mpcal.ConfigError, match=r"run\(trials='x'\): must be an integer"):
        study.run(trials="x")
    for threads in [0, 1025, 1.5, True]:
        with pytest.raises(mpcal.ConfigError, match=r"run\(threads="):
            study.run(trials=4, threads=threads)
