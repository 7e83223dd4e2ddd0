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
           "manifest, the median of 3 runs alternated.", "",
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
    c_0 = statistics.median(r[0] for r in m["merge"]) / n_blocks
    out += ["",
            f"Per block of Table 1, aggregate ({block} trials, {n_blocks} blocks): "
            f"**{bytes_per_block:.0f} bytes** sent to rank 0 (the block's accumulators, "
            f"engine/block_codec.h; a shard file holds the same), "
            f"**{t_b * 1e3:.2f} ms** on one core, and **{c_0 * 1e6:.1f} µs** of rank 0's "
            "time (the wall time of `mpcal merge` of 4 shards per block: reading, "
            "checking, decoding and merging in order, plus the bound and the files, so an "
            "upper bound).", "",
            "The efficiency model (scripts/bench_cluster_model.py):", "",
            "    T_R = max(W / R, N_b c_0) + t_b,   E = W / (R T_R)", "",
            "with W = N_b t_b the work, R the workers, t_b a block's time, c_0 rank 0's "
            "per block. Rank 0 is the limit once R c_0 > t_b; the last block limits "
            "once R t_b is a tenth of W.", "",
            "| workers R | study | block | E (model) | what limits it |", "|---|---|---|---|---|"]
    for trials_total in (1_000_000, 10_000_000):
        W = one * trials_total / trials
        for R in (2, 100, 1000):
            nb = math.ceil(trials_total / block)
            E = efficiency(R, W, nb, t_b, c_0)
            limit = "rank 0's merge" if R * c_0 > t_b else ("the last block" if E < 0.9 else "—")
            out.append(f"| {R} | {trials_total:.0e} trials | {block} trials | {E:.2f} | {limit} |")
    # The block sizes that keep E >= 0.9 at 1000 workers on the 10^7-trial study.
    R, W = 1000, one * 10_000_000 / trials
    t_trial = t_b / block
    low, high = R * c_0 / 0.9, W / (9 * R)
    out += ["",
            f"At 1000 workers, 10^7 Table 1 trials (W = {W:.0f} core-s, {t_trial * 1e6:.2f} µs a "
            f"trial): E >= 0.9 needs rank 0 busy at most 90 % (t_b >= R c_0 / 0.9 = "
            f"{low * 1e3:.1f} ms) and a last block short against the run "
            f"(t_b <= W / 9R = {high * 1e3:.0f} ms): blocks of "
            f"**{math.ceil(low / t_trial)} to {math.floor(high / t_trial)} trials** "
            f"(`--block-size`), against the default {block}. "
            + ("The window is empty: the study is too small for 1000 workers."
               if low > high else
               f"E.g. `--block-size {2 ** math.ceil(math.log2(low / t_trial))}` gives "
               f"E = {efficiency(R, W, math.ceil(10_000_000 / 2 ** math.ceil(math.log2(low / t_trial))), 2 ** math.ceil(math.log2(low / t_trial)) * t_trial, c_0):.2f} "
               "in the model."),
            "", "Not measured here: a real network (latency adds to nothing while a "
            "rank's next block is asked for ahead; bandwidth is R x bytes / t_b), and "
            "more than 2 cores."]
    print("\n".join(out))


if __name__ == "__main__":
    main()
