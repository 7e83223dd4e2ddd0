# SPDX-License-Identifier: BSD-3-Clause
"""Compares Google Benchmark JSON runs of two mpcal_bench binaries.

Usage: bench_compare.py NEW_DIR OLD_DIR

Each directory holds rep*.json files written with --benchmark_out_format=json, the
repetitions of the two binaries alternated in one session. Prints a Markdown table:
each benchmark's median time per iteration in each binary (real time, as the
benchmarks report it), and the ratio old / new (the speed-up; > 1 is faster), from
the medians. Standard library only.
"""
import glob
import json
import os
import statistics
import sys


def medians(directory):
    times = {}
    for path in sorted(glob.glob(os.path.join(directory, "rep*.json"))):
        with open(path) as f:
            for b in json.load(f)["benchmarks"]:
                if b.get("run_type", "iteration") != "iteration":
                    continue
                scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
                times.setdefault(b["name"], []).append(b["real_time"] * scale)
    return {name: (statistics.median(t), len(t)) for name, t in times.items()}


def text(seconds):
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6)):
        if seconds >= scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds / 1e-9:.3g} ns"


def main():
    new, old = medians(sys.argv[1]), medians(sys.argv[2])
    print("| benchmark | new | baseline | speed-up (baseline / new) | repetitions |")
    print("|---|---|---|---|---|")
    for name in new:
        if name not in old:
            print(f"| {name} | {text(new[name][0])} | (absent) | | {new[name][1]} |")
            continue
        ratio = old[name][0] / new[name][0]
        print(f"| {name} | {text(new[name][0])} | {text(old[name][0])} | "
              f"{ratio:.2f}x | {new[name][1]} |")


if __name__ == "__main__":
    main()
