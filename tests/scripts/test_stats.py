# SPDX-License-Identifier: BSD-3-Clause
"""mpcal_results.stats, against values worked by hand or by an independent route."""
import math
import random

import pytest

from mpcal_results import stats


def test_z95_is_the_normal_quantile():
    # Phi(1.959963984540054) = 0.975 (the C++ side's kZ95, number_format.h).
    assert stats.Z95 == pytest.approx(1.959963984540054, abs=1e-15)
    assert 0.5 * math.erfc(-stats.Z95 / math.sqrt(2)) == pytest.approx(0.975, abs=1e-15)


def test_mean_standard_error_and_z():
    assert stats.mean([1, 2, 6]) == 3
    assert stats.standard_error(2.0, 400) == 0.1
    assert stats.z_of_mean(0.25, 2.0, 400) == pytest.approx(2.5, rel=1e-15)


def test_stouffer_sums_and_scales_by_the_root_of_k():
    assert stats.stouffer([1.0, 2.0, 3.0]) == pytest.approx(6 / math.sqrt(3), rel=1e-15)
    assert stats.stouffer([2.5]) == 2.5
    assert stats.stouffer(z for z in (1.0, -1.0)) == 0.0


def test_stouffer_of_null_z_scores_is_standard_normal():
    # 4000 combinations of 9 independent N(0, 1) scores (seed fixed): mean within
    # 5 SE (5 / sqrt(4000) = 0.079) of 0, variance within 5 SE (5 sqrt(2 / 3999)
    # = 0.11) of 1.
    rng = random.Random(11)
    combined = [stats.stouffer(rng.gauss(0, 1) for _ in range(9)) for _ in range(4000)]
    m = stats.mean(combined)
    v = stats.mean((z - m) ** 2 for z in combined)
    assert abs(m) < 5 / math.sqrt(4000)
    assert abs(v - 1) < 5 * math.sqrt(2 / 3999)


def test_mean_with_standard_error_of_three_axes():
    mean, se = stats.mean_with_standard_error([1e-6, 2e-6, 3e-6], [4e-5, 4e-5, 4e-5],
                                              [4000, 4000, 4000])
    assert mean == pytest.approx(2e-6, rel=1e-12)
    # Each SE is 4e-5 / sqrt(4000); the mean of three has 1/sqrt(3) of one.
    assert se == pytest.approx(4e-5 / math.sqrt(4000) / math.sqrt(3), rel=1e-12)


def test_the_log_standard_error_of_a_symmetric_log_interval():
    # x in [e^-1.96 s, e^1.96 s] times x: the SE of log x is s.
    s = 0.05
    low, high = 10 * math.exp(-stats.Z95 * s), 10 * math.exp(stats.Z95 * s)
    assert stats.log_se_of_interval(low, high) == pytest.approx(s, rel=1e-12)


def test_a_ratio_with_its_interval():
    # a and b with log SEs 0.03 and 0.04: the log ratio's SE is 0.05.
    a, b = 8.0, 6.0
    a_lo, a_hi = a * math.exp(-stats.Z95 * 0.03), a * math.exp(stats.Z95 * 0.03)
    b_lo, b_hi = b * math.exp(-stats.Z95 * 0.04), b * math.exp(stats.Z95 * 0.04)
    ratio, lo, hi = stats.ratio_with_interval(a, a_lo, a_hi, b, b_lo, b_hi)
    assert ratio == 0.75
    assert lo == pytest.approx(0.75 * math.exp(-stats.Z95 * 0.05), rel=1e-12)
    assert hi == pytest.approx(0.75 * math.exp(stats.Z95 * 0.05), rel=1e-12)
    assert lo < ratio < hi


def test_the_log_standard_error_of_a_printed_rms():
    # Rounding to 0.1 of 8.1: a uniform error of SD 0.1 / sqrt(12), relative / 8.1.
    assert stats.log_se_of_printed(8.1, 0.1) == pytest.approx(0.1 / math.sqrt(12) / 8.1,
                                                              rel=1e-12)
    # An RMS over M trials adds 1 / (2 M) to the variance of its log.
    assert stats.log_se_of_printed(8.1, 0.1, 50) == pytest.approx(
        math.sqrt((0.1 / 8.1) ** 2 / 12 + 0.01), rel=1e-12)


def test_the_allan_minimum_of_one_axis():
    rows = [{"axis": "x", "tau_s": "1", "deviation": "3"},
            {"axis": "x", "tau_s": "10", "deviation": "1"},
            {"axis": "y", "tau_s": "5", "deviation": "0.5"},
            {"axis": "x", "tau_s": "100", "deviation": "2"}]
    assert stats.allan_minimum(rows)["tau_s"] == "10"
    assert stats.allan_minimum(rows, "y")["tau_s"] == "5"
