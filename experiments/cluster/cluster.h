// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `mpcal run` as an MPI job (mpirun -n R mpcal run STUDY): rank 0 runs the study as
// one process would, its engine handing blocks to the other ranks' threads as they
// ask (engine/block_engine.h, RemoteWorkers) and merging their results in block
// order, so every output is the bytes of one process; the other ranks only compute
// the blocks rank 0 hands them. Rank 0 alone writes files and prints.
//
// The protocol (point to point, MPI_COMM_WORLD; every message to rank 0 carries its
// kind, the sender's thread and a block index):
//   a rank's main thread:  join (its threads) | setup failed (exit status, message)
//   a rank's thread:       ask | result (of the batch, block_codec.h) | abandoned |
//                          error (the block, message) | leave
//   rank 0 to a thread:    a batch [first, end) of a point's blocks, or none (no
//                          more: every block is claimed, or the run stops); an ask
//                          waits for an answer while more than the engine's bound of
//                          results wait to be merged
//   rank 0 to a rank:      exit (the job's exit status), once its threads are done
// A thread asks for its next batch before computing the current one, so the answer
// travels while it computes. A batch (engine/block_batch.h) is one message for up to
// RunStudyOptions' BatchBlocksFor blocks, fewer as the blocks run out: rank 0 merges
// its exact parts once and its moments block by block, the bits of one process.
//
// Built without MPI (MPCAL_WITH_MPI off) JoinMpiJob refuses to run as one of several
// ranks instead of running R copies of the study into one folder.

#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>

#include "estimators/base/config_error.h"
#include "experiments/engine/monte_carlo.h"

namespace mpcal::experiments {

// A failure another rank reported: its exit status and its message ("rank 3: ...").
struct RankFailure : std::runtime_error {
  RankFailure(int status, const std::string& message)
      : std::runtime_error(message), exit_status(status) {}
  int exit_status;
};

// A stop request (a signal) that came while rank 0 waited for other ranks to join:
// no block ran and nothing was written. Its message names the ranks.
struct StoppedBeforeJoin : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class MpiJob {
 public:
  virtual ~MpiJob() = default;  // MPI_Finalize
  virtual int rank() const = 0;
  virtual int size() const = 0;

  // Rank 0: the other ranks' threads, for the engine (RunStudyOptions::remote), once
  // every rank has joined. Throws RankFailure when a rank reports one (its Serve too),
  // and StoppedBeforeJoin when `stop` is set before every rank has joined (a rank
  // that dies first never does: the launcher then stops the others).
  virtual RemoteWorkers<BlockResult>& Workers(const std::atomic<bool>* stop) = 0;
  // Rank 0, last: answers what the other ranks still ask, tells every rank the
  // job's exit status and returns it. The status is `status`, or a rank's failure's
  // when rank 0's run ended without one of its own.
  virtual int Finish(int status) = 0;

  // Other ranks: computes the blocks rank 0 hands out on `threads` threads until it
  // has no more (or `stop` is set), then waits for rank 0's exit status and returns it.
  virtual int Serve(std::span<const PlanPoint> plan, const BlockSchedule& schedule,
                    int threads, const std::atomic<bool>* stop) = 0;
  // Other ranks, instead of Serve: this rank could not set up (e.g. its study file
  // is unreadable); rank 0 ends the job with the message. Returns the job's status.
  virtual int Fail(int status, const std::string& message) = 0;
};

// Test hooks: deterministic faults of a worker rank, for the fault tests of
// tests/experiments/cluster/mpi_jobs_test.sh. Read once, when the job starts:
//   MPCAL_TEST_FAIL_BLOCK=R:B      on rank R, the first block of index B or more
//                                  that one of its threads starts throws
//   MPCAL_TEST_EXIT_BEFORE_JOIN=R  rank R exits with status 1 before its first
//                                  message to rank 0, as a rank that crashes
// A rank is 1 or more (rank 0 computes its blocks as one process does).
struct TestFaults {
  int fail_rank = -1;  // -1: no block fails
  std::int64_t fail_from_block = 0;
  int exit_rank = -1;  // -1: no rank exits
};
// Throws ConfigError naming the variable and its value when one is malformed.
TestFaults TestFaultsFromEnvironment();

// The number of ranks the launcher started, from its environment (Open MPI's
// OMPI_COMM_WORLD_SIZE, PMI_SIZE of MPICH and Intel MPI); 1 when none.
int LaunchedRanks();

// The job this process is a rank of, or nullptr when it runs alone (not launched
// by an MPI launcher, or as one rank). Initialises MPI (MPI_THREAD_MULTIPLE).
// Throws ConfigError when launched as several ranks by a binary built without MPI,
// or when the MPI library lacks thread support.
std::unique_ptr<MpiJob> JoinMpiJob();

}  // namespace mpcal::experiments
