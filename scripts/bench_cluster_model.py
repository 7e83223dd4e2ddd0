# SPDX-License-Identifier: BSD-3-Clause
"""The section "Beyond one machine" of results/BENCHMARKS.md from scripts/bench_cluster's
measurements: strong scaling on this machine beside the model's time for the same runs,
and the model's efficiency of many workers.

The model. A study is N_b blocks of t_b seconds of one core each (W = N_b t_b of work,
the time of one process on one thread). R workers (ranks x threads) each compute a
batch of consecutive blocks at a time (engine/block_batch.h): rank 0 hands out m =
min(M, (blocks left) / 2R) blocks, at least one (guided self-scheduling, M =
BatchBlocksFor: 157 blocks of Table 1 aggregate, 8 of raw), and a worker asks for its
next batch before computing the current one, so its answer travels meanwhile
(and m is never below M / 8, so the last batches' messages do not outrun rank 0). Rank 0
takes in one message a batch and spends on it

    c(m) = c_msg + d(m)

one message at a time: c_msg receiving it and handing it to the thread that merges
(the slope of `mpcal merge`'s time against its blocks less BM_BlockToRankZero: a
shard's block read and handed over), d(m) decoding, checking and merging it: its
counts, sketches and maxima once, and every block's 48 moments, which must merge
block by block to give one process's bits (BM_BatchToRankZero at 1, 19 and 157
blocks; linear in between, d grows less than linearly as a batch's sketches fill
their span of bins). Its message is b(m) bytes, from the same benchmark.

simulate() plays this out: the workers on cores of their own, rank 0 as one server
handling results in the order they arrive (after a link into rank 0 of a given
bandwidth, or none), and the run ends when rank 0 has handled the last; E = W / (R T).
Rank 0 keeps up while R c(M) < M t_b, i.e. its cost a block c(M) / M stays below t_b /
R. On this machine the C cores the runs got are shared by the workers and rank 0:

    T_R = max((W + C_0) / min(R, C), C_0) + t_b,   C_0 = the sum of c(m) over the batches

Assumed: equal blocks (aggregate noise; raw blocks are cut to equal work,
BlockSizeFor); results handled in arrival order (rank 0 merges in block order, but
batches are claimed in order and take time in proportion to their blocks, so they
arrive nearly in order); a latency below a batch's time (hidden by the ask ahead); rank
0's node computing no blocks itself; and, unless a bandwidth is given, a network into
rank 0 that carries every result at once: the weakest assumption, since every rank
sends to rank 0's one link.
"""
import argparse
import heapq
import math
import statistics

RANKS_HERE = (2, 4, 8)  # the MPI runs of scripts/bench_cluster, 1 thread a rank
STUDIES = (("aggregate", 1_000_000), ("raw", 16_384))
# BatchBlocksFor (studies/point_runner.h) at the default block size of each study.
BATCH_BLOCKS = {"aggregate": 157, "raw": 8}
# BM_BatchToRankZero's batches (experiments/engine/bench/engine_bench.cc).
TEN_GBE = 1.25e9  # [bytes/s], a 10 Gb/s Ethernet link into rank 0


def read(path):
    values = {}
    for line in open(path):
        key, *numbers = line.split()
        values.setdefault(key, []).append([float(x) for x in numbers])
    return values


def interpolate(points, m):
    """Piecewise linear through points [(m, y)] sorted by m, extended by the end slopes."""
    if len(points) == 1:
        return points[0][1] * m / points[0][0]
    k = 1
    while k < len(points) - 1 and points[k][0] < m:
        k += 1
    (m0, y0), (m1, y1) = points[k - 1], points[k]
    return y0 + (y1 - y0) * (m - m0) / (m1 - m0)


class Rank0:
    """Rank 0's time and bytes for a batch of m blocks: c_msg + d(m) [s] and b(m),
    from measured [(m, d, b)]."""

    def __init__(self, c_msg, measured):
        self.c_msg = c_msg
        self.d = sorted((m, d) for m, d, _ in measured)
        self.b = sorted((m, b) for m, _, b in measured)

    def cost(self, m):
        return self.c_msg + interpolate(self.d, m)

    def bytes(self, m):
        return interpolate(self.b, m)


def batch_size(left, workers, max_batch):
    """The blocks rank 0 hands out when `left` are unclaimed (BlockPort::ClaimBatch,
    engine/block_engine.h): a share of 1 / (2 workers), at most max_batch, at least an
    eighth of it."""
    fewest = max(1, max_batch // 8)
    return min(left, max(fewest, min(max_batch, left // (2 * workers))))


def simulate(n_blocks, t_b, workers, max_batch, rank0, link=None):
    """(T, rank 0's busy time, the largest rate into rank 0 in bytes/s) of a run of
    `workers` on cores of their own (the model above); `link`: the bandwidth into rank
    0 [bytes/s], None for a free one."""
    claimed = 0

    def claim():
        nonlocal claimed
        m = batch_size(n_blocks - claimed, workers, max_batch)
        claimed += m
        return m

    held = {}  # worker -> the batch it asked for ahead
    running = []  # (end, worker, blocks)
    for w in range(min(workers, n_blocks)):
        m = claim()
        if m:
            held[w] = claim()
            heapq.heappush(running, (m * t_b, w, m))
    link_free = cpu_free = busy = 0.0
    sent = 0.0
    while running:
        t, w, m = heapq.heappop(running)
        sent += rank0.bytes(m)
        arrived = t
        if link is not None:
            link_free = max(t, link_free) + rank0.bytes(m) / link
            arrived = link_free
        cpu_free = max(arrived, cpu_free) + rank0.cost(m)
        busy += rank0.cost(m)
        nxt = held.pop(w, 0)
        if nxt:
            held[w] = claim()
            heapq.heappush(running, (t + nxt * t_b, w, nxt))
    return cpu_free, busy, sent / cpu_free


def efficiency(R, n_blocks, t_b, max_batch, rank0, link=None):
    T, _, _ = simulate(n_blocks, t_b, R, max_batch, rank0, link)
    return n_blocks * t_b / (R * T)


def shared_cores_time(W, t_b, C_0, workers, cores):
    """An MPI run of `workers` on `cores` shared with rank 0's C_0 seconds."""
    return max((W + C_0) / min(workers, cores), C_0) + t_b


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
        self.merge_s = statistics.median((r[0] - r[1]) / (n_blocks - small_blocks)
                                         for r in m["merge"])
        self.codec_s = m["codec_ns"][0][0] * 1e-9
        # BM_BatchToRankZero: [blocks, ns a block, bytes a block].
        self.rank0 = Rank0(max(self.merge_s - self.codec_s, 0.0),
                           [(r[0], r[0] * r[1] * 1e-9, r[0] * r[2]) for r in m["batch_ns"]])

    def W(self, mode):
        return self.walls[mode][0]

    def t_b(self, mode):
        return self.W(mode) / self.blocks[mode][1]

    def rank0_total(self, mode, workers):
        """Rank 0's time over the batches of a run of `workers` here."""
        _, n_blocks = self.blocks[mode]
        _, busy, _ = simulate(n_blocks, self.t_b(mode), workers, BATCH_BLOCKS[mode],
                              self.rank0)
        return busy


def cores_got(costs, mode, cores):
    """The cores the runs of `mode` got on a shared machine: W / (T_1x2 - t_b), the
    speed-up of one process on 2 threads, at most `cores`."""
    return min(cores, costs.W(mode) / (costs.walls[mode][1] - costs.t_b(mode)))


def scaling_table(costs, cores):
    out = ["| study | cores the runs got | run | measured | model | measured / model |",
           "|---|---|---|---|---|---|"]
    for mode, trials in STUDIES:
        W, t_b = costs.W(mode), costs.t_b(mode)
        C = cores_got(costs, mode, cores)
        runs = [("1 rank x 1 thread", W), ("1 rank x 2 threads", W / min(2, C) + t_b)]
        runs += [(f"{R} ranks x 1 thread",
                  shared_cores_time(W, t_b, costs.rank0_total(mode, R), R, C))
                 for R in RANKS_HERE]
        for (name, model), measured in zip(runs, costs.walls[mode]):
            note = " (gives C)" if name.endswith("2 threads") and C < cores else ""
            out.append(f"| Table 1, {mode}, {trials} trials | {C:.2f} | {name} | "
                       f"{measured:.3f} s | {model:.3f} s{note} | {measured / model:.2f} |")
    return out


def unmodelled_text(extra):
    """The sentence on the MPI runs' CPU a block beyond the model, `extra` seconds."""
    if extra >= 0:
        return (f"The aggregate MPI runs take {extra * 1e6:.0f} µs of CPU a block more "
                "than the model (the median over 2, 4 and 8 ranks): what c(m) leaves out, "
                "rank 0's thread that polls MPI, receives and answers, and the other ranks' "
                "polling for their answers, on cores the workers share.")
    # Less than the model: no cost c(m) leaves out can be negative, so the machine ran
    # the MPI runs faster than the one-process runs that give t_b and C.
    return (f"The aggregate MPI runs take {-extra * 1e6:.0f} µs of CPU a block less than "
            "the model (the median over 2, 4 and 8 ranks): no cost the model leaves out "
            "is negative, so the machine's speed changed between the one-process runs "
            "that give t_b and C and the MPI runs, and the table's ratios are no closer "
            "than that.")


def unmodelled_per_block(costs, cores):
    """What the aggregate MPI runs here took beyond the model, as CPU seconds a block
    (the median over the rank counts): rank 0's MPI thread's polling and answering and
    the ranks' polling for their answers, which c(m) does not hold."""
    mode = "aggregate"
    W, t_b, (_, n_blocks) = costs.W(mode), costs.t_b(mode), costs.blocks[mode]
    C = cores_got(costs, mode, cores)
    extra = [(measured - shared_cores_time(W, t_b, costs.rank0_total(mode, R), R, C))
             * C / n_blocks for R, measured in zip(RANKS_HERE, costs.walls[mode][2:])]
    return statistics.median(extra)


def cluster_table(costs):
    out = ["| study | W | R | E | rank 0 busy | into rank 0 | E, 10 Gb/s into rank 0 |",
           "|---|---|---|---|---|---|---|"]
    for name, n, mode in (("Table 1 aggregate, 10^7 trials", 10**7, "aggregate"),
                          ("Table 1 aggregate, 10^9 trials", 10**9, "aggregate"),
                          ("Table 1 raw, 10^6 trials", 10**6, "raw")):
        block, _ = costs.blocks[mode]
        t_b = costs.t_b(mode)
        n_blocks = math.ceil(n / block)
        W = n_blocks * t_b
        for R in (100, 1000):
            T, busy, rate = simulate(n_blocks, t_b, R, BATCH_BLOCKS[mode], costs.rank0)
            slow = efficiency(R, n_blocks, t_b, BATCH_BLOCKS[mode], costs.rank0, TEN_GBE)
            out.append(f"| {name} | {W:.0f} core-s | {R} | {W / (R * T):.2f} | "
                       f"{busy / T:.0%} | {rate / 1e6:.0f} MB/s | {slow:.2f} |")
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
    r0 = costs.rank0
    block, n_blocks = costs.blocks["aggregate"]
    t_b, M = costs.t_b("aggregate"), BATCH_BLOCKS["aggregate"]
    raw_block, _ = costs.blocks["raw"]
    out = ["## Beyond one machine", "",
           f"Written by `scripts/bench_cluster`; {a.machine}; {a.mpi}, shared memory "
           "(`mpirun --oversubscribe --mca btl self,vader`); load average "
           f"{a.load}. Wall time from each run's run.json, the median of 3 runs "
           "alternated; 4 and 8 ranks are oversubscribed.", ""]
    out += scaling_table(costs, a.cores)
    out += ["",
            f"Per block of Table 1, aggregate ({block} trials, {n_blocks} blocks): "
            f"**{t_b * 1e3:.2f} ms** on one core; sent alone (a shard's block, "
            f"engine/block_codec.h) **{costs.bytes_per_block:.0f} bytes**, which rank 0 "
            f"decodes, checks and merges in **{costs.codec_s * 1e6:.1f} µs** "
            "(BM_BlockToRankZero). A rank sends batches of up to "
            f"{M} blocks (engine/block_batch.h), of which rank 0 decodes, checks and "
            f"merges one of {M} blocks in **{(r0.cost(M) - r0.c_msg) * 1e6:.0f} µs, "
            f"{(r0.cost(M) - r0.c_msg) / M * 1e6:.2f} µs a block** ({r0.bytes(M) / M:.0f} "
            f"bytes a block), and one of {max(1, M // 8)} in "
            f"{(r0.cost(max(1, M // 8)) - r0.c_msg) * 1e6:.0f} µs (BM_BatchToRankZero); "
            f"it takes a message in in c_msg = **{r0.c_msg * 1e6:.1f} µs** (the slope "
            "of `mpcal merge`'s wall time against its blocks, 4 shards of 10^6 and of "
            f"2 x 10^5 trials, {costs.merge_s * 1e6:.1f} µs a block, less the decoding "
            f"and merging). So rank 0 spends **{r0.cost(M) / M * 1e6:.2f} µs a block** of "
            f"a full batch against {(r0.c_msg + costs.codec_s) * 1e6:.1f} µs for a block "
            f"sent alone. A raw block ({raw_block} trials) takes "
            f"{costs.t_b('raw') * 1e3:.0f} ms, in batches "
            f"of up to {BATCH_BLOCKS['raw']}.", "",
            "The model (scripts/bench_cluster_model.py): R workers compute batches of "
            "m = min(M, blocks left / 2R) blocks, at least M / 8, asking for the next "
            "before computing the current; rank 0 handles the results one at a time, "
            "c(m) = c_msg + d(m) each, in the "
            "order they arrive; E = W / (R T), T when rank 0 has handled the last. Rank 0 "
            "keeps up while c(M) / M < t_b / R. On this machine the runs share C cores "
            "(W / (T_1x2 - t_b), at most its cores) with rank 0:", "",
            "    T_R = max((W + C_0) / min(R, C), C_0) + t_b,   C_0 = the sum of c(m) over "
            "the run's batches", ""]
    extra = unmodelled_per_block(costs, a.cores)
    out += [unmodelled_text(extra), ""]
    out += cluster_table(costs)
    R = 1000
    T, _, rate = simulate(math.ceil(10**9 / block), t_b, R, M, r0)
    out += ["",
            f"Rank 0 keeps up with 1000 workers while its cost a block stays below "
            f"t_b / 1000 = {t_b / R * 1e6:.2f} µs: a full batch costs it "
            f"{r0.cost(M) / M * 1e6:.2f} µs a block; a block sent alone "
            f"{(r0.c_msg + costs.codec_s) * 1e6:.1f} µs. The network: at 1000 workers "
            f"rank 0 takes in {rate / 1e6:.0f} MB/s (10^9 aggregate trials) in "
            f"~{R / (M * t_b):.0f} results a second; the last column gives E when that passes through one 10 "
            "Gb/s link into rank 0 after the workers. Not measured here: a real network "
            "(its latency is assumed hidden behind the ask ahead, and its bandwidth into "
            "rank 0 free but in the last column: the weakest assumption, as every rank "
            "sends to rank 0's one link), c_msg of a real MPI receive (taken from a "
            "shard's read and hand-over), and more than 2 cores."]
    print("\n".join(out))


if __name__ == "__main__":
    main()
