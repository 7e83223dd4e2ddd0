#!/usr/bin/env python3
"""Writes results/turntable_or_not/: do you need a turntable to calibrate a gyroscope?

The gyroscope by integration (--config, method: integration: the rotations between
the accelerometer's static poses, a handheld log) against MMPM on a turntable (cube26,
both senses, the config's turntable rate) at the same total time, at the config's gyro
noise and at --scales of it (a better and a worse gyroscope). Equal time: the
integration log lasts T = initial + n dwell + (n - 1) motion; the turntable gets the
same T, its 26 mounts each two senses of N samples with a stop of one motion between
them and a remount of one motion between mounts, after the same initial rest. Each
method's Monte Carlo RMS is set against its own bound; the verdict is computed from
the numbers. Every mpcal command run is listed in the report."""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from result_tables import Mpcal, fmt, num, read  # noqa: E402

PARAMETERS = ("scale_factor", "bias", "nonorthogonality")
MOUNTS = 26  # cube26


def yaml_number(path, key):
    """The first `key: value` number of a flat YAML file (no yaml module needed)."""
    with open(path) as f:
        for line in f:
            text = line.split("#")[0].strip()
            if text.startswith(key + ":"):
                return float(text.split(":", 1)[1])
    raise SystemExit(f"{path}: no '{key}'")


def equal_time(config):
    """The integration log's total time T and the turntable's N at that T."""
    fs = yaml_number(config, "sample_rate_hz")
    n_dwell = yaml_number(config, "samples_per_position")
    spec = open(config).read().split("positions:", 1)[1].split()[0]
    poses = int(spec.split(":")[1])
    initial, motion = (yaml_number(config, "initial_static_s"),
                       yaml_number(config, "motion_s"))
    total = initial + poses * n_dwell / fs + (poses - 1) * motion
    table_time = total - initial - MOUNTS * motion - (MOUNTS - 1) * motion
    return total, poses, int(table_time * fs / (2 * MOUNTS)), fs


def run_summary(mpcal, out, sets):
    """One study's summary.csv rows, after running it."""
    mpcal.run(out, sets)
    return read(os.path.join(out, "summary.csv"))


def gyro_rows(summary):
    return {(r["parameter"], r["axis"]): r for r in summary if r["sensor"] == "gyroscope"}


def mean_over_axes(rows, parameter, column):
    values = [num(r[column]) for (p, _), r in rows.items() if p == parameter]
    return sum(values) / len(values)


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
        better = [p for p, w in wins.items() if w > 1]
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


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--mpcal", required=True)
    ap.add_argument("--config", default="experiments/configs/turntable_or_not.yaml")
    ap.add_argument("--scales", type=float, nargs="+", default=[0.1, 1.0, 3.0],
                    help="of the config's gyro noise (1: the ADIS16354's)")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    total, poses, n_table, fs = equal_time(a.config)
    sigma0 = yaml_number(a.config, "white_sigma_dps")
    mpcal = Mpcal(a.mpcal, a.config)
    levels = []
    for scale in a.scales:
        sigma = sigma0 * scale
        label = f"{sigma:g}dps"
        noise = f"gyroscope.noise.white_sigma_dps={sigma:g}"
        integration = gyro_rows(
            run_summary(mpcal, os.path.join(a.out, "integration_" + label), [noise]))
        mmpm = gyro_rows(run_summary(mpcal, os.path.join(a.out, "mmpm_" + label), [
            noise, "gyroscope.method=mmpm", "positions=cube26",
            f"samples_per_position={n_table}", "gyroscope.rig.both_directions=true",
            "noise_generation=aggregate"]))
        levels.append({"sigma": sigma, "scale": scale, "mmpm": mmpm,
                       "integration": integration})
    reference = min(levels, key=lambda lv: abs(lv["scale"] - 1.0))
    lo, hi = on_bound(*(t for lv in levels for t in (lv["mmpm"], lv["integration"])))
    plot(levels, os.path.join(a.out, "turntable_or_not.png"))
    report = [
        "# Do you need a turntable?", "",
        f"The gyroscope calibrated without a turntable, by the rotations between {poses} "
        f"static poses turned by hand (method `integration`, `{a.config}`), against MMPM "
        f"on a turntable (cube26, both senses) at the same total time T = {fmt(total, 4)} s "
        f"at {fmt(fs)} Hz: the turntable's {MOUNTS} mounts get {n_table} samples per "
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
    report += ["## How this was made", "", "`scripts/turntable_or_not.py`; the runs:", ""]
    report += [f"- `{c}`" for c in mpcal.commands] + [""]
    with open(os.path.join(a.out, "report.md"), "w") as f:
        f.write("\n".join(report))


if __name__ == "__main__":
    main()
