#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""The picture of an Allan analysis (`mpcal allan ... --out DIR`):

  DIR/allan.png   each axis's overlapping Allan deviation against tau, log-log, with its
                  68 % interval, beside the fitted model of noise.csv,
                  adev(tau) = sqrt(N^2 / tau + (2 ln 2 / pi) B^2 + K^2 tau / 3)
                  [IEEE952, Annex C], and its three terms alone: the white noise's
                  slope -1/2, the bias instability's floor 0.664 B, the rate random
                  walk's slope +1/2 (a term the fit left out, 0, is not drawn).

Reads only DIR/allan.csv and DIR/noise.csv. Run it with an interpreter that has
matplotlib: `$(scripts/find_python) scripts/plot_allan.py DIR`.
"""
import argparse
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from mpcal_results.read import folder_table  # noqa: E402

# (2 ln 2 / pi): the flicker floor of the Allan variance is this times B^2.
FLICKER_FACTOR = 2.0 * math.log(2.0) / math.pi
COLORS = {"x": "tab:blue", "y": "tab:orange", "z": "tab:purple"}


def coefficients(noise_rows):
    """{axis: {coefficient: value}} of noise.csv, and the unit of N."""
    out, unit = {}, ""
    for r in noise_rows:
        out.setdefault(r["axis"], {})[r["coefficient"]] = float(r["value"])
        if r["coefficient"] == "white_noise_N":
            unit = r["unit"]
    return out, unit


def terms(c, tau):
    """The model's three Allan variances at tau: white noise, flicker, random walk."""
    return (c["white_noise_N"] ** 2 / tau,
            FLICKER_FACTOR * c["bias_instability_B"] ** 2,
            c["rate_random_walk_K"] ** 2 * tau / 3.0)


def plot_axis(ax, axis, rows, c):
    tau = [float(r["tau_s"]) for r in rows]
    dev = [float(r["deviation"]) for r in rows]
    low = [dev[k] - float(r["ci_low"]) for k, r in enumerate(rows)]
    high = [float(r["ci_high"]) - dev[k] for k, r in enumerate(rows)]
    color = COLORS.get(axis, "0.3")
    ax.errorbar(tau, dev, yerr=[low, high], fmt="o", ms=3.5, color=color, capsize=2,
                label=f"{axis}: measured, 68 %")
    fine = [tau[0] * (tau[-1] / tau[0]) ** (k / 200) for k in range(201)]
    ax.plot(fine, [math.sqrt(sum(terms(c, t))) for t in fine], color=color, lw=1.2,
            label=f"{axis}: fitted model")
    for k, style in enumerate((":", "-.", "--")):
        term = [math.sqrt(terms(c, t)[k]) for t in fine]
        if max(term) > 0:
            ax.plot(fine, term, color=color, lw=0.8, ls=style, alpha=0.7)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("folder", help="the --out folder of mpcal allan")
    a = p.parse_args()
    deviations = folder_table(a.folder, "allan.csv")
    fitted, n_unit = coefficients(folder_table(a.folder, "noise.csv"))
    unit = deviations[0]["unit"] if deviations else ""
    fig, ax = plt.subplots(figsize=(8, 5.5))
    for axis in sorted({r["axis"] for r in deviations}):
        plot_axis(ax, axis, [r for r in deviations if r["axis"] == axis], fitted[axis])
    ax.plot([], [], color="0.4", ls=":", lw=0.8, label="white noise N / sqrt(tau)")
    ax.plot([], [], color="0.4", ls="-.", lw=0.8, label="bias instability 0.664 B")
    ax.plot([], [], color="0.4", ls="--", lw=0.8, label="random walk K sqrt(tau / 3)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("tau [s]")
    ax.set_ylabel(f"Allan deviation [{unit}]")
    ax.set_title(f"overlapping Allan deviation and its fit (N in {n_unit})")
    ax.legend(loc="best", fontsize=7, framealpha=0.9, ncol=2)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    out = os.path.join(a.folder, "allan.png")
    fig.savefig(out, dpi=120)
    plt.close(fig)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
