# SPDX-License-Identifier: BSD-3-Clause
"""The section "Beyond one machine" of results/BENCHMARKS.md from scripts/bench_cluster's
measurements: strong scaling on this machine beside the model's time for the same runs,
and the model's efficiency of many workers.

The model. A study is N_b blocks of t_b seconds of one core each (W = N_b t_b of work,
the time of one process on one thread). R workers (ranks x threads) on C cores compute
them while rank 0 receives, checks, decodes and merges every block in order, c_0
seconds each, one at a time, on a core the workers share. So an MPI run takes

    T_R = max((W + N_b c_0) / min(R, C), N_b c_0) + t_b      (the last block ends alone)

and one process on R threads W / R + t_b (it merges without decoding; W holds that).
On a cluster every worker has a core (C = R) and the efficiency is E = W / (R T_R).
Rank 0 is not the limit while t_b >= R c_0; E >= 0.9 needs
t_b in [R c_0 / 0.9, W / 9R] roughly. Assumed: equal blocks (aggregate noise; raw
blocks are cut to equal work, BlockSizeFor), c_0 independent of the block size (an
accumulator a block; no trials.csv) and measured without a network (the slope of
`mpcal merge`, which reads, checks, decodes and merges blocks in order as rank 0 does
a rank's message), messages that overlap with computing (a rank asks for its next
block before computing the current one, so a latency below t_b is hidden), and a
network into rank 0 that carries R results of the measured size, and 3 R messages
(ask, answer, result), per t_b.
"""
import argparse
import math
import statistics

RANKS_HERE = (2, 4, 8)  # the MPI runs of scripts/bench_cluster, 1 thread a rank
STUDIES = (("aggregate", 1_000_000), ("raw", 16_384))


def read(path):
    values = {}
    for line in open(path):
        key, *numbers = line.split()
        values.setdefault(key, []).append([float(x) for x in numbers])
    return values


def mpi_time(W, n_blocks, c_0, workers, cores):
    return max((W + n_blocks * c_0) / min(workers, cores), n_blocks * c_0) + W / n_blocks


def efficiency(R, W, n_blocks, c_0):
    return W / (R * mpi_time(W, n_blocks, c_0, R, R))


class Costs:
    """The measured costs of a block of each study and of rank 0's work on one."""

    def __init__(self, m):
        self.walls = {}  # mode -> medians of [1x1, 1x2, 2x1, 4x1, 8x1]
        self.blocks = {}  # mode -> (block size, number of blocks)
        for mode, trials in STUDIES:
            runs = m[mode]
            self.walls[mode] = [statistics.median(r[k] for r in runs)
                                for k in range(len(runs[0]))]
            block = int(m["block_size_" + mode][0][0])
            self.blocks[mode] = (block, math.ceil(trials / block))
        block, n_blocks = self.blocks["aggregate"]
        self.bytes_per_block = m["shard_bytes"][0][0] / n_blocks
        small_blocks = math.ceil(200_000 / block)
        self.c_0 = statistics.median((r[0] - r[1]) / (n_blocks - small_blocks)
                                     for r in m["merge"])
        self.codec_s = m["codec_ns"][0][0] * 1e-9

    def W(self, mode):
        return self.walls[mode][0]

    def t_b(self, mode):
        return self.W(mode) / self.blocks[mode][1]


def cores_got(costs, mode, cores):
    """The cores the runs of `mode` got on a shared machine: W / (T_1x2 - t_b), the
    speed-up of one process on 2 threads, at most `cores`."""
    return min(cores, costs.W(mode) / (costs.walls[mode][1] - costs.t_b(mode)))


def scaling_table(costs, cores):
    out = ["| study | cores the runs got | run | measured | model | measured / model |",
           "|---|---|---|---|---|---|"]
    for mode, trials in STUDIES:
        W, (_, n_blocks) = costs.W(mode), costs.blocks[mode]
        C = cores_got(costs, mode, cores)
        runs = [("1 rank x 1 thread", W),
                ("1 rank x 2 threads", W / min(2, C) + costs.t_b(mode))]
        runs += [(f"{R} ranks x 1 thread", mpi_time(W, n_blocks, costs.c_0, R, C))
                 for R in RANKS_HERE]
        for (name, model), measured in zip(runs, costs.walls[mode]):
            note = " (gives C)" if name.endswith("2 threads") and C < cores else ""
            out.append(f"| Table 1, {mode}, {trials} trials | {C:.2f} | {name} | "
                       f"{measured:.3f} s | {model:.3f} s{note} | {measured / model:.2f} |")
    return out


def unmodelled_per_block(costs, cores):
    """What the aggregate MPI runs here took beyond the model, as CPU seconds a block
    (the median over the rank counts): rank 0's MPI thread, which polls, receives and
    answers, and the ranks' own polling, none of which c_0 holds."""
    mode = "aggregate"
    W, (_, n_blocks) = costs.W(mode), costs.blocks[mode]
    C = cores_got(costs, mode, cores)
    extra = [(measured - mpi_time(W, n_blocks, costs.c_0, R, C)) * C / n_blocks
             for R, measured in zip(RANKS_HERE, costs.walls[mode][2:])]
    return statistics.median(extra)


def cluster_table(costs):
    c_0 = costs.c_0
    out = ["| study | W | R | E, default block | E >= 0.9 at R = 1000 with blocks of |",
           "|---|---|---|---|---|"]
    for name, n, mode in (("Table 1 aggregate, 10^7 trials", 10**7, "aggregate"),
                          ("Table 1 aggregate, 10^9 trials", 10**9, "aggregate"),
                          ("Table 1 raw, 10^6 trials", 10**6, "raw")):
        default, _ = costs.blocks[mode]
        t_trial = costs.W(mode) / dict(STUDIES)[mode]
        W = n * t_trial
        low, high = 1000 * c_0 / 0.9 / t_trial, W / 9000 / t_trial
        window = (f"{math.ceil(low)} to {math.floor(high)} trials" if low <= high
                  else "none: too little work for 1000 workers")
        for R in (100, 1000):
            E = efficiency(R, W, math.ceil(n / default), c_0)
            limit = " (rank 0's merge)" if R * c_0 > default * t_trial else ""
            out.append(f"| {name} | {W:.0f} core-s | {R} | {E:.2f} at {default} trials"
                       f"{limit} | {window if R == 1000 else ''} |")
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("measured")
    p.add_argument("--cores", type=int, required=True)
    p.add_argument("--machine", required=True)
    p.add_argument("--mpi", required=True)
    p.add_argument("--load", required=True)
    a = p.parse_args()
    costs = Costs(read(a.measured))
    block, n_blocks = costs.blocks["aggregate"]
    t_b, c_0 = costs.t_b("aggregate"), costs.c_0
    raw_block, raw_blocks = costs.blocks["raw"]
    out = ["## Beyond one machine", "",
           f"Written by `scripts/bench_cluster`; {a.machine}; {a.mpi}, shared memory "
           "(`mpirun --oversubscribe --mca btl self,vader`); load average "
           f"{a.load}. Wall time from each run's run.json, the median of 3 runs "
           "alternated; 4 and 8 ranks are oversubscribed.", ""]
    out += scaling_table(costs, a.cores)
    out += ["",
            f"Per block of Table 1, aggregate ({block} trials, {n_blocks} blocks): "
            f"**{costs.bytes_per_block:.0f} bytes** sent to rank 0 (the block's "
            "accumulators, engine/block_codec.h; a shard file holds the same), "
            f"**{t_b * 1e3:.2f} ms** on one core, and **{c_0 * 1e6:.1f} µs** of rank 0's "
            "time (the slope of `mpcal merge`'s wall time against the blocks, 4 shards of "
            "10^6 and of 2 x 10^5 trials: reading, checking, decoding and merging in order, "
            "as rank 0 does a message; of it, decoding with its checks and merging take "
            f"{costs.codec_s * 1e6:.1f} µs, BM_BlockToRankZero). A raw block "
            f"({raw_block} trials) is the same bytes and "
            f"{costs.t_b('raw') * 1e3:.0f} ms.", "",
            "The model (scripts/bench_cluster_model.py), for R workers (ranks x threads) "
            "on C cores:", "",
            "    T_R = max((W + N_b c_0) / min(R, C), N_b c_0) + t_b,   E = W / (R T_R)", "",
            "with W = N_b t_b the work (the 1 x 1 run), t_b a block's time, c_0 rank 0's "
            "time per block; one process on R threads takes W / min(R, C) + t_b. Here C is "
            "the cores the runs got of this shared machine, W / (T_1x2 - t_b) (at most its "
            "cores): the model's times above use it and the measured c_0. On a cluster "
            "C = R. Rank 0 is the limit once R c_0 > t_b; the last block once R t_b nears a "
            "tenth of W. E >= 0.9 needs blocks of t_b in [R c_0 / 0.9, W / 9R].", ""]
    extra = unmodelled_per_block(costs, a.cores)
    out += [f"The aggregate MPI runs take {extra * 1e6:.0f} µs of CPU a block more "
            "than the model (the median over 2, 4 and 8 ranks): what c_0 leaves out, rank "
            "0's thread that polls MPI, receives and answers, and the other ranks' polling "
            "for their answers, on cores the workers share. On a cluster, rank 0's part of it "
            "adds to c_0.", ""]
    out += cluster_table(costs)
    R = 1000
    out += ["",
            f"So from ~{t_b / c_0:.0f} workers on, the default {block}-trial aggregate block "
            f"({t_b * 1e3:.2f} ms) is too short: rank 0 then spends more per block than "
            "the workers take to make one; at the default block, E >= 0.9 at 1000 "
            f"workers needs c_0 <= {t_b / (0.9 * R) * 1e6:.2f} µs. `--block-size` in the "
            "window reaches it today. The network: at 1000 workers and the default "
            f"aggregate block rank 0 takes in {R * costs.bytes_per_block / t_b / 1e9:.1f} "
            f"GB/s in {R / t_b / 1e6:.2f} M results/s (and as many asks and answers); a "
            "block k times larger, about 1/k of both. Not measured here: a real network (its latency is assumed hidden behind "
            "the ask ahead; its bandwidth and message rate into rank 0 are assumed free, the "
            "weakest assumption: many ranks sending to one at once share its one link) and "
            "more than 2 cores."]
    print("\n".join(out))


if __name__ == "__main__":
    main()
