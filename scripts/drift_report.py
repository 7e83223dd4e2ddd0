#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Writes results/drift/report.md: the bound and the best estimator under drift, from
mpcal's outputs only.

1. Error against the sample size N: the paper's diagonal G (--diagonal, a
   sample_size_sweep) and the full weight (--full, the same sweep with weighting: full)
   against the full-noise bound and the white one: is the plateau in the data or in
   the estimator?
2. The order of the positions of the reference design: as listed, random orders, and
   the order found by a search of pairwise swaps (--order: `mpcal order`'s folder).
3. The number of positions and their dwell at the reference design's total time,
   from the bound (each set in its searched order), against the Allan minimum
   (--allan: `mpcal allan`'s folders).
4. Monte Carlo at the designs `mpcal order` named in monte_carlo.txt (--monte-carlo:
   the `mpcal run` folders of those designs, in that order)."""
import argparse
import math
import os

from drift_figures import plot_dwell, plot_sample_size
from mpcal_results import read, stats, verdicts
from mpcal_results.read import num
from mpcal_results.text import fmt

SENSORS = ("accelerometer", "gyroscope")
KEY_PARAMETERS = (("scale_factor", "x"), ("bias", "x"), ("nonorthogonality", "zx"))
LO_N, HI_N = 7000, 20000


def row_at(summary, sensor, parameter, axis, n):
    return read.one(summary, sensor=sensor, parameter=parameter, axis=axis,
                    samples_per_position=str(n))


def relative_bound(row):
    return num(row["crlb_full_noise_std"]) / abs(num(row["true_value"])) * 100


def sample_size_section(diagonal, full, out_dir):
    """Section 1's table and its figure."""
    ns = sorted({int(r["samples_per_position"]) for r in full})
    show = [n for n in ns if n in (500, 2000, 4100, 7000, 10000, 20000)]
    lines = ["| sensor | parameter | N | diagonal G: RMS, % | full weight: RMS, % | "
             "full-noise CRLB, % | white CRLB, % | diagonal / full-noise CRLB | "
             "full / full-noise CRLB |", "|---|---|---|---|---|---|---|---|---|"]
    for sensor in SENSORS:
        for parameter, axis in KEY_PARAMETERS:
            for n in show:
                d, f = (row_at(t, sensor, parameter, axis, n) for t in (diagonal, full))
                lines.append(
                    f"| {sensor} | {parameter} {axis} | {n} | {fmt(num(d['relative_rms_pct']))} | "
                    f"{fmt(num(f['relative_rms_pct']))} | {fmt(relative_bound(f))} | "
                    f"{fmt(num(f['crlb_std']) / abs(num(f['true_value'])) * 100)} | "
                    f"{fmt(num(d['rms_to_crlb_full_noise']))} | "
                    f"{fmt(num(f['rms_to_crlb_full_noise']))} |")
    plot_sample_size(diagonal, full, SENSORS, KEY_PARAMETERS,
                     os.path.join(out_dir, "drift_sample_size.png"))
    return lines


def plateau(diagonal, full):
    """Per sensor and key parameter: the ratio at N = HI_N over N = LO_N of the
    full-noise bound, the white bound, and the RMS of each weighting."""
    out = {}
    for sensor in SENSORS:
        for parameter, axis in KEY_PARAMETERS:
            a, b = (row_at(full, sensor, parameter, axis, n) for n in (LO_N, HI_N))
            c, d = (row_at(diagonal, sensor, parameter, axis, n) for n in (LO_N, HI_N))
            out[(sensor, parameter, axis)] = {
                "bound": num(b["crlb_full_noise_std"]) / num(a["crlb_full_noise_std"]),
                "white": num(b["crlb_std"]) / num(a["crlb_std"]),
                "full": num(b["rms_error"]) / num(a["rms_error"]),
                "diagonal": num(d["rms_error"]) / num(c["rms_error"])}
    return out


def plateau_lines(p):
    lines = ["", f"From N = {LO_N} to N = {HI_N} (ratio of the value at {HI_N} to that at "
             f"{LO_N}; white noise alone would give √({LO_N}/{HI_N}) = "
             f"{fmt(math.sqrt(LO_N / HI_N))}):", "",
             "| sensor | parameter | full-noise bound | white bound | full weight RMS | "
             "diagonal G RMS |", "|---|---|---|---|---|---|"]
    for (sensor, parameter, axis), r in p.items():
        lines.append(f"| {sensor} | {parameter} {axis} | {fmt(r['bound'])} | "
                     f"{fmt(r['white'])} | {fmt(r['full'])} | {fmt(r['diagonal'])} |")
    flat = [k for k, r in p.items() if verdicts.bound_is_flat(r["bound"])]
    lines += ["", "Verdict — " + (
        "**the plateau is in the data**: for " + ", ".join(f"{s} {q} {x}" for s, q, x in flat) +
        " the bound itself gains less than 10 % from 7000 to 20000 samples, so no "
        "estimator can do better there; the full weight follows the bound."
        if flat else
        "**the plateau is in the estimator**: the bound still falls by more than 10 % "
        "from 7000 to 20000 samples for every key parameter.") +
        f" (Threshold: a bound ratio above {verdicts.FLAT_BOUND:g}.)"]
    worse = [k for k, r in p.items()
             if verdicts.grows_beyond_the_bound(r["diagonal"], r["bound"])]
    if worse:
        lines[-1] += (" The paper's diagonal G does worse than flat: its error grows by more "
                      "than the bound's (by over 5 %) for " +
                      ", ".join(f"{s} {q} {x}" for s, q, x in worse) +
                      ", since with more samples the white weight trusts the means more "
                      "while their drift error does not shrink.")
    return lines + [""]


def by_order(orders):
    """orders.csv as {order: {"value": J, "bounds": {sensor: B}, "row": a row}} for the
    listed and searched orders, and the J of the random ones in the order drawn."""
    out, randoms = {}, {}
    for r in orders:
        if r["order"] == "random":
            randoms.setdefault(r["draw"], float(r["objective"]))
            continue
        o = out.setdefault(r["order"], {"value": float(r["objective"]), "bounds": {}, "row": r})
        o["bounds"][r["sensor"]] = float(r["mean_relative_crlb_full_noise_pct"])
    return out, list(randoms.values())


def order_section(order_dir, designs):
    orders, randoms = by_order(read.folder_table(order_dir, "orders.csv"))
    listed, searched = orders["listed"], orders["searched"]
    reference, samples = listed["row"]["positions"], listed["row"]["samples_per_position"]
    passes = searched["row"]["passes"]
    best_path = designs[1][0].split("=", 1)[1]
    randoms.sort()
    lines = ["## 2. The order of the positions", "",
             f"{reference}, {samples} samples a position. J = the mean over both "
             "sensors of their mean relative full-noise bound (over the nine parameters) "
             f"divided by that of {reference} as listed: below 1 is better.", "",
             "| order | J | accelerometer, % | gyroscope, % |", "|---|---|---|---|",
             f"| as listed | {fmt(listed['value'])} | {fmt(listed['bounds']['accelerometer'])} | "
             f"{fmt(listed['bounds']['gyroscope'])} |",
             f"| {len(randoms)} random orders: best / median / worst | "
             f"{fmt(randoms[0])} / {fmt(randoms[len(randoms) // 2])} / {fmt(randoms[-1])} | "
             "| |",
             f"| searched (pairwise swaps from the listed order, {passes} passes) | "
             f"{fmt(searched['value'])} | {fmt(searched['bounds']['accelerometer'])} | "
             f"{fmt(searched['bounds']['gyroscope'])} |", "",
             f"The searched order is `{best_path}`.", ""]
    return lines


def equal_time_rows(order_dir):
    """equal_time.csv as one dict per set: spec, n, samples, dwell, listed and searched
    bounds per sensor, the order's file."""
    rows = {}
    for r in read.folder_table(order_dir, "equal_time.csv"):
        row = rows.setdefault(r["positions"], {
            "spec": r["positions"], "n": int(r["count"]),
            "samples": int(r["samples_per_position"]), "dwell": float(r["dwell_s"]),
            "total": float(r["total_s"]), "listed": {}, "searched": {},
            "path": os.path.join(order_dir, r["searched_order_csv"])})
        row["listed"][r["sensor"]] = float(r["listed_mean_relative_crlb_full_noise_pct"])
        row["searched"][r["sensor"]] = float(r["searched_mean_relative_crlb_full_noise_pct"])
    return list(rows.values())


def allan_minima(folders):
    """tau [s] of the least Allan deviation (axis x) per sensor, from the folders'
    names (mpcal allan's outputs for each sensor)."""
    out = {}
    for folder in folders:
        best = stats.allan_minimum(read.folder_table(folder, "allan.csv"))
        sensor = next(s for s in SENSORS if s in os.path.basename(os.path.normpath(folder)))
        out[sensor] = float(best["tau_s"])
    return out


def dwell_section(order_dir, allan, out_dir):
    study = read.resolved_study(order_dir)
    fs, tr = study["sample_rate_hz"], study["transition_s"]
    rows = equal_time_rows(order_dir)
    best = {s: min(rows, key=lambda r: r["searched"][s]) for s in SENSORS}
    lines = ["## 3. Number of positions and dwell at equal total time", "",
             f"Total time {fmt(rows[0]['total'], 4)} s ({study['positions']} × "
             f"({study['samples_per_position']} samples at {fs} Hz + {tr} s to turn)); "
             f"n positions then dwell T/n − {tr} s each. "
             "Mean relative full-noise bound over the nine parameters, %, each set as "
             "listed and in its searched order.", "",
             "| positions | n | dwell, s | samples | accelerometer: listed / searched | "
             "gyroscope: listed / searched |", "|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['spec']} | {r['n']} | {fmt(r['dwell'])} | {r['samples']} | "
                     f"{fmt(r['listed']['accelerometer'])} / {fmt(r['searched']['accelerometer'])} | "
                     f"{fmt(r['listed']['gyroscope'])} / {fmt(r['searched']['gyroscope'])} |")
    lines += [""]
    for s in SENSORS:
        tau = allan.get(s)
        lines.append(f"- {s}: least bound with {best[s]['spec']} (n = {best[s]['n']}), a dwell "
                     f"of {fmt(best[s]['dwell'])} s" +
                     (f"; the Allan deviation of the same noise is least at τ = {fmt(tau)} s, "
                      f"so the best dwell is {fmt(best[s]['dwell'] / tau)} τ" if tau else "") +
                     ".")
    plot_dwell(rows, SENSORS, allan, os.path.join(out_dir, "drift_dwell.png"))
    lines += ["", "![bound against dwell](drift_dwell.png)", ""]
    return lines


def mean_relative(summary, sensor, column):
    return stats.mean(num(r[column]) for r in summary if r["sensor"] == sensor)


def monte_carlo_section(designs, runs, diagonal, diagonal_folder):
    if len(designs) != len(runs):
        raise SystemExit(f"monte_carlo.txt names {len(designs)} designs, "
                         f"--monte-carlo gives {len(runs)} folders")
    lines = ["## 4. Monte Carlo at the designs", "",
             "`mpcal run` with `weighting: full`; mean over the nine parameters of the "
             "relative RMS, % (RMS / full-noise bound, mean).", "",
             "| design | samples | accelerometer | gyroscope |", "|---|---|---|---|"]
    results = []
    for (positions, samples, label), out in zip(designs, runs):
        summary = read.folder_table(out)
        cells = [f"{fmt(mean_relative(summary, s, 'relative_rms_pct'))} "
                 f"({fmt(mean_relative(summary, s, 'rms_to_crlb_full_noise'))})" for s in SENSORS]
        results.append({s: mean_relative(summary, s, "relative_rms_pct") for s in SENSORS})
        lines.append(f"| {label} (`{out}`) | {samples.split('=', 1)[1]} | {cells[0]} | "
                     f"{cells[1]} |")
    gains = {s: results[0][s] / min(r[s] for r in results) for s in SENSORS}
    lines += ["", "Gain of the best design over the reference at equal total time (reference "
              "RMS over the best): " + "; ".join(f"{s} {fmt(g)}×" for s, g in gains.items()) +
              "."]
    n = designs[0][1].split("=", 1)[1]
    paper = read.where(diagonal, samples_per_position=n)
    if paper:
        procedure = {s: mean_relative(paper, s, "relative_rms_pct") for s in SENSORS}
        lines[-1] += (
            " The paper's own procedure, the diagonal G on the reference as listed "
            f"(`{diagonal_folder}` at N = {n}), has " +
            "; ".join(f"{s} {fmt(procedure[s])} % ({fmt(procedure[s] / min(r[s] for r in results))}× "
                      "the best)" for s in SENSORS) + ".")
    return lines + [""]


def header(a, order_manifest, transition_s):
    overrides = ", ".join(f"`{kv}`" for kv in read.overrides(a.order)) or "none"
    return ["# Drift: the bound and the best estimator", "",
            "The noise of `" + order_manifest["config_source"] + "` (white noise, bias "
            f"instability, rate random walk; {transition_s} s between positions), "
            f"overrides: {overrides}. Every "
            "bound here is the Cramér–Rao bound under that whole noise model (the "
            "full-noise columns of crlb.csv and summary.csv); the white bound is the one "
            "of white noise alone.", "",
            "## 1. Error against the samples per position", "",
            f"`{a.diagonal}`: the paper's diagonal G; `{a.full}`: the same sweep with "
            "`weighting: full` (the covariance of the positions' means under the whole "
            "noise model). Relative RMS and bounds in % of the true value.", "",
            "![error against N](drift_sample_size.png)", ""]


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--order", required=True, help="the --out folder of mpcal order")
    ap.add_argument("--monte-carlo", nargs="+", required=True,
                    help="the mpcal run folders of monte_carlo.txt's designs, in order")
    ap.add_argument("--diagonal", required=True, help="sample-size sweep, diagonal G")
    ap.add_argument("--full", required=True, help="the same sweep, weighting: full")
    ap.add_argument("--allan", nargs="+", default=[], help="mpcal allan outputs")
    ap.add_argument("--out", required=True, help="the folder for report.md and its figures")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    order_manifest = read.manifest(a.order)
    designs = read.tab_lines(os.path.join(a.order, "monte_carlo.txt"))
    diagonal, full = read.folder_table(a.diagonal), read.folder_table(a.full)
    report = header(a, order_manifest, read.resolved_study(a.order)["transition_s"])
    report += sample_size_section(diagonal, full, a.out)
    report += plateau_lines(plateau(diagonal, full))
    report += order_section(a.order, designs)
    report += dwell_section(a.order, allan_minima(a.allan), a.out)
    report += monte_carlo_section(designs, a.monte_carlo, diagonal, a.diagonal)
    report += ["## How this was made", "",
               f"The bounds: `{order_manifest['command']}` (the order search in process, "
               "every order and set above); the Monte Carlo runs:", ""]
    report += [f"- `{read.manifest(folder)['command']}`" for folder in a.monte_carlo] + [""]
    with open(os.path.join(a.out, "report.md"), "w") as f:
        f.write("\n".join(report))


if __name__ == "__main__":
    main()
