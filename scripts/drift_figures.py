# SPDX-License-Identifier: BSD-3-Clause
"""The figures of results/drift/report.md (scripts/drift_report.py)."""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from mpcal_results.read import num  # noqa: E402


def _series(summary, sensor, parameter, axis, column):
    rows = [r for r in summary if (r["sensor"], r["parameter"], r["axis"]) ==
            (sensor, parameter, axis)]
    rows.sort(key=lambda r: int(r["samples_per_position"]))
    ns = [int(r["samples_per_position"]) for r in rows]
    if column in ("crlb_full_noise_std", "crlb_std"):
        ys = [num(r[column]) / abs(num(r["true_value"])) * 100 for r in rows]
    else:
        ys = [num(r[column]) for r in rows]
    return ns, ys


def plot_sample_size(diagonal, full, sensors, parameters, path):
    """Relative RMS against N: diagonal G, full weight, full-noise and white bounds."""
    fig, axes = plt.subplots(len(sensors), len(parameters), figsize=(12, 7), squeeze=False)
    for i, sensor in enumerate(sensors):
        for j, (parameter, axis) in enumerate(parameters):
            ax = axes[i][j]
            ax.loglog(*_series(diagonal, sensor, parameter, axis, "relative_rms_pct"),
                      "o-", label="diagonal G (paper)")
            ax.loglog(*_series(full, sensor, parameter, axis, "relative_rms_pct"),
                      "s-", label="full weight")
            ax.loglog(*_series(full, sensor, parameter, axis, "crlb_full_noise_std"),
                      "k-", label="CRLB, full noise")
            ax.loglog(*_series(full, sensor, parameter, axis, "crlb_std"),
                      "k--", label="CRLB, white noise")
            ax.set_title(f"{sensor}: {parameter} {axis}")
            ax.set_xlabel("samples per position N")
            ax.set_ylabel("relative error, %")
            ax.grid(True, which="both", alpha=0.3)
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_dwell(rows, sensors, allan, path):
    """Mean relative full-noise bound against the dwell at equal total time."""
    fig, axes = plt.subplots(1, len(sensors), figsize=(11, 4), squeeze=False)
    for k, sensor in enumerate(sensors):
        ax = axes[0][k]
        fib = sorted((r for r in rows if r["spec"].startswith("fibonacci")),
                     key=lambda r: r["dwell"])
        ax.plot([r["dwell"] for r in fib], [r["searched"][sensor] for r in fib], "o-",
                label="fibonacci:n, searched order")
        ax.plot([r["dwell"] for r in fib], [r["listed"][sensor] for r in fib], "x:",
                label="fibonacci:n, as listed")
        for r in rows:
            if not r["spec"].startswith("fibonacci"):
                ax.plot(r["dwell"], r["searched"][sensor], "s", label=f"{r['spec']}, searched")
                ax.plot(r["dwell"], r["listed"][sensor], "^", label=f"{r['spec']}, as listed")
        for r in fib:
            ax.annotate(str(r["n"]), (r["dwell"], r["searched"][sensor]), fontsize=7,
                        textcoords="offset points", xytext=(3, 3))
        if sensor in allan:
            ax.axvline(allan[sensor], color="grey", ls="--", label="Allan minimum τ")
        ax.set_title(sensor)
        ax.set_xlabel("dwell per position, s (n positions at equal total time)")
        ax.set_ylabel("mean relative full-noise CRLB, %")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
