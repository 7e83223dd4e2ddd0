#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Figures of the position_sets study from its CSV outputs only:
position_sets.png — each set's directions (Lambert equal-area view from +z: filled
dots are the upper hemisphere, rings the lower) and, for each sensor, the Monte Carlo
RMS error of the scale factors against the A-criterion of the set, the sets near the
best A-criterion also in a zoomed inset."""
import argparse
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from figure_style import readable_log_axis  # noqa: E402
from matplotlib.transforms import Bbox  # noqa: E402
from mpcal_results import read  # noqa: E402


def lambert(x, y, z):
    """Equal-area azimuthal projection of each hemisphere onto the unit disc."""
    r = math.sqrt(max(0.0, 1.0 - abs(z)))  # = sqrt(2) sin(theta/2) / sqrt(2)
    h = math.hypot(x, y)
    return (0.0, 0.0) if h == 0 else (r * x / h, r * y / h)


UPPER = dict(marker="o", ms=4, color="tab:blue", ls="none")
# Larger than UPPER, so that a lower direction projected onto an upper one shows as a
# ring around its dot.
LOWER = dict(marker="o", ms=8, mfc="none", mew=1.1, color="tab:red", ls="none")
LABEL_SIZE = 7
# The sets whose A-criterion is within this factor of the best one are shown zoomed.
NEAR_BEST = 3


def sets_panel(fig, grid, directions, names):
    for k, name in enumerate(names):
        ax = fig.add_subplot(grid[k // 5, k % 5])
        ax.add_patch(plt.Circle((0, 0), 1, fill=False, color="gray", lw=0.6))
        for r in directions:
            if r["position_set"] != name:
                continue
            x, y, z = float(r["x"]), float(r["y"]), float(r["z"])
            ax.plot(*lambert(x, y, z), **(UPPER if z >= 0 else LOWER), zorder=3 if z >= 0 else 2)
        ax.set_xlim(-1.15, 1.15)
        ax.set_ylim(-1.15, 1.15)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(name, fontsize=8)


def hemisphere_legend(fig):
    handles = [plt.Line2D([], [], **UPPER), plt.Line2D([], [], **LOWER)]
    fig.legend(handles, ["upper hemisphere (z ≥ 0; on the circle: z = 0)",
                         "lower hemisphere (z < 0)"], loc="upper center",
               bbox_to_anchor=(0.5, 0.965), ncol=2, fontsize=8, frameon=False)


def set_errors(summary, criteria, sensor):
    """(set, A-criterion, mean SF RMS %) of each set with an A-criterion, and the names
    of the sets without one."""
    points, missing = [], []
    for c in criteria:
        if c["sensor"] != sensor:
            continue
        rows = [r for r in summary if r["position_set"] == c["position_set"] and
                r["sensor"] == sensor and r["parameter"] == "scale_factor" and r["relative_rms_pct"]]
        if not c["a_criterion"] or not rows:
            missing.append(c["position_set"])
            continue
        rms = sum(float(r["relative_rms_pct"]) for r in rows) / len(rows)
        points.append((c["position_set"], float(c["a_criterion"]), rms))
    return points, missing


def log_scatter(ax, points, margin):
    ax.plot([a for _, a, _ in points], [rms for _, _, rms in points], "o", color="tab:red", ms=4)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.margins(x=margin, y=margin)
    ax.autoscale_view()
    ax.set_xlim(ax.get_xlim())
    ax.set_ylim(ax.get_ylim())
    readable_log_axis(ax.xaxis)
    readable_log_axis(ax.yaxis)
    ax.grid(True, which="both", alpha=0.3)


def error_panel(ax, points, missing, sensor):
    """The sets' mean SF error against their A-criterion; the sets near the best one,
    too close to name in the panel, in a zoomed inset. Returns the axes with the
    points each must name."""
    best = min(a for _, a, _ in points)
    near = [p for p in points if p[1] <= NEAR_BEST * best]
    far = [p for p in points if p[1] > NEAR_BEST * best]
    log_scatter(ax, points, 0.25)
    ax.set_xlabel("A-criterion (scaled, smaller is better)")
    ax.set_ylabel("mean relative RMS of SF [%]")
    ax.set_title(f"{sensor}: scale-factor error against the A-criterion", fontsize=9)
    if missing:
        ax.text(0.98, 0.02, "not shown (rank-deficient, no A-criterion): " + ", ".join(missing),
                transform=ax.transAxes, ha="right", va="bottom", fontsize=LABEL_SIZE,
                color="dimgray")
    if len(near) < 2 or not far:
        return [(ax, points)]
    inset = ax.inset_axes([0.08, 0.52, 0.5, 0.38])
    log_scatter(inset, near, 0.2)
    inset.tick_params(labelsize=LABEL_SIZE)
    inset.set_title(f"zoom: the {len(near)} sets within {NEAR_BEST:g}× the best A-criterion\n"
                    "(grey box in the panel)",
                    fontsize=LABEL_SIZE)
    rectangle, connectors = ax.indicate_inset_zoom(inset, edgecolor="gray")
    for line in connectors:
        line.set_visible(False)
    return [(ax, far), (inset, near)]


def inside(box, frame):
    return frame.x0 <= box.x0 and box.x1 <= frame.x1 and frame.y0 <= box.y0 and box.y1 <= frame.y1


def overlaps(box, boxes):
    return any(box.overlaps(other) for other in boxes)


def free_place(x, y, size, frame, taken, pixels_per_point):
    """The box of a label of size (width, height) beside the point (x, y): level with it
    if free, else the nearest free place above or below, right before left."""
    width, height = size
    gap, step = 4 * pixels_per_point, LABEL_SIZE * 1.25 * pixels_per_point
    candidates = sorted(((k * step, side) for k in range(-12, 13) for side in (1, -1)),
                        key=lambda c: (abs(c[0]), -c[1]))
    for dy, side in candidates:
        left = x + gap if side > 0 else x - gap - width
        box = Bbox.from_bounds(left, y + dy - height / 2, width, height)
        if inside(box, frame) and not overlaps(box, taken):
            break
    return box


def label_points(ax, points):
    """Names each point; a name that would cover another name, a point, an inset or the
    panel's edge moves up or down and is joined to its point by a line."""
    fig = ax.figure
    renderer = fig.canvas.get_renderer()
    pixels_per_point = fig.dpi / 72
    frame = ax.get_window_extent(renderer)
    taken = [t.get_window_extent(renderer) for t in ax.texts]
    taken += [child.get_tightbbox(renderer) for child in ax.child_axes]
    where = [ax.transData.transform((a, rms)) for _, a, rms in points]
    dot = 2.5 * pixels_per_point
    taken += [Bbox.from_extents(x - dot, y - dot, x + dot, y + dot) for x, y in where]
    for (name, a, rms), (x, y) in sorted(zip(points, where), key=lambda p: p[1][1]):
        probe = ax.text(0, 0, name, fontsize=LABEL_SIZE)
        extent = probe.get_window_extent(renderer)
        probe.remove()
        box = free_place(x, y, (extent.width, extent.height), frame, taken, pixels_per_point)
        taken.append(box)
        dy = box.y0 + box.height / 2 - y
        ax.annotate(name, (a, rms), xytext=((box.x0 - x) / pixels_per_point,
                                            dy / pixels_per_point),
                    textcoords="offset points", fontsize=LABEL_SIZE, va="center",
                    arrowprops=dict(arrowstyle="-", color="gray", lw=0.5, shrinkA=0,
                                    shrinkB=3) if abs(dy) > 0.5 else None)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--study", required=True, help="output folder of a position_sets study")
    ap.add_argument("--out", required=True, help="PNG to write")
    ap.add_argument("--append-to", help="a report.md to which a link to the figure is added")
    a = ap.parse_args()
    directions = read.folder_table(a.study, "directions.csv")
    criteria = read.folder_table(a.study, "criteria.csv")
    summary = read.folder_table(a.study)
    names = list(dict.fromkeys(r["position_set"] for r in directions))[:15]
    rows = (len(names) + 4) // 5
    fig = plt.figure(figsize=(11, 2.1 * rows + 4.4))
    grid = fig.add_gridspec(rows + 2, 5)
    sets_panel(fig, grid, directions, names)
    hemisphere_legend(fig)
    sensors = list(dict.fromkeys(c["sensor"] for c in criteria))
    panels = []
    halves = grid[rows:, :].subgridspec(1, min(len(sensors), 2), wspace=0.25)
    for k, sensor in enumerate(sensors[:2]):
        ax = fig.add_subplot(halves[0, k])
        points, missing = set_errors(summary, criteria, sensor)
        panels += error_panel(ax, points, missing, sensor)
    fig.suptitle("position sets: directions (equal-area, view from +z) and error against "
                 "the A-criterion", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    for ax, points in panels:
        label_points(ax, points)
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
