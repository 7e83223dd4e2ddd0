# SPDX-License-Identifier: BSD-3-Clause
"""The statistics the reports compute from mpcal's outputs: means and standard errors
of Monte Carlo means, Stouffer's combined z, ratios of RMS errors with their
intervals, and the Allan minimum. Each takes plain numbers (or rows of read.table)
and returns numbers."""
import math
from statistics import NormalDist

# The standard normal 0.975 quantile: the half-width of a 95 % interval in SDs.
Z95 = NormalDist().inv_cdf(0.975)


def mean(values):
    values = list(values)
    return sum(values) / len(values)


def standard_error(std, trials):
    """The standard error of a mean of `trials` values of SD `std`."""
    return std / math.sqrt(trials)


def z_of_mean(mean_error, std, trials):
    """z of a Monte Carlo mean error against zero: mean / (std / sqrt(M))."""
    return mean_error / standard_error(std, trials)


def stouffer(zs):
    """Stouffer's combined z of independent z scores: sum z / sqrt(k)."""
    zs = list(zs)
    return sum(zs) / math.sqrt(len(zs))


def mean_with_standard_error(means, stds, trials):
    """The mean of k independent Monte Carlo means (e.g. over the three axes) and its
    standard error, sqrt(sum SE_i^2) / k with SE_i = std_i / sqrt(M_i)."""
    se = [standard_error(s, m) for s, m in zip(stds, trials)]
    return mean(means), math.sqrt(sum(s * s for s in se)) / len(se)


def log_se_of_interval(low, high):
    """The standard error of log(x) from x's 95 % interval [low, high] (a symmetric
    interval of log x): (log high - log low) / (2 Z95)."""
    return (math.log(high) - math.log(low)) / (2 * Z95)


def ratio_with_interval(a, a_low, a_high, b, b_low, b_high):
    """b / a and its 95 % interval, a and b independent, each with its 95 % interval:
    the log-ratio's standard error is the root sum of squares of the two logs'."""
    ratio = b / a
    se = math.hypot(log_se_of_interval(a_low, a_high), log_se_of_interval(b_low, b_high))
    return ratio, ratio * math.exp(-Z95 * se), ratio * math.exp(Z95 * se)


def log_se_of_printed(value, rounding, implied_trials=None):
    """The standard error of log(value) for a value printed to `rounding` (a uniform
    rounding error, variance (rounding / value)^2 / 12) that is an RMS over
    `implied_trials` Monte Carlo trials when they are known (variance 1 / (2 M))."""
    var = (rounding / value) ** 2 / 12
    if implied_trials:
        var += 0.5 / implied_trials
    return math.sqrt(var)


def allan_minimum(rows, axis="x"):
    """The row of the least Allan deviation of one axis of allan.csv."""
    return min((r for r in rows if r["axis"] == axis), key=lambda r: float(r["deviation"]))
