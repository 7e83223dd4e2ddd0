#!/usr/bin/env python3
"""Figures of the sample_size_sweep study ([Paper, Fig. 3, Fig. 2b]) from its CSV
outputs only: fig3_<sensor>.png (relative RMS of the scale factor against N, with the
95 % band, the CRLB, a 1/sqrt(N) guide and the paper's N = 4100 value) and fig2b.png
(every trial's SF_x estimate at two sample sizes, with their means)."""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

AXES = ("x", "y", "z")
COLORS = {"x": "tab:blue", "y": "tab:orange", "z": "tab:green"}


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(text):
    return float(text) if text else None


def fig3(summary, paper, sensor, out):
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for axis in AXES:
        rows = [r for r in summary if r["sensor"] == sensor and r["parameter"] == "scale_factor"
                and r["axis"] == axis and num(r["relative_rms_pct"])]
        n = [int(r["samples_per_position"]) for r in rows]
        mc = [num(r["relative_rms_pct"]) for r in rows]
        lo = [num(r["relative_rms_ci_low_pct"]) for r in rows]
        hi = [num(r["relative_rms_ci_high_pct"]) for r in rows]
        crlb = [100 * num(r["crlb_std"]) / abs(num(r["true_value"])) for r in rows]
        ax.fill_between(n, lo, hi, color=COLORS[axis], alpha=0.25, lw=0)
        ax.plot(n, mc, "o-", color=COLORS[axis], ms=3, lw=1, label=f"Monte Carlo SF_{axis}")
        if axis == "x":
            ax.plot(n, crlb, "k--", lw=1.4, zorder=5, label="Cramér–Rao bound (white noise)")
            guide = [crlb[0] * (n[0] / k) ** 0.5 * 1.6 for k in n]
            ax.plot(n, guide, ":", color="gray", lw=1, label="1/√N guide")
        if (sensor, axis) in paper:
            ax.plot([4100], [paper[(sensor, axis)]], "*", color=COLORS[axis], ms=11,
                    mec="k", label=f"paper, Table 1, SF_{axis}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("samples per position N")
    ax.set_ylabel("relative RMS error of SF, %")
    ax.set_title(f"{sensor}: SF error against sample size (cf. [Paper, Fig. 3])", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def fig2b(trials, true_value, sensor, out):
    sizes = sorted({int(r["samples_per_position"]) for r in trials})
    fig, axes = plt.subplots(1, len(sizes), figsize=(4.0 * len(sizes), 3.6), sharey=True)
    axes = axes if len(sizes) > 1 else [axes]
    for ax, n in zip(axes, sizes):
        values = [num(r["scale_factor_x"]) for r in trials
                  if r["sensor"] == sensor and int(r["samples_per_position"]) == n
                  and r["status"] == "converged"]
        values = values[:2000]
        mean = sum(values) / len(values)
        ax.plot(range(len(values)), values, ".", ms=2, alpha=0.5, color="tab:blue")
        ax.axhline(mean, color="k", lw=1.2, label=f"mean {mean:.4g}")
        ax.axhline(true_value, color="r", ls=":", lw=1.2, label=f"true {true_value:.4g}")
        ax.set_title(f"N = {n}")
        ax.set_xlabel("trial")
        ax.legend(fontsize=8)
    axes[0].set_ylabel(f"{sensor} SF_x estimate")
    fig.suptitle("per-trial estimates of SF_x (cf. [Paper, Fig. 2b])", fontsize=10)
    fig.tight_layout()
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
    summary = read(os.path.join(a.study, "summary.csv"))
    paper = {(r["sensor"], r["axis"]): float(r["relative_rms_pct"]) for r in read(a.paper)
             if r["parameter"] == "scale_factor"}
    os.makedirs(a.out, exist_ok=True)
    for sensor in ("accelerometer", "gyroscope"):
        if any(r["sensor"] == sensor for r in summary):
            fig3(summary, paper, sensor, os.path.join(a.out, f"{a.prefix}_{sensor}.png"))
    if not a.trials:
        return
    trials = read(os.path.join(a.trials, "trials.csv"))
    sensor = "accelerometer" if any(r["sensor"] == "accelerometer" for r in trials) else "gyroscope"
    true_value = next(num(r["true_value"]) for r in summary if r["sensor"] == sensor
                      and r["parameter"] == "scale_factor" and r["axis"] == "x")
    fig2b(trials, true_value, sensor, os.path.join(a.out, "fig2b.png"))


if __name__ == "__main__":
    main()
