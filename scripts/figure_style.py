# SPDX-License-Identifier: BSD-3-Clause
"""Axis helpers shared by the plot scripts, so that every figure reads the same way."""
from matplotlib import ticker

# A log axis spanning at most this ratio gets labels at 1, 2 and 5 of each decade; one
# spanning at most a decade, evenly spaced ones (the log scale is nearly linear there).
FEW_DECADES = 1e3
ONE_DECADE = 10
# More ticks than this on a swept axis of one panel would touch unless slanted.
CROWDED_TICKS = 7


def _plain(value, _):
    return f"{value:g}"


def readable_log_axis(axis):
    """Plain-number labels on a log axis, denser the fewer decades it spans, so that a
    value can be read off without counting minor ticks."""
    low, high = axis.get_view_interval()
    if high / low <= ONE_DECADE:
        axis.set_major_locator(ticker.MaxNLocator(nbins=5, steps=[1, 2, 2.5, 5, 10]))
    else:
        subs = (1.0, 2.0, 5.0) if high / low <= FEW_DECADES else (1.0,)
        axis.set_major_locator(ticker.LogLocator(base=10, subs=subs))
    axis.set_major_formatter(ticker.FuncFormatter(_plain))
    axis.set_minor_formatter(ticker.NullFormatter())


def zero_on_log_axis(ax, xs, zero_at):
    """Ticks at the swept values of a log x axis on which 0 is drawn at zero_at, no
    minor ticks (they would suggest a scale between 0 and the first value) and a break
    mark on the axis between the two."""
    ticks = [zero_at] + [x for x in xs if x > zero_at]
    ax.xaxis.set_major_locator(ticker.FixedLocator(ticks))
    ax.xaxis.set_major_formatter(ticker.FixedFormatter(["0"] + [f"{x:g}" for x in ticks[1:]]))
    ax.xaxis.set_minor_locator(ticker.NullLocator())
    ax.tick_params(axis="x", labelsize=8)
    if len(ticks) > CROWDED_TICKS:
        ax.tick_params(axis="x", labelrotation=45)
        for label in ax.get_xticklabels():
            label.set_horizontalalignment("right")
            label.set_rotation_mode("anchor")
    if len(ticks) > 1:
        ax.text((ticks[0] * ticks[1]) ** 0.5, 0, "//", transform=ax.get_xaxis_transform(),
                ha="center", va="center", fontsize=9, clip_on=False,
                bbox=dict(fc="white", ec="none", pad=0.5))
