#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Writes results/turntable_or_not/report.md: do you need a turntable to calibrate a
gyroscope? From mpcal's outputs only.

The gyroscope by integration (method: integration: the rotations between the
accelerometer's static poses, a handheld log) against MMPM on a turntable (cube26,
both senses) at the same total time (mpcal_results/equal_time.py), at several gyro
noise levels: --integration and --mmpm give the two studies' folders, level by level
in the same order, from the best gyroscope to the worst; the level run at the study
file's own noise (no gyroscope.noise.white_sigma_dps override: the ADIS16354's) is
the reference. Each method's Monte Carlo RMS is set against its own bound; the
verdict is computed from the numbers."""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from mpcal_results import equal_time, read, stats, verdicts  # noqa: E402
from mpcal_results.read import num  # noqa: E402
from mpcal_results.text import fmt  # noqa: E402

PARAMETERS = ("scale_factor", "bias", "nonorthogonality")
NOISE_KEY = "gyroscope.noise.white_sigma_dps"


def gyro_rows(summary):
    return {(r["parameter"], r["axis"]): r for r in summary if r["sensor"] == "gyroscope"}


def mean_over_axes(rows, parameter, column):
    return stats.mean(num(r[column]) for (p, _), r in rows.items() if p == parameter)


def comparison_table(mmpm, integration):
    lines = ["| parameter | axis | unit | MMPM RMS | MMPM bound | integration RMS | "
             "integration bound | MMPM / integration |", "|---|---|---|---|---|---|---|---|"]
    for key, r in integration.items():
        m = mmpm.get(key)
        ratio = (num(m["rms_error"]) / num(r["rms_error"])) if m else None
        lines.append(f"| {key[0]} | {key[1]} | {r['unit']} | "
                     f"{fmt(num(m['rms_error'])) if m else '– (not seen)'} | "
                     f"{fmt(num(m['crlb_std'])) if m else '–'} | {fmt(num(r['rms_error']))} | "
                     f"{fmt(num(r['crlb_std']))} | {fmt(ratio)} |")
    return lines


def on_bound(*tables):
    ratios = [num(r["rms_to_crlb"]) for t in tables for r in t.values()]
    return min(ratios), max(ratios)


def plot(levels, path):
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    sigmas = [lv["sigma"] for lv in levels]
    for ax, parameter in zip(axes, PARAMETERS):
        for name, style in (("mmpm", "o-"), ("integration", "s-")):
            ax.loglog(sigmas, [mean_over_axes(lv[name], parameter, "rms_error")
                               for lv in levels], style, label=f"{name} RMS")
            ax.loglog(sigmas, [mean_over_axes(lv[name], parameter, "crlb_std")
                               for lv in levels], "k:", lw=1)
        unit = next(r["unit"] for (p, _), r in levels[0]["mmpm"].items() if p == parameter)
        ax.set_title(f"{parameter} [{unit}]")
        ax.set_xlabel("gyro white noise per sample [deg/s]")
        ax.set_ylabel("RMS error, mean over the axes")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(title="dotted: each one's bound")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def verdict(levels, reference):
    lines = ["## Verdict (computed)", ""]
    for lv in levels:
        wins = {p: mean_over_axes(lv["mmpm"], p, "rms_error") /
                mean_over_axes(lv["integration"], p, "rms_error") for p in PARAMETERS}
        better = verdicts.better_where(wins)
        lines.append(f"- gyro noise {fmt(lv['sigma'])} deg/s: MMPM's mean RMS over the axes "
                     "is " + ", ".join(f"{fmt(w)}x the integration's for {p}"
                                       for p, w in wins.items()) +
                     f": the handheld log is {'better' if better else 'worse'} for "
                     f"{', '.join(better) if better else 'every parameter'}"
                     f"{'' if len(better) in (0, 3) else ' and worse for the rest'}.")
    best, worst = levels[0], levels[-1]
    if best["sigma"] < worst["sigma"]:
        fall = {name: mean_over_axes(worst[name], "scale_factor", "rms_error") /
                mean_over_axes(best[name], "scale_factor", "rms_error")
                for name in ("mmpm", "integration")}
        lines += ["", f"- From {fmt(worst['sigma'])} to {fmt(best['sigma'])} deg/s "
                  f"({fmt(worst['sigma'] / best['sigma'])}x less gyro noise) MMPM's SF "
                  f"RMS falls {fmt(fall['mmpm'])}x, the integration's "
                  f"{fmt(fall['integration'])}x: the integration's reference is the "
                  "accelerometer's gravity directions, whose noise is the same at every "
                  "level, and with a good gyroscope they, not the gyro, limit it; a "
                  "turntable's rate has no such noise."]
    rot = {k: r for k, r in reference["integration"].items() if k[0] == "frame_rotation"}
    sd = max(num(r["rms_error"]) for r in rot.values())
    true = max(abs(num(r["true_value"])) for r in rot.values())
    lines += ["", f"- What only the integration sees: the gyroscope's rotation relative to "
              f"the accelerometer, here up to {fmt(true)} deg, recovered with an RMS error of "
              f"at most {fmt(sd)} deg. A turntable's norm condition is blind to it: a "
              "gyroscope calibrated by MMPM keeps that misalignment whole (its "
              "estimates of SF, b and θ are those of the gyroscope's own axes).", ""]
    return lines


def level(integration, mmpm):
    """One noise level: its sigma [deg/s], both methods' gyroscope rows, whether it is
    the study's own noise, and the two commands."""
    study = read.resolved_study(integration)
    if read.resolved_study(mmpm)["gyroscope"]["noise"]["white_sigma_dps"] != \
            study["gyroscope"]["noise"]["white_sigma_dps"]:
        raise SystemExit(f"{integration} and {mmpm}: not the same gyro noise")
    return {"sigma": float(study["gyroscope"]["noise"]["white_sigma_dps"]),
            "own": not any(kv.startswith(NOISE_KEY + "=") for kv in read.overrides(integration)),
            "integration": gyro_rows(read.folder_table(integration)),
            "mmpm": gyro_rows(read.folder_table(mmpm)),
            "commands": [read.manifest(f)["command"] for f in (integration, mmpm)]}


def equal_time_design(integration, mmpm):
    """(T, poses, N per sense, fs) of the pair, checked to be at equal time."""
    study = read.resolved_study(integration)
    total, poses, fs = equal_time.handheld_log(study)
    n_table = int(read.resolved_study(mmpm)["samples_per_position"])
    expected = equal_time.turntable_samples_per_sense(
        total, float(study["log"]["initial_static_s"]), float(study["log"]["motion_s"]), fs)
    if n_table != expected:
        raise SystemExit(f"{mmpm}: {n_table} samples per sense, not the {expected} of the "
                         f"integration's total time {total} s (scripts/turntable_design.py)")
    return total, poses, n_table, fs


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--integration", nargs="+", required=True,
                    help="the integration method's study folders, one per noise level")
    ap.add_argument("--mmpm", nargs="+", required=True,
                    help="MMPM's at the same levels, in the same order")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    if len(a.integration) != len(a.mmpm):
        raise SystemExit("--integration and --mmpm: one folder each per noise level")
    os.makedirs(a.out, exist_ok=True)
    levels = [level(i, m) for i, m in zip(a.integration, a.mmpm)]
    own = [lv for lv in levels if lv["own"]]
    if len(own) != 1:
        raise SystemExit("exactly one level must be run at the study file's own gyro noise")
    reference = own[0]
    total, poses, n_table, fs = equal_time_design(a.integration[0], a.mmpm[0])
    config = read.manifest(a.integration[0])["config_source"]
    lo, hi = on_bound(*(t for lv in levels for t in (lv["mmpm"], lv["integration"])))
    plot(levels, os.path.join(a.out, "turntable_or_not.png"))
    report = [
        "# Do you need a turntable?", "",
        f"The gyroscope calibrated without a turntable, by the rotations between {poses} "
        f"static poses turned by hand (method `integration`, `{config}`), against MMPM "
        f"on a turntable (cube26, both senses) at the same total time T = {fmt(total, 4)} s "
        f"at {fmt(fs)} Hz: the turntable's {equal_time.TURNTABLE_MOUNTS} mounts get "
        f"{n_table} samples per "
        "sense, after the same initial rest, with a stop and a remount of one motion "
        "each. The accelerometer is calibrated by MPM in both (integration: on the same "
        "poses, its error carried into the gyroscope's weight and bound).", "",
        f"Every Monte Carlo RMS lies within {fmt(lo)}–{fmt(hi)} of its method's own "
        "Cramér–Rao bound (white noise), at every noise level: both estimators are "
        "efficient, so the comparison is of the procedures, not of the fits.", "",
        f"## At the ADIS16354's noise ({fmt(reference['sigma'])} deg/s per sample)", ""]
    report += comparison_table(reference["mmpm"], reference["integration"])
    report += ["", "![RMS against the gyro's noise](turntable_or_not.png)", ""]
    report += verdict(levels, reference)
    report += ["## How this was made", "",
               "The runs of `scripts/reproduce` (the turntable's design: "
               "`scripts/turntable_design.py`), this report `scripts/turntable_report.py`:",
               ""]
    report += [f"- `{c}`" for lv in levels for c in lv["commands"]] + [""]
    with open(os.path.join(a.out, "report.md"), "w") as f:
        f.write("\n".join(report))


if __name__ == "__main__":
    main()
