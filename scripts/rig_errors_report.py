#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""results/rig_errors/report.md and its figures, from the outputs of the rig
parameter_sweep studies only (summary.csv; rig_prediction.csv, mpcal's first-order
prediction of the rig's SF error; manifest.json for the table's rate):

pose_error.png  relative RMS of SF, b and th (mean over the axes) against the pose
                error, per method, with each method's bound of the ideal rig;
turntable.png   the mean SF error against the table's rate error, the SF RMS against
                the rate's scatter, and the mean SF error against the site latitude,
                turning one way and both ways, each with its first-order prediction.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from figure_style import readable_log_axis, zero_on_log_axis  # noqa: E402
from mpcal_results import read, stats, verdicts  # noqa: E402
# Open markers, larger for the methods drawn first, keep coinciding curves visible.
METHOD_STYLE = {"spm": dict(color="tab:orange", marker="s", ms=8, mfc="none", mew=1.1),
                "mspm": dict(color="tab:green", marker="^", ms=6.5, mfc="none", mew=1.1),
                "mpm": dict(color="tab:blue", marker="o", ms=4)}
METHOD_LABEL = {("accelerometer", "mpm"): "MPM", ("gyroscope", "mpm"): "MMPM",
                ("accelerometer", "spm"): "SPM", ("gyroscope", "spm"): "SPM",
                ("accelerometer", "mspm"): "MSPM", ("gyroscope", "mspm"): "MSPM"}
PARAMETERS = [("scale_factor", "SF"), ("bias", "b"), ("nonorthogonality", "θ")]
PARAMETER_NAME = {"scale_factor": "scale factor", "bias": "bias",
                  "nonorthogonality": "non-orthogonality"}


def values(rows):
    return read.distinct(rows, read.leading_column(rows))


def select(rows, value, method, sensor, parameter):
    return read.where(rows, **{read.leading_column(rows): value}, method=method,
                      sensor=sensor, parameter=parameter)


def mean_of(rows, field):
    xs = [float(r[field]) for r in rows if r[field]]
    return stats.mean(xs) if xs else None


def mean_bias(rows):
    """Mean error over the axes and its standard error (std / sqrt(M) per axis)."""
    return stats.mean_with_standard_error([float(r["bias"]) for r in rows],
                                          [float(r["std"]) for r in rows],
                                          [int(r["trials_ok"]) for r in rows])


def positions(xs):
    """Plot positions on a log axis: 0 one decade below the smallest non-zero."""
    nonzero = [x for x in xs if x > 0]
    zero_at = min(nonzero) / 10 if nonzero else 1.0
    return [x if x > 0 else zero_at for x in xs], zero_at


def sensors(rows):
    return [s for s in ("accelerometer", "gyroscope") if any(r["sensor"] == s for r in rows)]


def methods(rows):
    return [m for m in ("spm", "mspm", "mpm") if any(r["method"] == m for r in rows)]


# --- pose error ---------------------------------------------------------------------

def pose_legend(fig, rows):
    handles = [plt.Line2D([], [], lw=1, **METHOD_STYLE[m]) for m in methods(rows)]
    labels = [" / ".join(dict.fromkeys(METHOD_LABEL[(s, m)] for s in sensors(rows)))
              for m in methods(rows)]
    handles.append(plt.Line2D([], [], color="gray", ls="--", lw=0.7))
    labels.append("bound of the ideal rig (dashed, in the method's colour)")
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=9,
               frameon=False)


def pose_figure(rows, out):
    vals = values(rows)
    xs, zero_at = positions([float(v) for v in vals])
    fig, axes = plt.subplots(len(sensors(rows)), 3, figsize=(12, 3.6 * len(sensors(rows)) + 0.5),
                             squeeze=False)
    for i, sensor in enumerate(sensors(rows)):
        for j, (parameter, symbol) in enumerate(PARAMETERS):
            ax = axes[i][j]
            for m in methods(rows):
                ys = [mean_of(select(rows, v, m, sensor, parameter), "relative_rms_pct")
                      for v in vals]
                ax.plot(xs, ys, lw=1, **METHOD_STYLE[m])
                bound = mean_of(select(rows, vals[0], m, sensor, parameter),
                                "crlb_std")
                true = mean_of(select(rows, vals[0], m, sensor, parameter), "true_value")
                if bound and true:
                    ax.axhline(100 * bound / abs(true), color=METHOD_STYLE[m]["color"], ls="--",
                               lw=0.7)
            ax.set_xscale("log")
            ax.set_yscale("log")
            zero_on_log_axis(ax, xs, zero_at)
            readable_log_axis(ax.yaxis)
            ax.set_xlabel("pose error σ_p [deg]")
            ax.set_ylabel(f"relative RMS of {symbol} [%]")
            note = " (SPM takes θ = 0)" if parameter == "nonorthogonality" else ""
            ax.set_title(f"{sensor}: {PARAMETER_NAME[parameter]} {symbol}{note}", fontsize=9)
            ax.grid(True, which="both", alpha=0.3)
    pose_legend(fig, rows)
    fig.suptitle("Pose error: known-orientation methods against the norm method "
                 "(mean over the three axes)", fontsize=10)
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    fig.savefig(out, dpi=130)
    plt.close(fig)


def sf_rms(rows, sensor, method):
    """The mean SF relative RMS over the axes at a swept value, as a function."""
    return lambda v: mean_of(select(rows, v, method, sensor, "scale_factor"),
                             "relative_rms_pct")


def crossover(rows, sensor, method, against="mpm"):
    """The smallest swept value at which `method`'s mean SF RMS exceeds `against`'s."""
    return verdicts.first_exceeding(values(rows), sf_rms(rows, sensor, method),
                                    sf_rms(rows, sensor, against))


def degrades_from(rows, sensor, method):
    """The smallest value at which the mean SF RMS exceeds its first value's by GROWTH."""
    return verdicts.degrades_from(values(rows), sf_rms(rows, sensor, method))


def worst_ratio(rows, method, sensor):
    ratios = [float(r["rms_to_crlb"]) for r in rows
              if r["method"] == method and r["sensor"] == sensor and r["rms_to_crlb"]]
    return max(ratios) if ratios else None


def pose_section(rows):
    vals = values(rows)
    out = ["## Pose error\n",
           "Each position's true direction is the nominal one turned by a random small "
           "rotation, σ_p per component (`rig.pose_error_deg`), new in every trial; SPM, "
           "MSPM and the norm method calibrate the same data at each value. Relative RMS, "
           "%, mean over the three axes; the bound is that of the ideal rig.\n",
           "![pose error](pose_error.png)\n"]
    for sensor in sensors(rows):
        out.append(f"\n### {sensor}\n")
        header = "| σ_p [deg] | " + " | ".join(
            f"{METHOD_LABEL[(sensor, m)]} {s}" for m in methods(rows)
            for p, s in PARAMETERS if not (m == "spm" and p == "nonorthogonality")) + " |"
        out.append(header)
        out.append("|" + "---|" * (header.count("|") - 1))
        for v in vals:
            cells = []
            for m in methods(rows):
                for p, _ in PARAMETERS:
                    if m == "spm" and p == "nonorthogonality":
                        continue
                    cells.append(f"{mean_of(select(rows, v, m, sensor, p), 'relative_rms_pct'):.3g}")
            out.append(f"| {v} | " + " | ".join(cells) + " |")
        norm = METHOD_LABEL[(sensor, "mpm")]
        out.append("")
        out.append(f"- {norm}: the largest RMS/CRLB over every value and parameter is "
                   f"{worst_ratio(rows, 'mpm', sensor):.3f}; the pose error does not "
                   "reach it (it never reads a direction).")
        for m in ("mspm", "spm"):
            v = crossover(rows, sensor, m)
            at_zero = mean_of(select(rows, vals[0], m, sensor, "scale_factor"),
                              "relative_rms_pct")
            norm_zero = mean_of(select(rows, vals[0], "mpm", sensor, "scale_factor"),
                                "relative_rms_pct")
            if v is None:
                text = f"its SF error stays below {norm}'s over the whole range"
            elif v == vals[0]:
                text = f"its SF error exceeds {norm}'s at every value"
            else:
                text = f"from σ_p = {v}° on its SF error exceeds {norm}'s"
            worse = degrades_from(rows, sensor, m)
            grows = (f"it grows more than {verdicts.GROWTH:.0%} above its σ_p = 0 value from "
                     f"σ_p = {worse}° on" if worse else
                     f"it stays within {verdicts.GROWTH:.0%} of its σ_p = 0 value")
            out.append(f"- {METHOD_LABEL[(sensor, m)]}: SF {at_zero:.3g} % at σ_p = 0 "
                       f"({norm}: {norm_zero:.3g} %); {text}; {grows}.")
    return out


# --- turntable ----------------------------------------------------------------------

def sf_bias_ppm(rows, value, method):
    b, se = mean_bias(select(rows, value, method, "gyroscope", "scale_factor"))
    return 1e6 * b, 1e6 * se


def true_sf(rows):
    return mean_of([r for r in rows if r["sensor"] == "gyroscope" and
                    r["parameter"] == "scale_factor"], "true_value")


def rate_dps(folder):
    """The turntable rate [deg/s] of the study, as its manifest resolved it."""
    return float(read.resolved_study(folder)["gyroscope"]["turntable_rate_dps"])


def predicted_ppm(prediction, value):
    """mpcal's first-order mean SF error [ppm] at a swept value (rig_prediction.csv),
    the mean over the axes (of the first method: it is every method's)."""
    rows = read.where(prediction, **{read.leading_column(prediction): value},
                      sensor="gyroscope", parameter="scale_factor")
    first = rows[0]["method"]
    return 1e6 * stats.mean(float(r["first_order_bias"]) for r in rows if r["method"] == first)


def rate_error_panel(ax, rate, prediction):
    vals = [v for v in values(rate) if float(v) > 0]
    for m in methods(rate):
        ax.plot([float(v) for v in vals], [sf_bias_ppm(rate, v, m)[0] for v in vals], lw=1,
                label=METHOD_LABEL[("gyroscope", m)], **METHOD_STYLE[m])
    ax.plot([float(v) for v in vals], [predicted_ppm(prediction, v) for v in vals], "k--",
            lw=0.8, label="prediction (1 + SF) e")
    ax.set_xscale("log")
    ax.set_yscale("log")
    readable_log_axis(ax.xaxis)
    readable_log_axis(ax.yaxis)
    ax.set_xlabel("table rate error e [ppm]")
    ax.set_ylabel("mean SF error [ppm]")
    ax.set_title("systematic rate error", fontsize=9)
    ax.legend(fontsize=8, loc="upper left")


def rate_jitter_panel(ax, jitter):
    vals = values(jitter)
    xs, zero_at = positions([float(v) for v in vals])
    for m in methods(jitter):
        ax.plot(xs, [mean_of(select(jitter, v, m, "gyroscope", "scale_factor"),
                             "relative_rms_pct") for v in vals],
                lw=1, label=METHOD_LABEL[("gyroscope", m)], **METHOD_STYLE[m])
    ax.set_xscale("log")
    ax.set_yscale("log")
    zero_on_log_axis(ax, xs, zero_at)
    readable_log_axis(ax.yaxis)
    ax.set_xlabel("rate scatter σ_e per visit [ppm]")
    ax.set_ylabel("relative RMS of SF [%]")
    ax.set_title("rate scatter", fontsize=9)
    ax.legend(fontsize=8, loc="upper left")


def earth_rate_panel(ax, earth, earth_both, prediction, rate):
    lats = [float(v) for v in values(earth)]
    for rows, ls, mfc, what in ((earth, "-", "tab:blue", "one way"),
                                (earth_both, ":", "white", "both ways")):
        b = [sf_bias_ppm(rows, v, "mpm") for v in values(rows)]
        ax.errorbar(lats, [x for x, _ in b], yerr=[2 * s for _, s in b], ls=ls, marker="o",
                    ms=5, mfc=mfc, color="tab:blue", capsize=2, label=f"MMPM, turning {what}")
    ax.plot(lats, [predicted_ppm(prediction, v) for v in values(earth)], "k--", lw=0.8,
            label=r"prediction $(1 + \mathrm{SF})\,\Omega_E \sin\varphi\,/\,\omega$")
    ax.axhline(0, color="gray", lw=0.5)
    ax.set_xlabel("site latitude φ [deg]")
    ax.set_ylabel("mean SF error [ppm] (bars: 2 SE)")
    ax.set_title(r"Earth rate $\Omega_E$ at a table rate $\omega$ = "
                 f"{rate:.3g} °/s", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")


def turntable_figure(studies, rate, out):
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    rate_error_panel(axes[0], studies["rate"], studies["rate_prediction"])
    rate_jitter_panel(axes[1], studies["jitter"])
    earth_rate_panel(axes[2], studies["earth"], studies["earth_both"],
                     studies["earth_prediction"], rate)
    for ax in axes[:2]:
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle("Turntable imperfections and the gyroscope scale factor "
                 "(mean over the three axes)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)


def turntable_section(studies, rate_dps_value):
    rate, jitter = studies["rate"], studies["jitter"]
    earth, earth_both = studies["earth"], studies["earth_both"]
    sf = true_sf(rate)
    out = ["\n## Turntable\n",
           f"The gyroscope of Table 1 (true SF {sf:g}) on a table at "
           f"{rate_dps_value:g} °/s. Mean SF error over the three axes, ppm, ± "
           "its standard error; first-order predictions from mpcal's rig_prediction.csv "
           "(sim/rig_first_order.h).\n",
           "![turntable](turntable.png)\n",
           "\n### Systematic rate error e (`rig.rate_error_ppm`)\n",
           "| e [ppm] | (1 + SF) e | " + " | ".join(
               METHOD_LABEL[("gyroscope", m)] for m in methods(rate)) + " |",
           "|---|---|" + "---|" * len(methods(rate))]
    for v in values(rate):
        cells = [f"{x:.1f} ± {s:.1f}" for x, s in (sf_bias_ppm(rate, v, m) for m in methods(rate))]
        out.append(f"| {v} | {predicted_ppm(studies['rate_prediction'], v):.1f} | " +
                   " | ".join(cells) + " |")
    out += ["", "Every method takes the rate as its reference, so none can tell a fast "
            "table from a large scale factor: the error passes into SF one for one.",
            "\n### Rate scatter σ_e (`rig.rate_jitter_ppm`)\n",
            "| σ_e [ppm] | " + " | ".join(
                f"{METHOD_LABEL[('gyroscope', m)]} SF RMS [%] (RMS/CRLB)"
                for m in methods(jitter)) + " |",
            "|---|" + "---|" * len(methods(jitter))]
    for v in values(jitter):
        cells = []
        for m in methods(jitter):
            rows = select(jitter, v, m, "gyroscope", "scale_factor")
            cells.append(f"{mean_of(rows, 'relative_rms_pct'):.3g} "
                         f"({mean_of(rows, 'rms_to_crlb'):.3f})")
        out.append(f"| {v} | " + " | ".join(cells) + " |")
    out += ["\n### Earth rate (`rig.site_latitude_deg`; `rig.both_directions`)\n",
            "| latitude [deg] | (1 + SF) W sin(lat) / w | MMPM one way | MMPM both ways "
            "| z both ways |", "|---|---|---|---|---|"]
    worst_z = 0.0
    for v in values(earth):
        pred = predicted_ppm(studies["earth_prediction"], v)
        one, one_se = sf_bias_ppm(earth, v, "mpm")
        both, both_se = sf_bias_ppm(earth_both, v, "mpm")
        worst_z = max(worst_z, abs(both / both_se))
        out.append(f"| {v} | {pred:.1f} | {one:.1f} ± {one_se:.1f} | {both:.1f} ± "
                   f"{both_se:.1f} | {both / both_se:+.2f} |")
    out += ["", f"Turning both ways the largest |z| of the mean SF error is {worst_z:.2f} "
            f"over {len(values(earth))} latitudes "
            f"({'consistent with' if verdicts.consistent_with_zero(worst_z) else 'NOT consistent with'} no error at "
            "|z| < 3): the pair cancels the axial Earth rate, at the cost of twice the "
            "visits (which also halve the variance)."]
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--pose", required=True, help="the rig_pose_error study folder")
    ap.add_argument("--rate", required=True, help="the rig_rate_error study folder")
    ap.add_argument("--jitter", required=True, help="the rig_rate_jitter study folder")
    ap.add_argument("--earth", required=True, help="the rig_earth_rate study folder")
    ap.add_argument("--earth-both", required=True, help="the same, both_directions: true")
    ap.add_argument("--out", required=True, help="the folder for report.md and figures")
    a = ap.parse_args()
    pose = read.folder_table(a.pose)
    studies = {"rate": read.folder_table(a.rate), "jitter": read.folder_table(a.jitter),
               "earth": read.folder_table(a.earth),
               "earth_both": read.folder_table(a.earth_both),
               "rate_prediction": read.folder_table(a.rate, "rig_prediction.csv"),
               "earth_prediction": read.folder_table(a.earth, "rig_prediction.csv")}
    rate = rate_dps(a.rate)
    os.makedirs(a.out, exist_ok=True)
    pose_figure(pose, os.path.join(a.out, "pose_error.png"))
    turntable_figure(studies, rate, os.path.join(a.out, "turntable.png"))
    lines = ["# The price of assuming known orientations, and of the turntable\n",
             "Made by `scripts/reproduce` (`scripts/rig_errors_report.py`) from the "
             "outputs of the studies in this folder; each study's manifest.json "
             "records its command and study file. Every number here is read or computed "
             "from them.\n"]
    lines += pose_section(pose)
    lines += turntable_section(studies, rate)
    with open(os.path.join(a.out, "report.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
