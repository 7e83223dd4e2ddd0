# SPDX-License-Identifier: BSD-3-Clause
"""The section "Beyond one machine" of results/BENCHMARKS.md from scripts/bench_cluster's
measurements: strong scaling on this machine and an efficiency model of many ranks.

The model. A study is N_b blocks of t_b seconds of one core each (W = N_b t_b of work).
R workers (ranks x threads) compute them while rank 0 receives, checks, decodes and
merges every block in order, c_0 seconds each, one at a time. So the run takes

    T_R = max(W / R, N_b c_0) + t_b        (the last block ends alone)

and the efficiency is E = W / (R T_R). Rank 0 is not the limit while t_b >= R c_0;
then E = 1 / (1 + R t_b / W) >= 0.9 while t_b <= W / (9 R). Assumed: equal blocks
(aggregate noise; raw blocks are cut to equal work, BlockSizeFor), c_0 independent of
the block size (an accumulator a block; no trials.csv), messages that overlap with
computing (a rank asks for its next block before computing the current one), and a
network that carries R messages of the measured size per t_b.
"""
import argparse
import math
import statistics


def read(path):
    values = {}
    for line in open(path):
        key, *numbers = line.split()
        values.setdefault(key, []).append([float(x) for x in numbers])
    return values


def efficiency(R, W, n_blocks, t_b, c_0):
    return W / (R * (max(W / R, n_blocks * c_0) + t_b))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("measured")
    p.add_argument("--machine", required=True)
    p.add_argument("--mpi", required=True)
    a = p.parse_args()
    m = read(a.measured)
    out = ["## Beyond one machine", "",
           f"Written by `scripts/bench_cluster`; {a.machine}; {a.mpi}, shared memory "
           "(`mpirun --oversubscribe --mca btl self,vader`). Wall time from each run's "
           "run.json, the median of 3 runs alternated.", "",
           "| study | 1 rank x 1 thread | 1 rank x 2 threads | 2 ranks x 1 thread | "
           "2 ranks / 2 threads | efficiency of 2 ranks |", "|---|---|---|---|---|---|"]
    per = {}
    for mode, trials in (("aggregate", 1_000_000), ("raw", 16_384)):
        runs = m[mode]
        one, two_threads, two_ranks = (statistics.median(r[k] for r in runs) for k in range(3))
        per[mode] = (one, trials)
        out.append(f"| Table 1, {mode}, {trials} trials | {one:.3f} s | {two_threads:.3f} s | "
                   f"{two_ranks:.3f} s | {two_ranks / two_threads:.2f} | "
                   f"{one / (2 * two_ranks):.2f} |")
    one, trials = per["aggregate"]
    block = int(m["block_size_aggregate"][0][0])
    n_blocks = math.ceil(trials / block)
    t_b = one / n_blocks
    bytes_per_block = m["shard_bytes"][0][0] / n_blocks
    small_blocks = math.ceil(200_000 / block)
    c_0 = statistics.median((r[0] - r[1]) / (n_blocks - small_blocks) for r in m["merge"])
    raw_one, raw_trials = per["raw"]
    raw_block = int(m["block_size_raw"][0][0])
    out += ["",
            f"Per block of Table 1, aggregate ({block} trials, {n_blocks} blocks): "
            f"**{bytes_per_block:.0f} bytes** sent to rank 0 (the block's accumulators, "
            f"engine/block_codec.h; a shard file holds the same), "
            f"**{t_b * 1e3:.2f} ms** on one core, and **{c_0 * 1e6:.1f} µs** of rank 0's "
            "time (the slope of `mpcal merge`'s wall time against the blocks, 4 shards of "
            "10^6 and of 2 x 10^5 trials: reading, checking, decoding and merging in order, "
            "as rank 0 does a message; of it, decoding with its checks and merging "
            "take "
            f"{m['codec_ns'][0][0] / 1e3:.1f} µs, BM_BlockToRankZero). A raw block "
            f"({raw_block} trials) is the same bytes and "
            f"{raw_one / math.ceil(raw_trials / raw_block) * 1e3:.0f} ms.", "",
            "The efficiency model (scripts/bench_cluster_model.py):", "",
            "    T_R = max(W / R, N_b c_0) + t_b,   E = W / (R T_R)", "",
            "with W = N_b t_b the work, R the workers (ranks x threads), t_b a block's "
            "time, c_0 rank 0's time per block. Rank 0 is the limit once R c_0 > t_b; the "
            "last block once R t_b nears a tenth of W. E >= 0.9 needs blocks of "
            "t_b in [R c_0 / 0.9, W / 9R].", "",
            "| study | W | R | E, default block | E >= 0.9 at R = 1000 with blocks of |",
            "|---|---|---|---|---|"]
    studies = (("Table 1 aggregate, 10^7 trials", 10**7, one / trials, block),
               ("Table 1 aggregate, 10^9 trials", 10**9, one / trials, block),
               ("Table 1 raw, 10^6 trials", 10**6, raw_one / raw_trials, raw_block))
    for name, n, t_trial, default in studies:
        W = n * t_trial
        low, high = 1000 * c_0 / 0.9 / t_trial, W / 9000 / t_trial
        window = (f"{math.ceil(low)} to {math.floor(high)} trials" if low <= high
                  else "none: too little work for 1000 workers")
        for R in (100, 1000):
            E = efficiency(R, W, math.ceil(n / default), default * t_trial, c_0)
            limit = " (rank 0's merge)" if R * c_0 > default * t_trial else ""
            out.append(f"| {name} | {W:.0f} core-s | {R} | {E:.2f} at {default} trials"
                       f"{limit} | {window if R == 1000 else ''} |")
    out += ["", f"So from ~{t_b / c_0:.0f} workers on, the default {block}-trial aggregate "
            f"block ({t_b * 1e3:.1f} ms) is too short: rank 0 then spends more per block than "
            "the workers take to make one. "
            "`--block-size` in the window fixes it; raw blocks are already in it. "
            "Not measured here: a real network (its latency is hidden while a rank asks "
            "for its next block ahead; its bandwidth must carry R x bytes / t_b) and more "
            "than 2 cores."]
    print("\n".join(out))


if __name__ == "__main__":
    main()
