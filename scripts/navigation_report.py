#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Writes results/navigation/report.md: what calibration buys in the field, from
mpcal's outputs only.

For the ADIS16354 population (adis16354_population.yaml, [Paper, Table 3]), each
method calibrates the same drawn sensors (one seed): --studies gives the folders of
`mpcal run`, e.g. SPM, MSPM and MPM/MMPM on cube26 and on the best 14-position design
(--design, `mpcal design`'s A-optimal 14); each is named by its methods and positions.
Each study's navigation.csv gives the horizontal position error of the residuals after
each outage; the raw sensor (0 - true) is the same in every study (checked here). The
report tabulates RMS and p99 after 10, 60 and 300 s, the source that dominates after
calibration, the joint yield against the study's spec (yield.csv), and the check of
the first-order budget ([Paper, Eq. (1)]) against the strapdown propagation. The
figure plots the median error against the outage with a p5-p95 band. Every study's
command is listed in the report."""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from mpcal_results import read, verdicts  # noqa: E402
from mpcal_results.read import num  # noqa: E402
from mpcal_results.text import fmt  # noqa: E402

REPORTED = (10.0, 60.0, 300.0)
SCENARIOS = ("stationary", "moving")
CHECK_STUDY = "MPM/MMPM, cube26"  # the calibration whose terms and Eq. (1) are shown


def study_label(folder, design):
    """"SPM, cube26", "MPM/MMPM, best 14", ...: the study's methods and positions."""
    study = read.resolved_study(folder)
    methods = list(dict.fromkeys(study[s]["method"].upper()
                                 for s in ("accelerometer", "gyroscope")))
    positions = str(study["positions"])
    if design and positions == design:
        positions = f"best {len(read.positions_text(design)) - 1}"
    return f"{'/'.join(methods)}, {positions}"


def cells(folder):
    """navigation.csv as {(scenario, duration, calibration, quantity): row}."""
    rows = read.folder_table(folder, "navigation.csv")
    return {(r["scenario"], float(r["duration_s"]), r["calibration"], r["quantity"]): r
            for r in rows}


def raw_cells(table):
    return {k: v for k, v in table.items() if k[2] == "uncalibrated"}


def dominant(table, scenario, duration):
    """The source with the largest RMS after calibration, and that RMS."""
    name, rms = verdicts.dominant({k[3]: num(r["rms_m"]) for k, r in table.items()
                                   if k[:3] == (scenario, duration, "calibrated")
                                   and not k[3].endswith("_total")})
    return name.replace("_", " "), rms


def position_table(results, scenario):
    head = "| calibration |" + "".join(f" RMS {d:g} s | p99 {d:g} s |" for d in REPORTED)
    lines = [head, "|---|" + "---|---|" * len(REPORTED)]
    first = next(iter(results.values()))
    rows = [("none (raw sensor)", first, "uncalibrated")]
    rows += [(label, table, "calibrated") for label, table in results.items()]
    for label, table, calibration in rows:
        cells_ = []
        for d in REPORTED:
            r = table[(scenario, d, calibration, "strapdown_total")]
            cells_ += [fmt(num(r["rms_m"])), fmt(num(r["p99_m"]))]
        lines.append(f"| {label} | " + " | ".join(cells_) + " |")
    return "\n".join(lines)


def dominant_table(results, scenario):
    lines = ["| calibration |" + "".join(f" {d:g} s |" for d in REPORTED),
             "|---|" + "---|" * len(REPORTED)]
    for label, table in results.items():
        parts = []
        for d in REPORTED:
            name, rms = dominant(table, scenario, d)
            parts.append(f"{name} ({fmt(rms)} m)")
        lines.append(f"| {label} | " + " | ".join(parts) + " |")
    return "\n".join(lines)


def check_table(table, durations):
    """The budget against the strapdown: the ratio of their RMS per duration, and
    the largest |ratio - 1| of each calibration."""
    lines = ["| scenario | calibration |" + "".join(f" {d:g} s |" for d in durations),
             "|---|---|" + "---|" * len(durations)]
    ratios = {"calibrated": [], "uncalibrated": []}
    for scenario in SCENARIOS:
        for calibration in ("calibrated", "uncalibrated"):
            parts = []
            for d in durations:
                first = num(table[(scenario, d, calibration, "first_order_total")]["rms_m"])
                full = num(table[(scenario, d, calibration, "strapdown_total")]["rms_m"])
                ratio = first / full if full else None
                parts.append(fmt(ratio, 4))
                ratios[calibration].append(ratio)
            lines.append(f"| {scenario} | {calibration} | " + " | ".join(parts) + " |")
    return "\n".join(lines), {c: verdicts.worst_relative_gap(r) for c, r in ratios.items()}


SOURCES = ("accelerometer_bias", "accelerometer_scale_factor",
           "accelerometer_non_orthogonality", "gyroscope_bias", "gyroscope_scale_factor",
           "gyroscope_non_orthogonality", "first_order_total", "strapdown_total")


def terms_table(table, duration):
    """Each term's RMS and p99 [m] at one duration, raw and calibrated."""
    lines = ["| term |" + "".join(f" {s} {c}: RMS | p99 |" for s in SCENARIOS
                                  for c in ("raw", "calibrated")),
             "|---|" + "---|---|" * 4]
    for q in SOURCES:
        parts = []
        for scenario in SCENARIOS:
            for calibration in ("uncalibrated", "calibrated"):
                r = table[(scenario, duration, calibration, q)]
                parts += [fmt(num(r["rms_m"])), fmt(num(r["p99_m"]))]
        lines.append(f"| {q.replace('_', ' ')} | " + " | ".join(parts) + " |")
    return "\n".join(lines)


def yield_rows(folder):
    """The joint yield of each sensor (yield.csv) as (yield, "low – high"), %."""
    return {r["sensor"]: (fmt(num(r["yield_pct"])),
                          f"{fmt(num(r['yield_ci_low_pct']))} – {fmt(num(r['yield_ci_high_pct']))}")
            for r in read.folder_table(folder, "yield.csv")}


def plot(results, durations, path):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    first = next(iter(results.values()))
    series = [("none (raw)", first, "uncalibrated")]
    series += [(label, t, "calibrated") for label, t in results.items()]
    for ax, scenario in zip(axes, SCENARIOS):
        for label, table, calibration in series:
            rows = [table[(scenario, d, calibration, "strapdown_total")] for d in durations]
            median = [num(r["p50_m"]) for r in rows]
            low, high = [num(r["p5_m"]) for r in rows], [num(r["p95_m"]) for r in rows]
            line, = ax.plot(durations, median, marker="o", ms=3, label=label)
            ax.fill_between(durations, low, high, color=line.get_color(), alpha=0.15)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(scenario)
        ax.set_xlabel("outage Δt [s]")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("horizontal position error [m] (median, p5–p95)")
    axes[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    p = argparse.ArgumentParser(description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--studies", nargs="+", required=True,
                   help="the mpcal run folders of the population, one per calibration")
    p.add_argument("--design", help="the positions CSV to call 'best N' (mpcal design's)")
    p.add_argument("--out", required=True)
    args = p.parse_args()
    labels = {folder: study_label(folder, args.design) for folder in args.studies}
    results = {labels[folder]: cells(folder) for folder in args.studies}
    raws = [raw_cells(t) for t in results.values()]
    if any(r != raws[0] for r in raws):
        raise SystemExit("the raw sensors differ between studies: not one population")
    manifests = [read.manifest(folder) for folder in args.studies]
    if len({(m["config_source"], m["seed"], m["trials_done"]) for m in manifests}) != 1:
        raise SystemExit("the studies are not of one study file, seed and trials")
    first = next(iter(results.values()))
    durations = sorted({k[1] for k in first})
    plot(results, durations, os.path.join(args.out, "navigation.png"))
    check_study = CHECK_STUDY
    check, worst = check_table(results[check_study],
                               [d for d in REPORTED if d in durations])
    yields = {labels[folder]: yield_rows(folder) for folder in args.studies}

    with open(os.path.join(args.out, "report.md"), "w") as f:
        f.write("# What calibration buys in the field\n\n")
        f.write(
            f"A population of ADIS16354 parts ([Paper, Table 3]: "
            f"`{manifests[0]['config_source']}`), "
            f"{manifests[0]['trials_done']} sensors drawn once and calibrated by each method; the "
            "horizontal position error a strapdown INS accumulates in an outage from "
            "each calibration's residuals (estimate − true) and from the raw sensor's "
            "(0 − true, the same sensors in every study). SPM uses the six faces "
            "among cube26's mounts (its ±axis positions) and leaves the "
            "non-orthogonality uncorrected; MSPM and MPM/MMPM use every mount. "
            "Stationary: level, at rest. "
            "Moving: the config's speed after its turn, the IMU at its mount "
            "attitude (`experiments/navigation/navigation_error.h` states both, and "
            "the flat, non-rotating Earth both propagations assume). Errors by the "
            "full strapdown propagation (`sim/strapdown.h`).\n\n")
        for scenario in SCENARIOS:
            f.write(f"## {scenario}: position error [m]\n\n")
            f.write(position_table(results, scenario) + "\n\n")
            f.write(f"The source that dominates after calibration ({scenario}; "
                    "its RMS):\n\n" + dominant_table(results, scenario) + "\n\n")
        f.write("![position error against the outage](navigation.png)\n\n")
        f.write(f"## Each term after 60 s ({check_study})\n\n"
                "The first-order budget's sources one by one (each alone: the totals "
                "are of their vector sum), then its total and the strapdown's:\n\n"
                + terms_table(results[check_study], 60.0) + "\n\n")
        f.write("## Yield against the spec\n\n"
                "The share of the drawn sensors whose every limited parameter ends "
                "within the config's `spec` (exact 95 % binomial interval):\n\n"
                "| calibration | accelerometer, % | gyroscope, % |\n|---|---|---|\n")
        for label, y in yields.items():
            a, g = y.get("accelerometer", ("–", "")), y.get("gyroscope", ("–", ""))
            f.write(f"| {label} | {a[0]} ({a[1]}) | {g[0]} ({g[1]}) |\n")
        f.write(
            "\n## Eq. (1) against the strapdown\n\n"
            "RMS of the first-order budget over RMS of the full strapdown "
            f"propagation ({check_study}'s calibration; the raw sensor is every "
            "study's):"
            "\n\n" + check + "\n\n")
        f.write(
            f"After calibration the two agree to {fmt(100 * worst['calibrated'], 2)} % "
            "or better at every duration: the budget is exact to first order, and "
            "what it neglects is of second order: products of residuals, the "
            "attitude error's second order, the heading drift turning the tilt, and "
            "the residual times the sensor's own scale factor and angles (the "
            "T̂⁻¹ ≈ I of navigation_error.h, ~3e-3 of a term for a Table 3 sensor). "
            "For the raw sensor the attitude error reaches tens of "
            f"degrees and the budget is off by up to {fmt(100 * worst['uncalibrated'], 2)} "
            "%: Eq. (1) holds for calibrated sensors, not for raw MEMS over long "
            "outages. Both assume a flat, non-rotating Earth: no Schuler feedback "
            "(which would bound the tilt-driven growth: g b t³/6 overstates it by "
            "(ω_s t)²/20 = 0.7 % at 300 s), no Coriolis, no vertical channel.\n\n")
        f.write("## Commands\n\n```\n" + "\n".join(m["command"] for m in manifests) +
                "\n```\n")


if __name__ == "__main__":
    main()
