#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Figures of the sample_size_sweep study ([Paper, Fig. 3, Fig. 2b]) from its CSV
outputs (and, for the titles, the noise terms in its manifest.json): fig3_<sensor>.png
(relative RMS of the scale factor against N, with the 95 % band, the CRLB, a 1/sqrt(N)
guide and the paper's N = 4100 value) and fig2b.png (every trial's SF_x estimate at two
sample sizes, with their means)."""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from figure_style import readable_log_axis  # noqa: E402
from mpcal_results import read  # noqa: E402
from mpcal_results.read import num  # noqa: E402

AXES = ("x", "y", "z")
COLORS = {"x": "tab:blue", "y": "tab:orange", "z": "tab:green"}
# The three axes' curves coincide: open markers of distinct shape and size keep each
# visible under the others.
MARKERS = {"x": ("o", 7), "y": ("s", 5), "z": ("^", 4)}
PAPER_SIZES = {"x": 16, "y": 12, "z": 8}
LEGEND_ORDER = ("Monte Carlo", "95 %", "Cramér–Rao", "1/√N", "paper")
NOISE_TERMS = (("white", "white noise"), ("bias_instability_tau", None),
               ("bias_instability", "bias instability"), ("random_walk", "random walk"))


def noise_of(study, sensor):
    """The sensor's noise terms, e.g. 'white noise + random walk', from the study as
    its manifest.json resolved it."""
    if not os.path.exists(os.path.join(study, "manifest.json")):
        return None
    names = []
    for key, value in read.resolved_study(study)[sensor]["noise"].items():
        name = next((n for prefix, n in NOISE_TERMS if key.startswith(prefix)), key)
        if name and value != 0 and name not in names:
            names.append(name)
    return " + ".join(names)


def fig3(summary, paper, sensor, noise, out):
    fig, ax = plt.subplots(figsize=(6.8, 4.8))
    for axis in AXES:
        rows = [r for r in summary if r["sensor"] == sensor and r["parameter"] == "scale_factor"
                and r["axis"] == axis and num(r["relative_rms_pct"])]
        n = [int(r["samples_per_position"]) for r in rows]
        mc = [num(r["relative_rms_pct"]) for r in rows]
        lo = [num(r["relative_rms_ci_low_pct"]) for r in rows]
        hi = [num(r["relative_rms_ci_high_pct"]) for r in rows]
        crlb = [100 * num(r["crlb_std"]) / abs(num(r["true_value"])) for r in rows]
        ax.fill_between(n, lo, hi, color=COLORS[axis], alpha=0.25, lw=0)
        marker, size = MARKERS[axis]
        ax.plot(n, mc, marker=marker, ms=size, mfc="none", mew=1.1, color=COLORS[axis],
                lw=1, label=f"Monte Carlo SF_{axis}")
        if axis == "x":
            ax.plot(n, crlb, "k--", lw=1.4, zorder=5, label="Cramér–Rao bound (white noise)")
            guide = [crlb[0] * (n[0] / k) ** 0.5 * 1.6 for k in n]
            ax.plot(n, guide, ":", color="gray", lw=1, label="1/√N guide")
    for axis in AXES:
        if (sensor, axis) in paper:
            ax.plot([4100], [paper[(sensor, axis)]], "*", color=COLORS[axis],
                    ms=PAPER_SIZES[axis], mec="k", zorder=6,
                    label=f"paper, Table 1, SF_{axis} (N = 4100)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    readable_log_axis(ax.yaxis)
    ax.set_xlabel("samples per position N")
    ax.set_ylabel("relative RMS error of SF [%]")
    what = f", {noise}" if noise else ""
    ax.set_title(f"{sensor}{what}:\nscale-factor (SF) error against sample size "
                 "(cf. [Paper, Fig. 3])", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.fill_between([], [], [], color="gray", alpha=0.25, lw=0,
                    label="95 % confidence band of the Monte Carlo")
    handles, labels = ax.get_legend_handles_labels()
    order = sorted(range(len(labels)), key=lambda k: next(
        rank for rank, start in enumerate(LEGEND_ORDER) if labels[k].startswith(start)))
    ax.legend([handles[k] for k in order], [labels[k] for k in order], fontsize=7.5,
              loc="lower left")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def fig2b(trials, true_value, sensor, out):
    sizes = sorted({int(r["samples_per_position"]) for r in trials})
    fig, axes = plt.subplots(1, len(sizes), figsize=(4.4 * len(sizes), 4.0), sharey=True)
    axes = axes if len(sizes) > 1 else [axes]
    for ax, n in zip(axes, sizes):
        values = [num(r["scale_factor_x"]) for r in trials
                  if r["sensor"] == sensor and int(r["samples_per_position"]) == n
                  and r["status"] == "converged"]
        values = values[:2000]
        mean = sum(values) / len(values)
        ax.plot(range(len(values)), values, ".", ms=2, alpha=0.5, color="tab:blue",
                label="one trial's estimate")
        ax.axhline(true_value, color="tab:red", lw=3.5, alpha=0.45,
                   label=f"true value {true_value:.4g}")
        ax.axhline(mean, color="k", ls="--", lw=1.2, label="mean of the trials")
        ax.set_title(f"N = {n} samples per position: mean {mean:.4g}", fontsize=10)
        ax.set_xlabel("trial")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("estimated SF_x (dimensionless)")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.95), ncol=3,
               fontsize=8, markerscale=4, frameon=False)
    fig.suptitle(f"{sensor}: per-trial estimates of SF_x (cf. [Paper, Fig. 2b])",
                 fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.92))
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--study", required=True, help="output folder of the sweep (Fig. 3)")
    ap.add_argument("--trials", help="output folder of a sweep with trials.csv (Fig. 2b)")
    ap.add_argument("--prefix", default="fig3", help="file name prefix of the Fig. 3 plots")
    ap.add_argument("--paper", required=True, help="experiments/data/paper_table1.csv")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    summary = read.folder_table(a.study)
    paper = {(r["sensor"], r["axis"]): float(r["relative_rms_pct"]) for r in read.table(a.paper)
             if r["parameter"] == "scale_factor"}
    os.makedirs(a.out, exist_ok=True)
    for sensor in ("accelerometer", "gyroscope"):
        if any(r["sensor"] == sensor for r in summary):
            fig3(summary, paper, sensor, noise_of(a.study, sensor),
                 os.path.join(a.out, f"{a.prefix}_{sensor}.png"))
    if not a.trials:
        return
    trials = read.folder_table(a.trials, "trials.csv")
    sensor = "accelerometer" if any(r["sensor"] == "accelerometer" for r in trials) else "gyroscope"
    true_value = next(num(r["true_value"]) for r in summary if r["sensor"] == sensor
                      and r["parameter"] == "scale_factor" and r["axis"] == "x")
    fig2b(trials, true_value, sensor, os.path.join(a.out, "fig2b.png"))


if __name__ == "__main__":
    main()
