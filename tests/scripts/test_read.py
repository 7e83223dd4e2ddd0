# SPDX-License-Identifier: BSD-3-Clause
"""mpcal_results.read: the one reader of mpcal's outputs."""
import json

import pytest

from mpcal_results import read


def write(path, text):
    path.write_text(text)
    return path


def test_a_table_is_its_rows_as_dicts_of_text(tmp_path):
    rows = read.table(write(tmp_path / "t.csv", "a,b\n1,\n,x y\n"))
    assert rows == [{"a": "1", "b": ""}, {"a": "", "b": "x y"}]


def test_an_empty_cell_is_none_and_a_number_a_float():
    assert read.num("") is None
    assert read.num(None) is None
    assert read.num("1e-3") == 1e-3
    assert read.num("-0") == 0.0


def test_a_folder_table_defaults_to_summary_csv(tmp_path):
    write(tmp_path / "summary.csv", "sensor\ngyroscope\n")
    write(tmp_path / "other.csv", "k\nv\n")
    assert read.folder_table(tmp_path) == [{"sensor": "gyroscope"}]
    assert read.folder_table(tmp_path, "other.csv") == [{"k": "v"}]


def test_the_manifest_its_resolved_study_and_its_overrides(tmp_path):
    command = ("mpcal run 'a study.yaml' --out x --set a.b=1 --set "
               "'positions=[[1,0,0],[0,1,0]]' --no-progress --set c=2")
    (tmp_path / "manifest.json").write_text(json.dumps({
        "command": command,
        "config_resolved": "study: monte_carlo\nsample_rate_hz: 819.2\ngyroscope:\n"
                           "  noise:\n    white_sigma_dps: 0.60\n"}))
    assert read.manifest(tmp_path)["command"] == command
    study = read.resolved_study(tmp_path)
    assert study["sample_rate_hz"] == 819.2
    assert study["gyroscope"]["noise"]["white_sigma_dps"] == 0.6
    assert read.overrides(tmp_path) == ["a.b=1", "positions=[[1,0,0],[0,1,0]]", "c=2"]


def test_tab_lines_and_positions_text(tmp_path):
    lines = read.tab_lines(write(tmp_path / "m.txt", "positions=a\tn=1\tthe label, with a comma\n\n"))
    assert lines == [["positions=a", "n=1", "the label, with a comma"]]
    csv = write(tmp_path / "p.csv", "# how it was made\nx,y,z\n1,0,0\n-0,1,0\n")
    assert read.positions_text(csv) == ["x,y,z", "1,0,0", "-0,1,0"]


ROWS = [{"key": "0", "method": "spm", "v": "1"}, {"key": "0", "method": "mpm", "v": "2"},
        {"key": "10", "method": "spm", "v": "3"}]


def test_where_one_distinct_and_the_leading_column():
    assert read.where(ROWS, key="0") == ROWS[:2]
    assert read.where(ROWS, key="0", method="mpm") == [ROWS[1]]
    assert read.one(ROWS, key="10")["v"] == "3"
    with pytest.raises(KeyError):
        read.one(ROWS, key="0")
    with pytest.raises(KeyError):
        read.one(ROWS, key="99")
    assert read.distinct(ROWS, "key") == ["0", "10"]
    assert read.leading_column(ROWS) == "key"


def test_by_samples_keys_a_parameters_rows_by_n():
    rows = [{"sensor": "gyroscope", "parameter": "bias", "axis": "x",
             "samples_per_position": n} for n in ("100", "1000")]
    rows.append({"sensor": "accelerometer", "parameter": "bias", "axis": "x",
                 "samples_per_position": "100"})
    assert list(read.by_samples(rows, "gyroscope", "bias", "x")) == [100, 1000]
