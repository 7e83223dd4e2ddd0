# SPDX-License-Identifier: BSD-3-Clause
"""mpcal_results.verdicts: each verdict on both sides of its threshold."""
import math

import pytest

from mpcal_results import stats, verdicts


def interval(x, log_se):
    return x * math.exp(-stats.Z95 * log_se), x * math.exp(stats.Z95 * log_se)


def test_a_cell_agrees_within_one_point_nine_six_combined_standard_errors():
    # Ours 8.0 with a log SE of 0.03; the paper's 8.1 printed to 0.1 with M = 100:
    # its log variance (0.1 / 8.1)^2 / 12 + 1 / 200.
    se = math.hypot(0.03, math.sqrt((0.1 / 8.1) ** 2 / 12 + 0.005))
    label, z = verdicts.cell_agreement(8.1, 8.0, *interval(8.0, 0.03), 100)
    assert label == "agrees"
    assert z == pytest.approx(math.log(8.1 / 8.0) / se, rel=1e-12)
    label, z = verdicts.cell_agreement(12.0, 8.0, *interval(8.0, 0.03), 100)
    assert (label, z > stats.Z95) == ("paper higher", True)
    label, z = verdicts.cell_agreement(5.0, 8.0, *interval(8.0, 0.03), 100)
    assert (label, z < -stats.Z95) == ("paper lower", True)
    assert verdicts.cell_agreement(8.1, None, None, None, 100) == ("–", None)


def test_tally_counts_each_verdict_sorted():
    assert verdicts.tally(["agrees", "paper lower", "agrees"]) == "2 agrees, 1 paper lower"
    assert verdicts.tally([]) == ""


def test_the_bias_pattern_of_small_and_large_samples():
    assert verdicts.bias_pattern(3.5, 1.0) == "a bias at small N, gone at large N"
    assert verdicts.bias_pattern(-3.5, -1.9) == "a bias at small N, gone at large N"
    assert verdicts.bias_pattern(3.0, 0.0) == "no bias resolved at small N"
    assert verdicts.bias_pattern(-1.0, 5.0) == "no bias resolved at small N"
    assert verdicts.bias_pattern(3.5, 2.0) == "bias at both ends"


def test_improvement_and_the_flat_bound():
    assert verdicts.still_improves(0.99)
    assert not verdicts.still_improves(1.0)
    assert verdicts.bound_is_flat(0.9001)
    assert not verdicts.bound_is_flat(0.9)
    assert not verdicts.bound_is_flat(math.sqrt(7000 / 20000))  # white noise: 0.59


def test_where_the_plateau_lies():
    assert verdicts.plateau_origin([]) is None
    assert verdicts.plateau_origin([True, True]) == "data"
    assert verdicts.plateau_origin([False, False]) == "estimator"
    assert verdicts.plateau_origin([True, False]) == "mixed"
    assert verdicts.plateau_origin(x for x in (True,)) == "data"


def test_an_error_that_grows_beyond_the_bound():
    assert verdicts.grows_beyond_the_bound(1.27, 1.04)
    assert not verdicts.grows_beyond_the_bound(1.03, 1.0)
    assert not verdicts.grows_beyond_the_bound(1.05, 1.0)


def test_the_specification():
    assert verdicts.spec_z(3.0, 1.0, 0.5) == 4.0
    assert verdicts.outside_spec(-2.01)
    assert not verdicts.outside_spec(2.0)


def test_the_first_value_where_one_curve_exceeds_another():
    a = {0: 1.0, 1: 2.0, 2: 4.0, 3: None}
    b = {0: 2.0, 1: 2.0, 2: 3.0, 3: 1.0}
    assert verdicts.first_exceeding([0, 1, 2, 3], a.get, b.get) == 2
    assert verdicts.first_exceeding([0, 1], a.get, b.get) is None
    assert verdicts.first_exceeding([3], a.get, b.get) is None  # a missing value


def test_the_first_value_that_degrades_by_more_than_ten_percent():
    rms = {0: 10.0, 1: 10.9, 2: 11.0, 3: 11.1, 4: 20.0}
    assert verdicts.degrades_from([0, 1, 2, 3, 4], rms.get) == 3
    assert verdicts.degrades_from([0, 1, 2], rms.get) is None
    assert verdicts.degrades_from([0, 1], rms.get, growth=0.05) == 1


def test_consistent_with_zero_below_three():
    assert verdicts.consistent_with_zero(-2.99)
    assert not verdicts.consistent_with_zero(3.0)


def test_where_one_method_is_better_and_the_dominant_source():
    assert verdicts.better_where({"sf": 1.68, "b": 0.9, "th": 1.0}) == ["sf"]
    assert verdicts.dominant({"gyro bias": 28.0, "accel bias": 3.0}) == ("gyro bias", 28.0)
    # A tie goes to the later name, as max over (value, name) pairs does.
    assert verdicts.dominant({"a": 1.0, "b": 1.0}) == ("b", 1.0)


def test_the_worst_relative_gap():
    assert verdicts.worst_relative_gap([1.0001, None, 0.998, 1.0]) == pytest.approx(0.002)
    assert verdicts.worst_relative_gap([None]) == 0.0
