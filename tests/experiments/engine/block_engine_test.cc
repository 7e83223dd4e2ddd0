// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/engine/block_engine.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "experiments/engine/monte_carlo.h"

namespace mpcal::experiments {
namespace {

// Wait until `done()` or 10 s have passed (a bound far above any scheduling delay:
// the tests below would time out, not pass, if the engine held the workers).
template <typename Done>
void WaitFor(Done done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!done() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::microseconds(50));
  }
}

TEST(RunBlocksInOrder, ConsumesInBlockOrderForAnyThreadCount) {
  const std::int64_t blocks = 1429;
  for (int threads : {1, 2, 4}) {
    std::vector<std::int64_t> seen;
    const std::int64_t done = RunBlocksInOrder(
        blocks, 0, threads, nullptr, [](std::int64_t b, int) { return b * b; },
        [&](std::int64_t b, std::int64_t&& r) {
          EXPECT_EQ(r, b * b);
          seen.push_back(b);
        });
    ASSERT_EQ(done, blocks);
    for (std::size_t i = 0; i < seen.size(); ++i)
      EXPECT_EQ(seen[i], static_cast<std::int64_t>(i));
  }
}

// Blocks after 60 wait (up to 10 s) for the stop, so that however the threads are
// scheduled none can run ahead to the end before block 50 is consumed and stops the
// run: only blocks already in flight then complete.
TEST(RunBlocksInOrder, StopLeavesAContiguousPrefix) {
  const std::int64_t blocks = 10000;
  std::atomic<bool> stop{false};
  std::vector<std::int64_t> seen;
  const std::int64_t done = RunBlocksInOrder(
      blocks, 0, 2, &stop,
      [&](std::int64_t b, int) {
        if (b > 60) WaitFor([&] { return stop.load(); });
        return b;
      },
      [&](std::int64_t b, std::int64_t&&) {
        seen.push_back(b);
        if (b == 50) stop.store(true);
      });
  EXPECT_LT(done, blocks);
  EXPECT_GE(done, 51);
  ASSERT_EQ(static_cast<std::int64_t>(seen.size()), done);
  for (std::int64_t i = 0; i < done; ++i) EXPECT_EQ(seen[static_cast<std::size_t>(i)], i);
}

// A block given up on a stop (BlockAbandoned) is a gap: the blocks before it are
// consumed, none after it, and no exception reaches the caller.
TEST(RunBlocksInOrder, AnAbandonedBlockEndsThePrefixWithoutAnError) {
  std::vector<std::int64_t> seen;
  const std::int64_t done = RunBlocksInOrder(
      40, 0, 2, nullptr,
      [](std::int64_t b, int) {
        if (b == 17) throw BlockAbandoned{};
        return b;
      },
      [&](std::int64_t b, std::int64_t&&) { seen.push_back(b); });
  EXPECT_EQ(done, 17);
  ASSERT_EQ(seen.size(), 17u);
  for (std::int64_t i = 0; i < done; ++i) EXPECT_EQ(seen[static_cast<std::size_t>(i)], i);
}

TEST(RunBlocksInOrder, ResumesFromAGivenBlock) {
  std::vector<std::int64_t> seen;
  RunBlocksInOrder(
      10, 6, 2, nullptr, [](std::int64_t b, int) { return b; },
      [&](std::int64_t b, std::int64_t&&) { seen.push_back(b); });
  EXPECT_EQ(seen, (std::vector<std::int64_t>{6, 7, 8, 9}));
}

TEST(RunBlocksInOrder, AnExceptionInABlockReachesTheCaller) {
  EXPECT_THROW(RunBlocksInOrder(
                   100, 0, 2, nullptr,
                   [](std::int64_t b, int) -> int {
                     if (b == 17) throw std::runtime_error("block 17");
                     return 0;
                   },
                   [](std::int64_t, int&&) {}),
               std::runtime_error);
}

// The consumer works off the lock: while it is busy with block 0 (waiting here, as a
// slow trials.csv write would), the workers go on and finish later blocks. If
// consuming held them up, block 5 would never run and the wait would time out.
TEST(RunBlocksInOrder, ConsumingDoesNotHoldUpTheWorkers) {
  std::atomic<std::int64_t> highest_run{-1};
  bool saw_workers_go_on = false;
  RunBlocksInOrder(
      40, 0, 2, nullptr,
      [&](std::int64_t b, int) {
        std::int64_t seen = highest_run.load();
        while (b > seen && !highest_run.compare_exchange_weak(seen, b)) {
        }
        return b;
      },
      [&](std::int64_t b, std::int64_t&&) {
        if (b != 0) return;
        WaitFor([&] { return highest_run.load() >= 5; });
        saw_workers_go_on = highest_run.load() >= 5;
      });
  EXPECT_TRUE(saw_workers_go_on);
}

// While the consumer is stuck on block 0, the workers finish at most max_pending
// blocks to wait plus one each just handed over, 4 * 2 + 4 + 2 for 2 threads, and
// then wait: memory stays bounded however slow the consumer. (If they did not wait,
// the 200 ms would let them run thousands of these trivial blocks.)
TEST(RunBlocksInOrder, WorkersWaitWhenTheConsumerFallsBehind) {
  std::atomic<std::int64_t> run_count{0};
  std::int64_t seen_while_stuck = 0;
  RunBlocksInOrder(
      10000, 0, 2, nullptr,
      [&](std::int64_t b, int) {
        ++run_count;
        return b;
      },
      [&](std::int64_t b, std::int64_t&&) {
        if (b != 0) return;
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
        seen_while_stuck = run_count.load();
      });
  EXPECT_GE(seen_while_stuck, 1);
  EXPECT_LE(seen_while_stuck, 4 * 2 + 4 + 2 + 1);  // + block 0 itself
}

// An exception thrown while consuming stops the run and reaches the caller; the
// blocks consumed before it stay consumed.
TEST(RunBlocksInOrder, AnExceptionWhileConsumingReachesTheCaller) {
  std::vector<std::int64_t> seen;
  EXPECT_THROW(RunBlocksInOrder(
                   1000, 0, 2, nullptr, [](std::int64_t b, int) { return b; },
                   [&](std::int64_t b, std::int64_t&&) {
                     if (b == 3) throw std::runtime_error("disk full");
                     seen.push_back(b);
                   }),
               std::runtime_error);
  EXPECT_EQ(seen, (std::vector<std::int64_t>{0, 1, 2}));
}

// Remote workers that compute b * b on a thread of their own, slowly enough that
// the local threads claim blocks too; with `fail_at` >= 0 they fail at that block.
class SquaringWorkers final : public RemoteWorkers<std::int64_t> {
 public:
  explicit SquaringWorkers(std::int64_t fail_at = -1) : fail_at_(fail_at) {}
  int threads() const override { return 1; }
  void Serve(BlockPort<std::int64_t>& port) override {
    for (;;) {
      const std::int64_t b = port.Claim();
      if (b == BlockPort<std::int64_t>::kNoMore) return;
      if (b == BlockPort<std::int64_t>::kNoRoom) {
        port.Wait(std::chrono::milliseconds(1));
        continue;
      }
      if (b == fail_at_) throw std::runtime_error("remote failure");
      std::this_thread::sleep_for(std::chrono::microseconds(20));
      port.Deliver(b, b * b);
      ++served;
    }
  }
  std::atomic<std::int64_t> served{0};

 private:
  std::int64_t fail_at_;
};

TEST(RunBlocksInOrder, RemoteWorkersShareTheBlocksAndTheOrder) {
  const std::int64_t blocks = 997;
  for (int threads : {0, 1, 2}) {
    SquaringWorkers remote;
    std::vector<std::int64_t> seen;
    const std::int64_t done = RunBlocksInOrder(
        blocks, 3, threads, nullptr,
        [](std::int64_t b, int) {
          std::this_thread::sleep_for(std::chrono::microseconds(20));
          return b * b;
        },
        [&](std::int64_t b, std::int64_t&& r) {
          EXPECT_EQ(r, b * b);
          seen.push_back(b);
        },
        &remote);
    ASSERT_EQ(done, blocks);
    ASSERT_EQ(seen.size(), static_cast<std::size_t>(blocks - 3));
    for (std::size_t i = 0; i < seen.size(); ++i) {
      EXPECT_EQ(seen[i], static_cast<std::int64_t>(i) + 3);
    }
    EXPECT_GT(remote.served.load(), 0) << threads << " local threads";
    if (threads == 0) {
      EXPECT_EQ(remote.served.load(), blocks - 3);
    }
  }
}

TEST(RunBlocksInOrder, ARemoteFailureEndsTheRunWithIt) {
  SquaringWorkers remote(/*fail_at=*/0);
  std::vector<std::int64_t> seen;
  EXPECT_THROW(RunBlocksInOrder(
                   100, 0, 0, nullptr, [](std::int64_t b, int) { return b; },
                   [&](std::int64_t b, std::int64_t&&) { seen.push_back(b); }, &remote),
               std::runtime_error);
  EXPECT_TRUE(seen.empty());
}

// Remote workers that claim batches (BlockPort::ClaimBatch) and deliver, for each,
// the list of its blocks; they record every batch they were given.
class BatchingWorkers final : public RemoteWorkers<std::vector<std::int64_t>> {
 public:
  int threads() const override { return 1; }
  void Serve(BlockPort<std::vector<std::int64_t>>& port) override {
    for (;;) {
      const auto batch = port.ClaimBatch();
      if (batch.first == BlockPort<std::vector<std::int64_t>>::kNoMore) return;
      if (batch.first == BlockPort<std::vector<std::int64_t>>::kNoRoom) {
        port.Wait(std::chrono::milliseconds(1));
        continue;
      }
      std::vector<std::int64_t> blocks;
      for (std::int64_t b = batch.first; b < batch.end; ++b) blocks.push_back(b);
      std::this_thread::sleep_for(std::chrono::microseconds(20));
      port.Deliver(batch.first, batch.end, std::move(blocks));
      given.push_back({batch.first, batch.end});
    }
  }
  std::vector<std::pair<std::int64_t, std::int64_t>> given;
};

// Batches of at most max_blocks, never across a segment (every 50 blocks here), are
// consumed in their place in the block order, between the local threads' blocks;
// they grow with the blocks left and shrink to one block at the end.
TEST(RunBlocksInOrder, RemoteBatchesKeepTheOrderAndTheSegments) {
  constexpr std::int64_t kBlocks = 1000, kSegment = 50, kMaxBatch = 16;
  for (int threads : {0, 1, 2}) {
    BatchingWorkers remote;
    std::vector<std::int64_t> seen;
    const std::int64_t done = RunBlocksInOrder(
        kBlocks, 0, threads, nullptr,
        [](std::int64_t b, int) {
          std::this_thread::sleep_for(std::chrono::microseconds(20));
          return std::vector<std::int64_t>{b};
        },
        [&](std::int64_t b, std::vector<std::int64_t>&& r) {
          EXPECT_EQ(r.front(), b);
          seen.insert(seen.end(), r.begin(), r.end());
        },
        &remote, {.max_blocks = kMaxBatch, .segment_end = [](std::int64_t b) {
                    return (b / kSegment + 1) * kSegment;
                  }});
    ASSERT_EQ(done, kBlocks);
    ASSERT_EQ(seen.size(), static_cast<std::size_t>(kBlocks));
    for (std::size_t i = 0; i < seen.size(); ++i) {
      ASSERT_EQ(seen[i], static_cast<std::int64_t>(i)) << threads << " local threads";
    }
    ASSERT_FALSE(remote.given.empty());
    std::int64_t longest = 0;
    for (const auto& [first, end] : remote.given) {
      EXPECT_LE(end - first, kMaxBatch);
      EXPECT_EQ(first / kSegment, (end - 1) / kSegment) << first << ".." << end;
      longest = std::max(longest, end - first);
    }
    // 1000 blocks for 1 to 3 workers: the first batches take the most.
    EXPECT_EQ(longest, kMaxBatch) << threads << " local threads";
    if (threads == 0) {
      EXPECT_EQ(remote.given.back().second - remote.given.back().first, 1);
    }
  }
}

// A remote worker that claims one batch and holds it until the local threads have
// run `enough` blocks (or WaitFor's 10 s pass), then delivers it and leaves.
class HoldingWorker final : public RemoteWorkers<std::vector<std::int64_t>> {
 public:
  HoldingWorker(const std::atomic<std::int64_t>& local_blocks, std::int64_t enough)
      : local_blocks_(local_blocks), enough_(enough) {}
  int threads() const override { return 1; }
  void Serve(BlockPort<std::vector<std::int64_t>>& port) override {
    const auto batch = port.ClaimBatch();
    holding = batch.first >= 0;
    if (!holding) return;
    WaitFor([&] { return local_blocks_.load() >= enough_; });
    local_blocks_while_held = local_blocks_.load();
    std::vector<std::int64_t> blocks;
    for (std::int64_t b = batch.first; b < batch.end; ++b) blocks.push_back(b);
    port.Deliver(batch.first, batch.end, std::move(blocks));
  }
  std::atomic<bool> holding{false};
  std::int64_t local_blocks_while_held = 0;

 private:
  const std::atomic<std::int64_t>& local_blocks_;
  std::int64_t enough_;
};

// Results are consumed in order, and at most max_pending (here 4 * 2 + 4 = 12) may
// wait. A local thread taking single blocks would stop after 12 of them while the
// remote batch of 64 is out; taking batches too, it runs on through 12 batches.
TEST(RunBlocksInOrder, LocalBatchesRunOnWhileARemoteBatchIsOut) {
  constexpr std::int64_t kBlocks = 4000, kMaxBatch = 64, kEnough = 4 * kMaxBatch;
  std::atomic<std::int64_t> local_blocks{0};
  HoldingWorker remote(local_blocks, kEnough);
  std::vector<std::int64_t> seen;
  const std::int64_t done = RunBlocksInOrder(
      kBlocks, 0, 1, nullptr,
      [&](std::int64_t b, int) {
        WaitFor([&] { return remote.holding.load(); });  // the remote claims first
        ++local_blocks;
        return std::vector<std::int64_t>{b};
      },
      [&](std::int64_t b, std::vector<std::int64_t>&& r) {
        EXPECT_EQ(r.front(), b);
        seen.insert(seen.end(), r.begin(), r.end());
      },
      &remote, {.max_blocks = kMaxBatch, .segment_end = {}},
      [&](std::int64_t first, std::int64_t end, int) {
        WaitFor([&] { return remote.holding.load(); });
        std::vector<std::int64_t> blocks;
        for (std::int64_t b = first; b < end; ++b) blocks.push_back(b);
        local_blocks += end - first;
        return blocks;
      });
  EXPECT_GE(remote.local_blocks_while_held, kEnough);
  ASSERT_EQ(done, kBlocks);
  ASSERT_EQ(seen.size(), static_cast<std::size_t>(kBlocks));
  for (std::size_t i = 0; i < seen.size(); ++i) {
    ASSERT_EQ(seen[i], static_cast<std::int64_t>(i));
  }
}

TEST(BlockSchedule, NumbersTheBlocksOfEveryPointInTurn) {
  const std::int64_t trials[] = {1000, 256, 1};
  const BlockSchedule s(trials, 256);
  EXPECT_EQ(s.num_blocks(), 4 + 1 + 1);
  EXPECT_EQ(s.first_block(1), 4);
  EXPECT_EQ(s.first_block(2), 5);
  const BlockSchedule::Block last_of_first = s.at(3);
  EXPECT_EQ(last_of_first.point, 0u);
  EXPECT_EQ(last_of_first.begin, 768);
  EXPECT_EQ(last_of_first.end, 1000);
  EXPECT_EQ(s.at(4).point, 1u);
  EXPECT_EQ(s.at(4).begin, 0);
  EXPECT_EQ(s.at(4).end, 256);
  EXPECT_EQ(s.at(5).point, 2u);
  EXPECT_EQ(s.at(5).end, 1);
  EXPECT_THROW(s.at(6), std::out_of_range);
  EXPECT_THROW(s.at(-1), std::out_of_range);
  const std::int64_t none[] = {5, 0};
  EXPECT_THROW(BlockSchedule(none, 256), std::invalid_argument);
  EXPECT_THROW(BlockSchedule(trials, 0), std::invalid_argument);
}

}  // namespace
}  // namespace mpcal::experiments
