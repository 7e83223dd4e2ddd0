// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The Monte Carlo engine's scheduling: blocks of trials are the unit of work. Blocks
// run in parallel (OpenMP threads claiming the next block from a shared counter); their
// results are consumed strictly in block order, one at a time, on a consumer thread of
// their own, so that whatever consumes them (a reduction, a trials.csv writer, a
// checkpoint) sees the same sequence for any thread count, and its file I/O never holds
// up the workers: the lock guards only the hand-over of a finished block.
//
// On a stop request no new block starts, and no more are consumed; blocks in flight
// finish or are abandoned (run throws BlockAbandoned: RunBlock gives up within a
// trial, a long raw trial within a chunk of samples), and the consumed prefix
// [first_block, returned index) is complete. Blocks finished but not consumed, or
// beyond a gap, are dropped (a resume recomputes them: each block is a pure
// function of its index). Other exceptions never escape a worker or the consumer:
// the first is rethrown after all have stopped.
//
// Blocks may also be computed elsewhere (other MPI ranks) or read back (shard files):
// a RemoteWorkers object, run on a thread of its own, claims blocks from the same
// counter through a BlockPort and hands their results over as the local workers do;
// it may claim a batch, a range of consecutive blocks (BatchRule), and hand over one
// result for the range, consumed as one step in its place in the block order.

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>

namespace mpcal::experiments {

// Thrown by a run function that gives up its block on a stop request: the block is
// left out, as if it had never started.
struct BlockAbandoned {};

// How the claims of remote workers are cut into batches (BlockPort::ClaimBatch): at
// most max_blocks consecutive blocks, never past segment_end(first) (e.g. the end of
// a study point's blocks; null: no segments).
struct BatchRule {
  std::int64_t max_blocks = 1;
  std::function<std::int64_t(std::int64_t)> segment_end;
};

namespace block_engine_internal {

// The blocks [first, end).
struct Range {
  std::int64_t first = 0;
  std::int64_t end = 0;
};

// A result waiting to be consumed: of the blocks [its key, end).
template <typename Result>
struct Pending {
  std::int64_t end = 0;
  Result result;
};

// The hand-over between the workers and the consumer.
template <typename Result>
struct Exchange {
  std::mutex mutex;
  std::condition_variable changed;
  std::map<std::int64_t, Pending<Result>> pending;  // finished, not yet consumed
  bool workers_done = false;
  // The first block a worker gave up (BlockAbandoned); no block starts after one is.
  std::int64_t abandoned = -1;
  std::atomic<bool> any_abandoned{false};
  std::exception_ptr error;
  std::atomic<bool> failed{false};
  const std::atomic<bool>* stop = nullptr;
  std::atomic<std::int64_t> claimed{0};  // the next block to hand out
  std::int64_t num_blocks = 0;
  std::size_t max_pending = 0;
  int workers = 1;  // local threads and remote workers
  BatchRule batching;

  // The end of the batch that starts at `first` (< num_blocks): a share of
  // 1 / (2 workers) of the blocks left, at most the rule's max_blocks and at least an
  // eighth of it. So batches are long while many blocks are left and shorter at the
  // end, where a long one would keep the run waiting for it alone (guided
  // self-scheduling), but not so short that the messages of the last ones outrun
  // rank 0 (scripts/bench_cluster_model.py plays the rule out).
  std::int64_t BatchEnd(std::int64_t first) const {
    const std::int64_t share = (num_blocks - first) / (2 * std::int64_t{workers});
    const std::int64_t fewest = std::max<std::int64_t>(1, batching.max_blocks / 8);
    std::int64_t end = first + std::clamp<std::int64_t>(
                                   share, fewest, std::max(fewest, batching.max_blocks));
    if (batching.segment_end) end = std::min(end, batching.segment_end(first));
    return std::clamp(end, first + 1, num_blocks);
  }

  bool Stopping() const {
    return failed.load() || any_abandoned.load() || (stop != nullptr && stop->load());
  }

  void Abandon(std::int64_t block) {
    const std::lock_guard<std::mutex> lock(mutex);
    if (abandoned < 0 || block < abandoned) abandoned = block;
    any_abandoned.store(true);
    changed.notify_all();
  }

  void Fail(std::exception_ptr e) {
    const std::lock_guard<std::mutex> lock(mutex);
    if (!error) error = e;
    failed.store(true);
    changed.notify_all();
  }
};

}  // namespace block_engine_internal

// What a RemoteWorkers object sees of the engine. Thread-safe.
template <typename Result>
class BlockPort {
 public:
  static constexpr std::int64_t kNoRoom = -2;  // too many blocks wait: Wait, then retry
  static constexpr std::int64_t kNoMore = -1;  // all claimed, or the run stops

  explicit BlockPort(block_engine_internal::Exchange<Result>& x) : x_(x) {}

  // The next block to compute, kNoRoom or kNoMore; never blocks.
  std::int64_t Claim() {
    const std::lock_guard<std::mutex> lock(x_.mutex);
    if (x_.Stopping()) return kNoMore;
    if (x_.pending.size() > x_.max_pending) return kNoRoom;
    const std::int64_t block = x_.claimed.fetch_add(1);
    return block < x_.num_blocks ? block : kNoMore;
  }
  // The blocks [first, end) to compute and deliver as one result, cut by the run's
  // BatchRule (one block without one); first is kNoRoom or kNoMore as Claim's.
  struct Batch {
    std::int64_t first = kNoMore;
    std::int64_t end = kNoMore;
  };
  Batch ClaimBatch() {
    const std::lock_guard<std::mutex> lock(x_.mutex);
    if (x_.Stopping()) return {};
    if (x_.pending.size() > x_.max_pending) return {kNoRoom, kNoRoom};
    // The local threads take one block at a time from the counter, without the lock.
    std::int64_t first = x_.claimed.load();
    while (first < x_.num_blocks) {
      const std::int64_t end = x_.BatchEnd(first);
      if (x_.claimed.compare_exchange_weak(first, end)) return {first, end};
    }
    return {};
  }
  void Deliver(std::int64_t block, Result result) {
    Deliver(block, block + 1, std::move(result));
  }
  // The result of the batch [first, end).
  void Deliver(std::int64_t first, std::int64_t end, Result result) {
    const std::lock_guard<std::mutex> lock(x_.mutex);
    x_.pending.emplace(first,
                       block_engine_internal::Pending<Result>{end, std::move(result)});
    x_.changed.notify_all();
  }
  // A block, or the first of a batch, given up.
  void Abandon(std::int64_t block) { x_.Abandon(block); }
  void Fail(std::exception_ptr e) { x_.Fail(e); }
  bool Stopping() const { return x_.Stopping(); }
  // Until the exchange changes (a block consumed, a failure), at most `timeout`.
  void Wait(std::chrono::microseconds timeout) {
    std::unique_lock<std::mutex> lock(x_.mutex);
    x_.changed.wait_for(lock, timeout);
  }

 private:
  block_engine_internal::Exchange<Result>& x_;
};

// Workers outside this process's threads. Serve runs on a thread of the engine's
// from the start of the run; it returns once none of the blocks it claimed is still
// out (each delivered or abandoned), or, when the run stops, once it gives up on
// them (a block it never delivers leaves a gap: the consumer stops before it).
template <typename Result>
class RemoteWorkers {
 public:
  virtual ~RemoteWorkers() = default;
  virtual int threads() const = 0;  // the workers it stands for (bounds the pending)
  virtual void Serve(BlockPort<Result>& port) = 0;
  // Some of its workers gave up blocks for a stop request of their own.
  virtual bool interrupted() const { return false; }
};

// Runs run(block, thread) for blocks [first_block, num_blocks) on `threads` worker
// threads (and `remote`'s, when given; threads may then be 0, and its claims are cut
// by `batching`) and calls consume(block, result) in increasing block order on one
// more thread (for a batch: consume(its first block, its result)). A worker that
// finds more than max_pending = 4 threads + 4 results waiting to be consumed waits
// for the consumer (memory stays bounded when consuming is the slower part). So after
// a stop at most max_pending + 2 threads results finish: those waiting, those just
// handed over and those being computed.
// With `remote` and run_batch(first, end, thread) (the result of the blocks
// [first, end) as one), the local threads too claim batches by `batching`. Results
// are consumed in order, so while a remote batch is out a local thread that took
// single blocks would stop after max_pending of them and wait, idle, for the batch
// (Table 1 aggregate, 10^6 trials, on 2 ranks of 1 thread each: 3.6-4.1 s, one
// core's time; with local batches 2.1-2.2 s, as one process's 2 threads). A local
// batch as long as a remote one keeps both busy.
// Returns the index one past the last consumed block.
template <typename RunFn, typename ConsumeFn, typename RunBatchFn = std::nullptr_t>
std::int64_t RunBlocksInOrder(
    std::int64_t num_blocks, std::int64_t first_block, int threads,
    const std::atomic<bool>* stop, RunFn run, ConsumeFn consume,
    RemoteWorkers<decltype(run(std::int64_t{0}, 0))>* remote = nullptr,
    BatchRule batching = {}, RunBatchFn run_batch = nullptr) {
  using Result = decltype(run(std::int64_t{0}, 0));
  block_engine_internal::Exchange<Result> x;
  const int all_threads = threads + (remote != nullptr ? remote->threads() : 0);
  const std::size_t max_pending = 4 * static_cast<std::size_t>(all_threads) + 4;
  x.stop = stop;
  x.claimed.store(first_block);
  x.num_blocks = num_blocks;
  x.max_pending = max_pending;
  x.workers = std::max(all_threads, 1);
  x.batching = std::move(batching);
  std::int64_t next = first_block;
  std::thread consumer([&] {
    std::unique_lock<std::mutex> lock(x.mutex);
    while (!x.failed.load()) {
      x.changed.wait(lock, [&] {
        return x.failed.load() || x.workers_done || x.abandoned == next ||
               (!x.pending.empty() && x.pending.begin()->first == next);
      });
      // A stop ends the consuming too: whatever waits is dropped, so the stop waits
      // for at most the one block being consumed (its trials.csv lines).
      if (x.stop != nullptr && x.stop->load()) {
        x.changed.notify_all();  // a worker waiting for room stops waiting
        break;
      }
      if (x.pending.empty() || x.pending.begin()->first != next) {
        if (x.workers_done || x.failed.load() || x.abandoned == next) break;
        continue;
      }
      const std::int64_t end = x.pending.begin()->second.end;
      Result result = std::move(x.pending.begin()->second.result);
      x.pending.erase(x.pending.begin());
      x.changed.notify_all();  // a worker may wait for room
      lock.unlock();
      try {
        consume(next, std::move(result));
      } catch (...) {
        x.Fail(std::current_exception());
      }
      lock.lock();
      next = end;
    }
  });
  // Blocks are claimed from one counter, so in index order: the loop schedule may not
  // be (OpenMP 5 makes schedule(dynamic) nonmonotonic, and LLVM's libomp then gives
  // each thread a range of its own to steal from). Out of order, a worker waiting for
  // room could hold the very block the consumer waits for: with libomp the engine
  // deadlocked once the pending blocks filled up.
  std::thread remote_thread;
  if (remote != nullptr) {
    remote_thread = std::thread([&] {
      BlockPort<Result> port(x);
      try {
        remote->Serve(port);
      } catch (...) {
        x.Fail(std::current_exception());
      }
    });
  }
  constexpr bool kCanBatch = !std::is_same_v<RunBatchFn, std::nullptr_t>;
  const bool local_batches = kCanBatch && remote != nullptr;
  std::atomic<std::int64_t>& claimed = x.claimed;
  const auto claim = [&]() -> block_engine_internal::Range {
    if (threads == 0) return {num_blocks, num_blocks};
    if (!local_batches) {
      const std::int64_t block = claimed.fetch_add(1);
      return {block, block + 1};
    }
    std::int64_t first = claimed.load();
    while (first < num_blocks) {
      const std::int64_t end = x.BatchEnd(first);
      if (claimed.compare_exchange_weak(first, end)) return {first, end};
    }
    return {num_blocks, num_blocks};
  };
#pragma omp parallel num_threads(threads > 0 ? threads : 1) if (threads > 0)
  for (block_engine_internal::Range r = claim(); r.first < num_blocks; r = claim()) {
    if (x.Stopping()) break;
    try {
      const int thread = omp_get_thread_num();
      Result result = [&] {
        if constexpr (kCanBatch) {
          if (r.end > r.first + 1) return run_batch(r.first, r.end, thread);
        }
        return run(r.first, thread);
      }();
      std::unique_lock<std::mutex> lock(x.mutex);
      x.pending.emplace(r.first,
                        block_engine_internal::Pending<Result>{r.end, std::move(result)});
      x.changed.notify_all();
      // Room before the next block: a worker claims one only while at most
      // max_pending wait. (No deadlock: the block the consumer waits for was claimed
      // before every pending one, so its worker is computing it, not waiting; or it
      // was abandoned, and the consumer stops there.)
      x.changed.wait(lock,
                     [&] { return x.Stopping() || x.pending.size() <= max_pending; });
    } catch (const BlockAbandoned&) {
      x.Abandon(r.first);  // a gap: the consumer stops before it
    } catch (...) {
      x.Fail(std::current_exception());
    }
  }
  if (remote_thread.joinable()) remote_thread.join();
  {
    const std::lock_guard<std::mutex> lock(x.mutex);
    x.workers_done = true;
    x.changed.notify_all();
  }
  consumer.join();
  if (x.error) std::rethrow_exception(x.error);
  return next;
}

}  // namespace mpcal::experiments
