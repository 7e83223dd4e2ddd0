#!/usr/bin/env python3
"""Writes results/drift/: the bound and the best estimator under drift.

1. Error against the sample size N: the paper's diagonal G (--diagonal, a
   sample_size_sweep) and the full weight (--full, the same sweep with weighting: full)
   against the full-noise bound and the white one: is the plateau in the data or in
   the estimator?
2. The order of the positions (the reference design of --config): as listed, random
   orders, and the order found by a search of pairwise swaps.
3. The number of positions and their dwell at the reference design's total time,
   from the bound (each set in its searched order), against the Allan minimum.
4. Monte Carlo at the best design against the reference.
The bound is `mpcal crlb`'s (crlb.csv, full-noise columns); the Monte Carlo is
`mpcal run`'s. Every mpcal command run is listed in the report."""
import argparse
import math
import os
import random
import subprocess

from drift_figures import plot_dwell, plot_sample_size
from result_tables import fmt, num, read

SENSORS = ("accelerometer", "gyroscope")
KEY_PARAMETERS = (("scale_factor", "x"), ("bias", "x"), ("nonorthogonality", "zx"))


class Mpcal:
    """Runs mpcal with the study's overrides; remembers the distinct commands."""

    def __init__(self, binary, config, sets, scratch):
        self.binary, self.config, self.sets, self.scratch = binary, config, sets, scratch
        self.commands = []

    def _run(self, verb, extra, out):
        args = [self.binary, verb, self.config, "--out", out, *self.sets, *extra]
        subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
        return args

    def bound(self, extra):
        """Mean relative full-noise bound [%] over the nine parameters, per sensor."""
        out = os.path.join(self.scratch, "crlb")
        self._run("crlb", extra, out)
        rows = read(os.path.join(out, "crlb.csv"))
        return {s: sum(num(r["relative_crlb_full_noise_pct"]) for r in rows
                       if r["sensor"] == s) / 9 for s in SENSORS}

    def listed_positions(self, spec):
        out = os.path.join(self.scratch, "listed")
        self._run("crlb", ["--set", f"positions={spec}"], out)
        with open(os.path.join(out, "positions.csv")) as f:
            return [line for line in f.read().splitlines()
                    if line and not line.startswith("#") and line != "x,y,z"]

    def run(self, extra, out):
        self.commands.append(" ".join(self._run("run", ["--no-progress", *extra], out)))
        return read(os.path.join(out, "summary.csv"))


def write_positions(path, lines, comment):
    with open(path, "w") as f:
        f.write(f"# {comment}\nx,y,z\n" + "\n".join(lines) + "\n")


class OrderObjective:
    """J(order) = mean over the sensors of their mean relative full-noise bound over
    that of the reference order: < 1 is better than the reference."""

    def __init__(self, mpcal, samples, reference):
        self.mpcal, self.samples, self.reference = mpcal, samples, reference
        self.path = os.path.join(mpcal.scratch, "order.csv")
        self.evaluations = 0

    def per_sensor(self, lines):
        write_positions(self.path, lines, "an order under evaluation")
        self.evaluations += 1
        return self.mpcal.bound(["--set", f"positions={self.path}",
                                 "--set", f"samples_per_position={self.samples}"])

    def __call__(self, lines):
        b = self.per_sensor(lines)
        return sum(b[s] / self.reference[s] for s in SENSORS) / len(SENSORS)


def search_order(objective, start, passes):
    """First-improvement pairwise swaps, pass after pass, until a pass improves
    nothing (by more than 1e-6 relative) or `passes` are done."""
    order, best = list(start), objective(start)
    done = 0
    for done in range(1, passes + 1):
        improved = False
        for i in range(len(order)):
            for j in range(i + 1, len(order)):
                order[i], order[j] = order[j], order[i]
                value = objective(order)
                if value < best * (1 - 1e-6):
                    best, improved = value, True
                else:
                    order[i], order[j] = order[j], order[i]
        if not improved:
            break
    return order, best, done


def sample_size_section(diagonal, full, out_dir):
    """Section 1 and its figure; returns the lines and the plateau figures."""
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


def row_at(summary, sensor, parameter, axis, n):
    for r in summary:
        if (r["sensor"], r["parameter"], r["axis"], int(r["samples_per_position"])) == \
                (sensor, parameter, axis, n):
            return r
    raise KeyError((sensor, parameter, axis, n))


def relative_bound(row):
    return num(row["crlb_full_noise_std"]) / abs(num(row["true_value"])) * 100


def plateau(diagonal, full, lo=7000, hi=20000):
    """Per sensor and key parameter: the ratio at N = hi over N = lo of the full-noise
    bound, the white bound, and the RMS of each weighting."""
    out = {}
    for sensor in SENSORS:
        for parameter, axis in KEY_PARAMETERS:
            a, b = (row_at(full, sensor, parameter, axis, n) for n in (lo, hi))
            c, d = (row_at(diagonal, sensor, parameter, axis, n) for n in (lo, hi))
            out[(sensor, parameter, axis)] = {
                "bound": num(b["crlb_full_noise_std"]) / num(a["crlb_full_noise_std"]),
                "white": num(b["crlb_std"]) / num(a["crlb_std"]),
                "full": num(b["rms_error"]) / num(a["rms_error"]),
                "diagonal": num(d["rms_error"]) / num(c["rms_error"])}
    return out


def allan_minima(folders):
    out = {}
    for folder in folders:
        rows = [r for r in read(os.path.join(folder, "allan.csv")) if r["axis"] == "x"]
        best = min(rows, key=lambda r: float(r["deviation"]))
        sensor = next(s for s in SENSORS if s in os.path.basename(os.path.normpath(folder)))
        out[sensor] = float(best["tau_s"])
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mpcal", required=True)
    ap.add_argument("--config", required=True, help="the reference design (drift.yaml)")
    ap.add_argument("--set", action="append", default=[], help="an override, as mpcal's")
    ap.add_argument("--diagonal", required=True, help="sample-size sweep, diagonal G")
    ap.add_argument("--full", required=True, help="the same sweep, weighting: full")
    ap.add_argument("--allan", nargs="+", default=[], help="mpcal allan outputs")
    ap.add_argument("--reference", default="cube26", help="positions of the reference")
    ap.add_argument("--samples", type=int, default=4100, help="N of the reference")
    ap.add_argument("--sample-rate-hz", type=float, default=819.2)
    ap.add_argument("--transition-s", type=float, default=10.0)
    ap.add_argument("--grid", default="14,18,22,24,26,28,30",
                    help="fibonacci:n of the dwell grid")
    ap.add_argument("--random-orders", type=int, default=30)
    ap.add_argument("--passes", type=int, default=3, help="of the order search")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    scratch = os.path.join(a.out, ".scratch")
    os.makedirs(scratch, exist_ok=True)
    sets = [x for kv in a.set for x in ("--set", kv)]
    sets += ["--set", f"sample_rate_hz={a.sample_rate_hz}",
             "--set", f"transition_s={a.transition_s}"]
    mpcal = Mpcal(a.mpcal, a.config, sets, scratch)
    report = ["# Drift: the bound and the best estimator", ""]
    report += sample_section_header(a)
    diagonal, full = read(os.path.join(a.diagonal, "summary.csv")), read(
        os.path.join(a.full, "summary.csv"))
    report += sample_size_section(diagonal, full, a.out)
    report += plateau_lines(plateau(diagonal, full))
    orders, best_lines = order_section(mpcal, a)
    report += orders
    dwell_lines, best = dwell_section(mpcal, a, allan_minima(a.allan))
    report += dwell_lines
    report += monte_carlo_section(mpcal, a, best, best_lines, diagonal)
    report += ["## How this was made", "", "The bounds: `mpcal crlb` on `" + a.config +
               "` with the overrides below, once per order and design evaluated; the "
               "Monte Carlo runs:", ""] + [f"- `{c}`" for c in mpcal.commands] + [""]
    with open(os.path.join(a.out, "report.md"), "w") as f:
        f.write("\n".join(report))
    subprocess.run(["rm", "-rf", scratch], check=True)


def sample_section_header(a):
    overrides = ", ".join(f"`{kv}`" for kv in a.set) or "none"
    return ["The noise of `" + a.config + "` (white noise, bias instability, rate random "
            f"walk; {a.transition_s} s between positions), overrides: {overrides}. Every "
            "bound here is the Cramér–Rao bound under that whole noise model (the "
            "full-noise columns of crlb.csv and summary.csv); the white bound is the one "
            "of white noise alone.", "",
            "## 1. Error against the samples per position", "",
            f"`{a.diagonal}`: the paper's diagonal G; `{a.full}`: the same sweep with "
            "`weighting: full` (the covariance of the positions' means under the whole "
            "noise model). Relative RMS and bounds in % of the true value.", "",
            "![error against N](drift_sample_size.png)", ""]


def plateau_lines(p):
    lines = ["", "From N = 7000 to N = 20000 (ratio of the value at 20000 to that at 7000; "
             "white noise alone would give √(7000/20000) = 0.592):", "",
             "| sensor | parameter | full-noise bound | white bound | full weight RMS | "
             "diagonal G RMS |", "|---|---|---|---|---|---|"]
    for (sensor, parameter, axis), r in p.items():
        lines.append(f"| {sensor} | {parameter} {axis} | {fmt(r['bound'])} | "
                     f"{fmt(r['white'])} | {fmt(r['full'])} | {fmt(r['diagonal'])} |")
    flat = [k for k, r in p.items() if r["bound"] > 0.9]
    lines += ["", "Verdict — " + (
        "**the plateau is in the data**: for " + ", ".join(f"{s} {q} {x}" for s, q, x in flat) +
        " the bound itself gains less than 10 % from 7000 to 20000 samples, so no "
        "estimator can do better there; the full weight follows the bound."
        if flat else
        "**the plateau is in the estimator**: the bound still falls by more than 10 % "
        "from 7000 to 20000 samples for every key parameter.") +
        " (Threshold: a bound ratio above 0.9.)"]
    worse = [k for k, r in p.items() if r["diagonal"] > r["bound"] * 1.05]
    if worse:
        lines[-1] += (" The paper's diagonal G does worse than flat: its error grows by more "
                      "than the bound's (by over 5 %) for " +
                      ", ".join(f"{s} {q} {x}" for s, q, x in worse) +
                      ", since with more samples the white weight trusts the means more "
                      "while their drift error does not shrink.")
    return lines + [""]


def order_section(mpcal, a):
    listed = mpcal.listed_positions(a.reference)
    reference = mpcal.bound(["--set", f"positions={a.reference}",
                             "--set", f"samples_per_position={a.samples}"])
    objective = OrderObjective(mpcal, a.samples, reference)
    rng = random.Random(1)
    randoms = []
    for _ in range(a.random_orders):
        order = list(listed)
        rng.shuffle(order)
        randoms.append(objective(order))
    best, value, passes = search_order(objective, listed, a.passes)
    best_path = os.path.join(a.out, f"best_order_{a.reference}.csv")
    write_positions(best_path, best, f"{a.reference} in the order of the least bound "
                    f"under drift (scripts/drift_study.py, {passes} passes of swaps)")
    b = objective.per_sensor(best)
    randoms.sort()
    lines = ["## 2. The order of the positions", "",
             f"{a.reference}, {a.samples} samples a position. J = the mean over both "
             "sensors of their mean relative full-noise bound (over the nine parameters) "
             f"divided by that of {a.reference} as listed: below 1 is better.", "",
             "| order | J | accelerometer, % | gyroscope, % |", "|---|---|---|---|",
             f"| as listed | 1 | {fmt(reference['accelerometer'])} | "
             f"{fmt(reference['gyroscope'])} |",
             f"| {a.random_orders} random orders: best / median / worst | "
             f"{fmt(randoms[0])} / {fmt(randoms[len(randoms) // 2])} / {fmt(randoms[-1])} | "
             "| |",
             f"| searched (pairwise swaps from the listed order, {passes} passes) | "
             f"{fmt(value)} | {fmt(b['accelerometer'])} | {fmt(b['gyroscope'])} |", "",
             f"The searched order is `{best_path}`.", ""]
    return lines, (best_path, b, reference)


def dwell_section(mpcal, a, allan):
    fs, tr = a.sample_rate_hz, a.transition_s
    total = len(mpcal.listed_positions(a.reference)) * (a.samples / fs + tr)
    rows = []
    specs = [f"fibonacci:{n}" for n in a.grid.split(",")] + [a.reference]
    for spec in specs:
        listed = mpcal.listed_positions(spec)
        n = len(listed)
        samples = math.floor((total / n - tr) * fs)
        if samples < 1:
            continue
        ref = mpcal.bound(["--set", f"positions={spec}", "--set", f"samples_per_position={samples}"])
        objective = OrderObjective(mpcal, samples, ref)
        order, _, _ = search_order(objective, listed, a.passes)
        path = os.path.join(a.out, f"order_{spec.replace(':', '-')}_{samples}.csv")
        write_positions(path, order, f"{spec} at {samples} samples a position, in the order "
                        "of the least bound under drift (scripts/drift_study.py)")
        rows.append({"spec": spec, "n": n, "samples": samples, "dwell": samples / fs,
                     "listed": ref, "searched": objective.per_sensor(order), "path": path})
    best = {s: min(rows, key=lambda r: r["searched"][s]) for s in SENSORS}
    lines = ["## 3. Number of positions and dwell at equal total time", "",
             f"Total time {fmt(total, 4)} s ({a.reference} × ({a.samples} samples at "
             f"{fs} Hz + {tr} s to turn)); n positions then dwell T/n − {tr} s each. "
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
    plot_dwell(rows, SENSORS, allan, os.path.join(a.out, "drift_dwell.png"))
    lines += ["", "![bound against dwell](drift_dwell.png)", ""]
    return lines, best


def read_text(path):
    with open(path) as f:
        return f.read()


def mean_relative(summary, sensor, column):
    values = [num(r[column]) for r in summary if r["sensor"] == sensor]
    return sum(values) / len(values)


def monte_carlo_section(mpcal, a, best, order, diagonal):
    best_path, _, _ = order
    paper = [r for r in diagonal if int(r["samples_per_position"]) == a.samples]
    designs = [("reference: " + a.reference + " as listed", a.reference, a.samples),
               (a.reference + ", searched order", best_path, a.samples)]
    for s in SENSORS:
        d = best[s]
        same = [x for x in designs[1:] if x[2] == d["samples"] and read_text(x[1]).split(
            "x,y,z", 1)[1] == read_text(d["path"]).split("x,y,z", 1)[1]]
        if same:
            designs[designs.index(same[0])] = (same[0][0] + f"; least {s} bound",
                                               same[0][1], same[0][2])
        else:
            designs.append((f"least {s} bound: {d['spec']}, searched order", d["path"],
                            d["samples"]))
    lines = ["## 4. Monte Carlo at the designs", "",
             "`mpcal run` with `weighting: full`; mean over the nine parameters of the "
             "relative RMS, % (RMS / full-noise bound, mean).", "",
             "| design | samples | accelerometer | gyroscope |", "|---|---|---|---|"]
    results = []
    for k, (label, positions, samples) in enumerate(designs):
        out = os.path.join(a.out, f"mc_{k}")
        summary = mpcal.run(["--set", f"positions={positions}",
                             "--set", f"samples_per_position={samples}"], out)
        cells = [f"{fmt(mean_relative(summary, s, 'relative_rms_pct'))} "
                 f"({fmt(mean_relative(summary, s, 'rms_to_crlb_full_noise'))})" for s in SENSORS]
        results.append({s: mean_relative(summary, s, "relative_rms_pct") for s in SENSORS})
        lines.append(f"| {label} (`{out}`) | {samples} | {cells[0]} | {cells[1]} |")
    gains = {s: results[0][s] / min(r[s] for r in results) for s in SENSORS}
    lines += ["", "Gain of the best design over the reference at equal total time (reference "
              "RMS over the best): " + "; ".join(f"{s} {fmt(g)}×" for s, g in gains.items()) +
              "."]
    if paper:
        procedure = {s: mean_relative(paper, s, "relative_rms_pct") for s in SENSORS}
        lines[-1] += (
            " The paper's own procedure, the diagonal G on the reference as listed "
            f"(`{a.diagonal}` at N = {a.samples}), has " +
            "; ".join(f"{s} {fmt(procedure[s])} % ({fmt(procedure[s] / min(r[s] for r in results))}× "
                      "the best)" for s in SENSORS) + ".")
    return lines + [""]


if __name__ == "__main__":
    main()
