# SPDX-License-Identifier: BSD-3-Clause
"""The README's example of the module (section 'From Python') runs as written, in a
folder of its own, and plots what it says it plots."""
import os
import re

from conftest import ROOT


def test_the_readme_sweep_runs(tmp_path):
    readme = (ROOT / "README.md").read_text()
    section = readme.split("## From Python", 1)[1]
    block = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    assert len(block.strip().splitlines()) <= 16
    code = block.replace("experiments/configs/", str(ROOT / "experiments" / "configs") + "/")
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        scope = {}
        exec(compile(code, "README.md", "exec"), scope)
    finally:
        os.chdir(cwd)
    assert (tmp_path / "rate_sweep.png").stat().st_size > 0
    rms = scope["rms"]
    # a faster table is a larger reference K: the scale factor's error ~ sigma / K
    assert len(rms) == 5 and rms[0] > rms[-1] > 0
