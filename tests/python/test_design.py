# SPDX-License-Identifier: BSD-3-Clause
"""mpcal.design: the search of `mpcal design`, the same directions."""
import numpy as np
import pytest

import mpcal
from conftest import csv_cells, run_cli


def test_design_is_the_clis(tmp_path):
    for args, kwargs in [
        (["--positions", 9, "--starts", 3, "--seed", 5], dict(starts=3, seed=5)),
        (["--positions", 12, "--starts", 2, "--criterion", "D", "--method", "mspm",
          "--max-tilt-deg", 100], dict(starts=2, criterion="D", method="mspm",
                                       max_tilt_deg=100)),
        (["--positions", 10, "--reachable", "cube26", "--starts", 2],
         dict(starts=2, reachable="cube26")),
    ]:
        out = tmp_path / "design.csv"
        run_cli("design", *args, "--out", out)
        found = mpcal.design(args[1], **kwargs)
        # the CSV holds each coordinate in its shortest round-trip text
        cli = np.array([[float(c) for c in r] for r in csv_cells(out.read_text())[1:]])
        assert np.array_equal(found.directions, cli), args
        assert csv_cells(found.csv) == csv_cells(out.read_text())
        assert found.rank == 9 and found.a > 0 and found.d > 0
        assert found.evaluations > 0


def test_a_design_is_a_study_s_positions():
    found = mpcal.design(14, starts=2)
    from conftest import CONFIGS

    study = mpcal.Study.from_yaml(CONFIGS / "table1.yaml").set("positions", found.directions)
    assert len(study.crlb()) > 0


def test_bad_design_arguments_are_config_errors():
    for kwargs, match in [(dict(positions=0), "positions 0 must be in"),
                          (dict(positions=9, starts=0), "starts 0 must be in"),
                          (dict(positions=9, criterion="E"), "criterion='E'"),
                          (dict(positions=9, method="spm"), "method='spm'"),
                          (dict(positions=9, max_tilt_deg=0.5), "max_tilt_deg 0.5"),
                          (dict(positions=9, seed=-1), "seed -1"),
                          (dict(positions=3), "no identifiable 3-position design")]:
        with pytest.raises(mpcal.ConfigError, match=match):
            mpcal.design(**kwargs)


def test_a_design_csv_beside_a_study_file_is_found_from_any_folder(tmp_path, monkeypatch):
    folder = tmp_path / "study"
    folder.mkdir()
    found = mpcal.design(12, starts=2)
    (folder / "design.csv").write_text(found.csv)
    from conftest import CONFIGS

    text = (CONFIGS / "table1.yaml").read_text().replace("positions: cube26",
                                                         "positions: design.csv")
    (folder / "study.yaml").write_text(text)
    by_value = mpcal.Study.from_yaml(CONFIGS / "table1.yaml").set("positions",
                                                                  found.directions)
    monkeypatch.chdir(tmp_path)
    for spelling in ["study/study.yaml", str(folder / "study.yaml"),
                     "study/../study/study.yaml"]:
        study = mpcal.Study.from_yaml(spelling)
        assert list(study.crlb()["crlb_std"]) == list(by_value.crlb()["crlb_std"]), spelling
