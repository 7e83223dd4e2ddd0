#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""The two pictures of a log calibration (`mpcal calibrate ... --out DIR`):

  DIR/norm.png       the calibrated reading over time (its three axes, and its norm:
                     the reference K in every static interval), the intervals the fit
                     used shaded, those found and not used hatched: where the
                     positions are and what the detector kept;
  DIR/residuals.png  the standardised residual of each used interval (N(0, 1) when the
                     model and the noise are right), with the outlier test's bound;
  DIR/rests.png      (--sensor imu) the corrected gyroscope's mean in each static
                     interval, per axis, with its 3 sd band plus the Earth's rate:
                     where the calibrated gyro does not read zero at rest;
  DIR/motions.png    (--sensor imu) each motion's chi2 (chi-square with 2 degrees of
                     freedom under the model) against the p = 0.001 line, the
                     left-out (clipped) motions marked: where sigma0 comes from.

Reads only DIR/norm.csv, DIR/intervals.csv, DIR/rests.csv and DIR/motions.csv (when
there). Run it with an interpreter that has matplotlib: `$(scripts/find_python) scripts/plot_calibration.py DIR`.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from mpcal_results.read import folder_table  # noqa: E402


def scatter_flagged(ax, x, y, flagged, label, flagged_label):
    """Points as dots, the flagged ones as red crosses (when there are any)."""
    ax.scatter([a for a, f in zip(x, flagged) if not f],
               [b for b, f in zip(y, flagged) if not f], s=18, color="tab:blue",
               label=label)
    if any(flagged):
        ax.scatter([a for a, f in zip(x, flagged) if f],
                   [b for b, f in zip(y, flagged) if f], s=40, marker="x",
                   color="tab:red", label=flagged_label)


def finish(fig, ax, folder, name, xlabel, ylabel, title, legend_loc="upper right"):
    """Labels, legend and grid of a one-axes figure, saved as DIR/name."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(loc=legend_loc, fontsize=8, framealpha=0.9)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, name), dpi=120)
    plt.close(fig)


def shade(ax, intervals, legend):
    used_label, rejected_label = "used interval", "found, not used"
    for r in intervals:
        start, end = float(r["start_s"]), float(r["end_s"])
        if r["used"] == "true":
            ax.axvspan(start, end, color="tab:green", alpha=0.2, lw=0,
                       label=used_label if legend else None)
            used_label = None
        else:
            ax.axvspan(start, end, facecolor="none", edgecolor="tab:red", hatch="///",
                       lw=0, label=rejected_label if legend else None)
            rejected_label = None


def plot_norm(folder, intervals):
    rows = folder_table(folder, "norm.csv")
    t = [float(r["t_s"]) for r in rows]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(11, 6), sharex=True)
    for axis, color in zip("xyz", ("tab:blue", "tab:orange", "tab:purple")):
        top.plot(t, [float(r[axis + "_si"]) for r in rows], lw=0.6, color=color,
                 label=f"calibrated {axis}")
    shade(top, intervals, legend=True)
    top.set_ylabel("x = T⁻¹(l − b) [m/s² or rad/s]")
    top.set_title("the log, calibrated, and the positions the fit used", pad=24)
    top.legend(loc="lower center", bbox_to_anchor=(0.5, 1.0), fontsize=8, ncol=5,
               frameon=False)
    norm = [float(r["norm_si"]) for r in rows]
    bottom.plot(t, norm, lw=0.5, color="0.3", label="|x| per sample")
    shade(bottom, intervals, legend=False)
    inside = sorted(n for n, r in zip(norm, rows) if r["in_used_interval"] == "1")
    if inside:  # the scale of the intervals about K, not that of the motion
        lo, hi = inside[len(inside) // 200], inside[-1 - len(inside) // 200]
        pad = max(hi - lo, 1e-9)
        bottom.set_ylim(lo - pad, hi + pad)
    bottom.set_ylabel("|x| [m/s² or rad/s]")
    bottom.set_xlabel("time [s]")
    bottom.legend(loc="upper right", fontsize=8, framealpha=0.9)
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "norm.png"), dpi=120)
    plt.close(fig)


def plot_residuals(folder, intervals):
    used = [r for r in intervals if r["used"] == "true" and r["standardized_residual"]]
    index = [int(r["interval"]) for r in used]
    value = [float(r["standardized_residual"]) for r in used]
    outlier = [r["outlier"] == "true" for r in used]
    fig, ax = plt.subplots(figsize=(11, 3.4))
    ax.axhspan(-2, 2, color="0.9", lw=0, label="±2 (95 % of N(0, 1))")
    scatter_flagged(ax, index, value, outlier, "standardised residual",
                    "flagged as outlier")
    ax.axhline(0, color="0.3", lw=0.8)
    finish(fig, ax, folder, "residuals.png", "interval (intervals.csv)",
           "standardised residual [1]", "the fit's residual per interval")


EARTH_RATE_DPS = 7.292115e-5 * 180.0 / 3.141592653589793


def plot_rests(folder):
    rests = folder_table(folder, "rests.csv")
    fig, axes = plt.subplots(3, 1, figsize=(11, 6.4), sharex=True)
    index = [int(r["interval"]) for r in rests]
    for ax, axis in zip(axes, "xyz"):
        mean = [float(r[f"mean_{axis}_dps"]) for r in rests]
        band = [3 * float(r[f"sd_{axis}_dps"]) + EARTH_RATE_DPS for r in rests]
        ax.fill_between(index, [-b for b in band], band, step="mid", color="0.88",
                        lw=0, label="3 sd + Earth's rate")
        off = [r["reads_zero"] != "true" for r in rests]
        scatter_flagged(ax, index, mean, off, "corrected mean", "not reading zero")
        ax.axhline(0, color="0.3", lw=0.8)
        ax.set_ylabel(f"{axis} [deg/s]")
        ax.grid(alpha=0.3)
    axes[0].set_title("the corrected gyroscope at rest")
    axes[0].legend(loc="upper right", fontsize=8, framealpha=0.9)
    axes[-1].set_xlabel("static interval (rests.csv)")
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "rests.png"), dpi=120)
    plt.close(fig)


# chi2 with 2 degrees of freedom beyond which p < 0.001: -2 ln(0.001)
MISFIT_CHI2 = 13.815510557964274


def plot_motions(folder):
    motions = folder_table(folder, "motions.csv")
    fitted = [r for r in motions if r["left_out"] != "true"]
    left_out = [int(r["motion"]) for r in motions if r["left_out"] == "true"]
    fig, ax = plt.subplots(figsize=(11, 3.4))
    for k, m in enumerate(left_out):
        ax.axvspan(m - 0.5, m + 0.5, color="0.85", lw=0,
                   label="left out (clipped)" if k == 0 else None)
    index = [int(r["motion"]) for r in fitted]
    chi2 = [float(r["chi2"]) for r in fitted]
    scatter_flagged(ax, index, chi2, [c > MISFIT_CHI2 for c in chi2], "chi2 of the misfit",
                    "beyond p < 0.001")
    ax.axhline(2, color="0.3", lw=0.8, label="2: its mean under the model")
    ax.axhline(MISFIT_CHI2, color="tab:red", lw=0.8, ls="--", label="p = 0.001")
    ax.set_yscale("symlog", linthresh=1)
    finish(fig, ax, folder, "motions.png", "motion (motions.csv)",
           "chi2, 2 degrees of freedom", "the gyroscope's misfit over each motion",
           legend_loc="best")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("folder", help="the --out folder of mpcal calibrate")
    a = p.parse_args()
    intervals = folder_table(a.folder, "intervals.csv")
    plot_norm(a.folder, intervals)
    plot_residuals(a.folder, intervals)
    wrote = ["norm.png", "residuals.png"]
    if os.path.exists(os.path.join(a.folder, "rests.csv")):
        plot_rests(a.folder)
        wrote.append("rests.png")
    if os.path.exists(os.path.join(a.folder, "motions.csv")):
        plot_motions(a.folder)
        wrote.append("motions.png")
    print(f"wrote {', '.join(os.path.join(a.folder, w) for w in wrote)}")


if __name__ == "__main__":
    main()
