# SPDX-License-Identifier: BSD-3-Clause
"""The verdicts the reports state, each a function of the numbers with its threshold
named here once: what decides a sentence of a report is tested (tests/scripts/), not
read back from the report's own prose."""
import math

from . import stats

# --- Table 1: a published cell against our Monte Carlo ---------------------------

PAPER_ROUNDING_PCT = 0.1  # [Paper, Table 1] prints one decimal


def cell_agreement(paper_pct, ours_pct, ours_low, ours_high, implied_trials):
    """("agrees" | "paper higher" | "paper lower", z) of a published relative RMS
    against ours: z = log(paper / ours) over the combined standard error of the two
    logs (ours from its 95 % interval; the paper's from the implied trials and its
    rounding); it agrees when |z| <= 1.96. ("–", None) when ours is missing."""
    if not ours_pct or not ours_low or not ours_high:
        return "–", None
    se = math.hypot(stats.log_se_of_interval(ours_low, ours_high),
                    stats.log_se_of_printed(paper_pct, PAPER_ROUNDING_PCT, implied_trials))
    z = math.log(paper_pct / ours_pct) / se
    if abs(z) <= stats.Z95:
        return "agrees", z
    return ("paper higher" if z > 0 else "paper lower"), z


def tally(labels):
    """"n label, ..." of a list of verdicts, sorted by label."""
    counts = {}
    for v in labels:
        counts[v] = counts.get(v, 0) + 1
    return ", ".join(f"{n} {v}" for v, n in sorted(counts.items()))


# --- Claims: bias at small N, the plateau, the specification ---------------------

SMALL_N = 128   # the "small" sample sizes of the bias test: N <= SMALL_N
LARGE_N = 1000  # the "large" ones: N >= LARGE_N
BIAS_Z = 3.0    # |combined z| beyond which a bias is significant beyond doubt
NO_BIAS_Z = 2.0  # |combined z| below which no bias is resolved


def bias_pattern(small_z, large_z):
    """What the combined z of the small and the large sample sizes say."""
    if abs(small_z) > BIAS_Z and abs(large_z) < NO_BIAS_Z:
        return "a bias at small N, gone at large N"
    if abs(small_z) <= BIAS_Z:
        return "no bias resolved at small N"
    return "bias at both ends"


def still_improves(ratio_high):
    """Whether going to more samples lowers the error significantly: the upper end of
    the 95 % interval of RMS(more) / RMS(fewer) is below 1."""
    return ratio_high < 1.0


FLAT_BOUND = 0.9  # a bound ratio (N = 20000 over N = 7000) above this: no real gain


def bound_is_flat(bound_ratio):
    """Whether the bound itself gains less than 10 % from N = 7000 to 20000 samples:
    the plateau is in the data, no estimator can do better by averaging longer."""
    return bound_ratio > FLAT_BOUND


def plateau_origin(flat):
    """"data" | "estimator" | "mixed" over the sensors' bound_is_flat; None for none."""
    flat = list(flat)
    if not flat:
        return None
    if all(flat):
        return "data"
    if not any(flat):
        return "estimator"
    return "mixed"


WORSE_THAN_FLAT = 1.05  # the diagonal G's RMS ratio over the bound's by more than 5 %


def grows_beyond_the_bound(rms_ratio, bound_ratio):
    """Whether an estimator's error grows by more than the bound's (over 5 %) from
    fewer to more samples: it loses ground as N grows."""
    return rms_ratio > bound_ratio * WORSE_THAN_FLAT


SPEC_SD = 2.0  # a value more than this many SDs from the specification mean is outside


def spec_z(value, mean, sd):
    return (value - mean) / sd


def outside_spec(z):
    return abs(z) > SPEC_SD


# --- Rig errors -------------------------------------------------------------------

# Far beyond the sampling error of an RMS (1/sqrt(2 M) = 1.6 % at M = 2000 trials).
GROWTH = 0.10
ZERO_Z = 3.0  # |z| below this: consistent with no error


def first_exceeding(values, a_of, b_of):
    """The first of `values` at which a_of(v) > b_of(v) (both not None), else None."""
    for v in values:
        a, b = a_of(v), b_of(v)
        if a is not None and b is not None and a > b:
            return v
    return None


def degrades_from(values, rms_of, growth=GROWTH):
    """The first of values[1:] at which rms_of(v) exceeds rms_of(values[0]) by more
    than `growth`, else None."""
    base = rms_of(values[0])
    for v in values[1:]:
        if rms_of(v) > (1 + growth) * base:
            return v
    return None


def consistent_with_zero(z):
    return abs(z) < ZERO_Z


# --- Turntable or not, navigation -------------------------------------------------

def better_where(ratios):
    """The keys whose ratio (the other method's error over this one's) is above 1."""
    return [k for k, r in ratios.items() if r > 1]


def dominant(sources):
    """(name, value) of the largest value of {name: value}."""
    name = max(sources, key=lambda k: (sources[k], k))
    return name, sources[name]


def worst_relative_gap(ratios):
    """The largest |ratio - 1| of the ratios that are not None (0 for none)."""
    return max([abs(r - 1.0) for r in ratios if r is not None], default=0.0)
