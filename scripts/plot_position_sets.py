#!/usr/bin/env python3
"""Figures of the position_sets study from its CSV outputs only:
position_sets.png — each set's directions (Lambert equal-area view from +z: filled
dots are the upper hemisphere, rings the lower) and, for each sensor, the Monte Carlo
RMS error of the scale factors against the A-criterion of the set."""
import argparse
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def lambert(x, y, z):
    """Equal-area azimuthal projection of each hemisphere onto the unit disc."""
    r = math.sqrt(max(0.0, 1.0 - abs(z)))  # = sqrt(2) sin(theta/2) / sqrt(2)
    h = math.hypot(x, y)
    return (0.0, 0.0) if h == 0 else (r * x / h, r * y / h)


def sets_panel(fig, grid, directions, names):
    for k, name in enumerate(names):
        ax = fig.add_subplot(grid[k // 5, k % 5])
        ax.add_patch(plt.Circle((0, 0), 1, fill=False, color="gray", lw=0.6))
        for r in directions:
            if r["position_set"] != name:
                continue
            x, y, z = float(r["x"]), float(r["y"]), float(r["z"])
            px, py = lambert(x, y, z)
            ax.plot(px, py, "o", ms=4, mfc="tab:blue" if z >= 0 else "none", mec="tab:blue")
        ax.set_xlim(-1.1, 1.1)
        ax.set_ylim(-1.1, 1.1)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(name, fontsize=7)


def error_panel(ax, summary, criteria, sensor):
    for c in criteria:
        if c["sensor"] != sensor or not c["a_criterion"]:
            continue
        rows = [r for r in summary if r["position_set"] == c["position_set"] and
                r["sensor"] == sensor and r["parameter"] == "scale_factor" and r["relative_rms_pct"]]
        if not rows:
            continue
        rms = sum(float(r["relative_rms_pct"]) for r in rows) / len(rows)
        ax.plot(float(c["a_criterion"]), rms, "o", color="tab:red", ms=4)
        ax.annotate(c["position_set"], (float(c["a_criterion"]), rms), fontsize=6,
                    xytext=(3, 2), textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("A-criterion (scaled, smaller is better)")
    ax.set_ylabel("mean relative RMS of SF, %")
    ax.set_title(sensor, fontsize=9)
    ax.grid(True, which="both", alpha=0.3)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--study", required=True, help="output folder of a position_sets study")
    ap.add_argument("--out", required=True, help="PNG to write")
    ap.add_argument("--append-to", help="a report.md to which a link to the figure is added")
    a = ap.parse_args()
    directions = read(os.path.join(a.study, "directions.csv"))
    criteria = read(os.path.join(a.study, "criteria.csv"))
    summary = read(os.path.join(a.study, "summary.csv"))
    names = list(dict.fromkeys(r["position_set"] for r in directions))[:15]
    rows = (len(names) + 4) // 5
    fig = plt.figure(figsize=(10, 2.0 * rows + 3.6))
    grid = fig.add_gridspec(rows + 2, 5)
    sets_panel(fig, grid, directions, names)
    sensors = list(dict.fromkeys(c["sensor"] for c in criteria))
    for k, sensor in enumerate(sensors[:2]):
        ax = fig.add_subplot(grid[rows:, k * 5 // 2:(k + 1) * 5 // 2] if len(sensors) > 1
                             else grid[rows:, :])
        error_panel(ax, summary, criteria, sensor)
    fig.suptitle("position sets: directions (equal-area, view from +z) and error against "
                 "the A-criterion", fontsize=10)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    plt.close(fig)
    if a.append_to:
        with open(a.append_to, "a") as f:
            rel = os.path.relpath(a.out, os.path.dirname(a.append_to))
            f.write(f"\n## Figure\n\n![directions and errors]({rel})\n\nEach set's directions "
                    "(equal-area view from +z; rings: lower hemisphere) and the Monte Carlo "
                    "RMS of the scale factors against the set's A-criterion "
                    "(scripts/plot_position_sets.py, from directions.csv, criteria.csv and "
                    "summary.csv).\n")


if __name__ == "__main__":
    main()
