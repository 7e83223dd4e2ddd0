# SPDX-License-Identifier: BSD-3-Clause
"""scripts/plot_allan.py: its model is noise.csv's (allan_fit.h (F)), and it draws
allan.png from an `mpcal allan` folder."""
import math
import os
import shutil
import subprocess
import sys

from conftest import ROOT

import plot_allan


def test_the_terms_are_the_fitted_model():
    c = {"white_noise_N": 0.5, "bias_instability_B": 0.0, "rate_random_walk_K": 0.0}
    assert math.sqrt(sum(plot_allan.terms(c, 4.0))) == 0.25  # N / sqrt(tau), exact
    c = {"white_noise_N": 0.0, "bias_instability_B": 1.0, "rate_random_walk_K": 0.0}
    # The flicker floor is 0.664 B [IEEE952]: sqrt(2 ln 2 / pi) = 0.66428...
    assert abs(math.sqrt(sum(plot_allan.terms(c, 123.0))) - 0.66428) < 1e-5
    c = {"white_noise_N": 0.0, "bias_instability_B": 0.0, "rate_random_walk_K": 3.0}
    assert abs(sum(plot_allan.terms(c, 3.0)) - 9.0) < 1e-15  # K^2 tau / 3


def test_it_draws_allan_png(tmp_path):
    folder = tmp_path / "allan"
    shutil.copytree(os.path.join(ROOT, "results/convergence/drift_allan_accelerometer"),
                    folder)
    subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "plot_allan.py"),
                    str(folder)], check=True)
    assert (folder / "allan.png").stat().st_size > 10_000
