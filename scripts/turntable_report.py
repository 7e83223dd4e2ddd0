#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Writes results/turntable_or_not/report.md: do you need a turntable to calibrate a
gyroscope? From mpcal's outputs only.

The gyroscope by integration (method: integration: the rotations between the
accelerometer's static poses, a handheld log) against MMPM on a turntable (cube26,
both senses) and the known-angle method on a six-face session (method: known_angle:
a turn of known angle about each fixture axis [Ferraris1995]) at the same total time
(mpcal_results/equal_time.py), at several gyro noise levels: --integration, --mmpm
and --known-angle give the three studies' folders, level by level in the same order,
from the best gyroscope to the worst; the level run at the study file's own noise (no
gyroscope.noise.white_sigma_dps override: the ADIS16354's) is the reference. Each
method's Monte Carlo RMS is set against its own bound; the verdict is computed from
the numbers."""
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
# The methods of a level, their names in the table and the plot's styles.
METHODS = (("mmpm", "MMPM", "o-"), ("integration", "integration", "s-"),
           ("known_angle", "known-angle", "^-"))


def gyro_rows(summary):
    return {(r["parameter"], r["axis"]): r for r in summary if r["sensor"] == "gyroscope"}


def mean_over_axes(rows, parameter, column):
    return stats.mean(num(r[column]) for (p, _), r in rows.items() if p == parameter)


def comparison_table(level):
    """Each method's RMS and bound for every gyroscope row, and each method's RMS
    over the integration's."""
    head = ["parameter", "axis", "unit"]
    for _, name, _ in METHODS:
        head += [f"{name} RMS", f"{name} bound"]
    head += [f"{name} / integration" for key, name, _ in METHODS if key != "integration"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for key, r in level["integration"].items():
        cells = [key[0], key[1], r["unit"]]
        for method, _, _ in METHODS:
            m = level[method].get(key)
            cells += ([fmt(num(m["rms_error"])), fmt(num(m["crlb_std"]))] if m
                      else ["– (not seen)", "–"])
        for method, _, _ in METHODS:
            if method == "integration":
                continue
            m = level[method].get(key)
            cells.append(fmt(num(m["rms_error"]) / num(r["rms_error"])) if m else "–")
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def on_bound(*tables):
    ratios = [num(r["rms_to_crlb"]) for t in tables for r in t.values()]
    return min(ratios), max(ratios)


def plot(levels, path):
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    sigmas = [lv["sigma"] for lv in levels]
    for ax, parameter in zip(axes, PARAMETERS):
        for method, name, style in METHODS:
            ax.loglog(sigmas, [mean_over_axes(lv[method], parameter, "rms_error")
                               for lv in levels], style, label=f"{name} RMS")
            ax.loglog(sigmas, [mean_over_axes(lv[method], parameter, "crlb_std")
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
        turns = {p: mean_over_axes(lv["known_angle"], p, "rms_error") /
                 mean_over_axes(lv["integration"], p, "rms_error") for p in PARAMETERS}
        better = verdicts.better_where(turns)
        lines.append(f"- gyro noise {fmt(lv['sigma'])} deg/s: the known-angle turns' "
                     "mean RMS over the axes is " +
                     ", ".join(f"{fmt(w)}x the integration's for {p}"
                               for p, w in turns.items()) +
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
    rot = {m: {k: r for k, r in reference[m].items() if k[0] == "frame_rotation"}
           for m in ("integration", "known_angle")}
    sd = {m: max(num(r["rms_error"]) for r in rows.values()) for m, rows in rot.items()}
    true = max(abs(num(r["true_value"])) for r in rot["integration"].values())
    lines += ["", f"- What a turntable cannot see: the gyroscope's rotation relative to "
              f"the accelerometer, here up to {fmt(true)} deg, recovered with an RMS error of "
              f"at most {fmt(sd['integration'])} deg by the integration and "
              f"{fmt(sd['known_angle'])} deg by the known-angle turns (about the "
              "fixture's axes, which are the accelerometer's here). A turntable's norm "
              "condition is blind to it: a gyroscope calibrated by MMPM keeps that "
              "misalignment whole (its estimates of SF, b and θ are those of the "
              "gyroscope's own axes).", ""]
    return lines


def level(folders):
    """One noise level of {method: folder}: its sigma [deg/s], each method's
    gyroscope rows, whether it is the study's own noise, and the commands."""
    integration = folders["integration"]
    study = read.resolved_study(integration)
    for method, folder in folders.items():
        if read.resolved_study(folder)["gyroscope"]["noise"]["white_sigma_dps"] != \
                study["gyroscope"]["noise"]["white_sigma_dps"]:
            raise SystemExit(f"{integration} and {folder}: not the same gyro noise")
    out = {"sigma": float(study["gyroscope"]["noise"]["white_sigma_dps"]),
           "own": not any(kv.startswith(NOISE_KEY + "=") for kv in read.overrides(integration)),
           "commands": [read.manifest(folders[m])["command"]
                        for m in ("integration", "mmpm", "known_angle")]}
    for method, folder in folders.items():
        out[method] = gyro_rows(read.folder_table(folder))
    return out


def equal_time_design(integration, mmpm, known_angle):
    """(T, poses, N per sense, N per rest, fs) of the three, checked to be at equal
    time."""
    study = read.resolved_study(integration)
    total, poses, fs = equal_time.handheld_log(study)
    initial, motion = float(study["log"]["initial_static_s"]), float(study["log"]["motion_s"])
    n_table = int(read.resolved_study(mmpm)["samples_per_position"])
    expected = equal_time.turntable_samples_per_sense(total, initial, motion, fs)
    if n_table != expected:
        raise SystemExit(f"{mmpm}: {n_table} samples per sense, not the {expected} of the "
                         f"integration's total time {total} s (scripts/turntable_design.py)")
    session = read.resolved_study(known_angle)
    n_rest = int(session["samples_per_position"])
    expected = equal_time.six_face_samples_per_rest(
        total, initial, motion, float(session["log"]["known_angle_turn_s"]), fs)
    if n_rest != expected:
        raise SystemExit(f"{known_angle}: {n_rest} samples per rest, not the {expected} of "
                         f"the integration's total time {total} s "
                         "(scripts/turntable_design.py --method known_angle)")
    return total, poses, n_table, n_rest, fs


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--integration", nargs="+", required=True,
                    help="the integration method's study folders, one per noise level")
    ap.add_argument("--mmpm", nargs="+", required=True,
                    help="MMPM's at the same levels, in the same order")
    ap.add_argument("--known-angle", nargs="+", required=True,
                    help="the known-angle method's at the same levels, in the same order")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    if not len(a.integration) == len(a.mmpm) == len(a.known_angle):
        raise SystemExit("--integration, --mmpm and --known-angle: one folder each per "
                         "noise level")
    os.makedirs(a.out, exist_ok=True)
    levels = [level({"integration": i, "mmpm": m, "known_angle": k})
              for i, m, k in zip(a.integration, a.mmpm, a.known_angle)]
    own = [lv for lv in levels if lv["own"]]
    if len(own) != 1:
        raise SystemExit("exactly one level must be run at the study file's own gyro noise")
    reference = own[0]
    total, poses, n_table, n_rest, fs = equal_time_design(a.integration[0], a.mmpm[0],
                                                          a.known_angle[0])
    config = read.manifest(a.integration[0])["config_source"]
    lo, hi = on_bound(*(lv[m] for lv in levels for m, _, _ in METHODS))
    plot(levels, os.path.join(a.out, "turntable_or_not.png"))
    report = [
        "# Do you need a turntable?", "",
        f"The gyroscope calibrated without a turntable, by the rotations between {poses} "
        f"static poses turned by hand (method `integration`, `{config}`), against MMPM "
        f"on a turntable (cube26, both senses) at the same total time T = {fmt(total, 4)} s "
        f"at {fmt(fs)} Hz: the turntable's {equal_time.TURNTABLE_MOUNTS} mounts get "
        f"{n_table} samples per "
        "sense, after the same initial rest, with a stop and a remount of one motion "
        "each; and against a six-face session in the same time (method `known_angle`: "
        "the same initial rest, the six faces and a full turn of "
        f"{equal_time.KNOWN_ANGLE_TURN_S} s about each fixture axis after its first face, "
        f"each face and each rest after a turn {n_rest} samples). The accelerometer is "
        "calibrated by MPM on the turntable and the handheld log (integration: on the "
        "same poses, its error carried into the gyroscope's weight and bound), by MSPM "
        "on the six faces.", "",
        f"Every Monte Carlo RMS lies within {fmt(lo)}–{fmt(hi)} of its method's own "
        "Cramér–Rao bound (white noise), at every noise level: the three estimators "
        "are efficient, so the comparison is of the procedures, not of the fits.", "",
        f"## At the ADIS16354's noise ({fmt(reference['sigma'])} deg/s per sample)", ""]
    report += comparison_table(reference)
    report += ["", "![RMS against the gyro's noise](turntable_or_not.png)", ""]
    report += verdict(levels, reference)
    report += ["## How this was made", "",
               "The runs of `scripts/reproduce` (the turntable's and the six-face "
               "session's designs: `scripts/turntable_design.py`), this report "
               "`scripts/turntable_report.py`:",
               ""]
    report += [f"- `{c}`" for lv in levels for c in lv["commands"]] + [""]
    with open(os.path.join(a.out, "report.md"), "w") as f:
        f.write("\n".join(report))


if __name__ == "__main__":
    main()
