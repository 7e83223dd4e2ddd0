// SPDX-License-Identifier: BSD-3-Clause
// JoinMpiJob of a build with MPI: the protocol of cluster.h.
#include <mpi.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>
#include <utility>

#include "estimators/base/config_error.h"
#include "experiments/cluster/cluster.h"
#include "experiments/engine/block_batch.h"
#include "experiments/engine/block_codec.h"

namespace mpcal::experiments {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kToRoot = 1;
constexpr int kExitTag = 2;
constexpr int kReplyTag = 100;  // + the asking thread
// How long rank 0 waits, once the run stops, for the blocks still out at other
// ranks (each takes ~0.1 s at most; a rank that was killed never answers).
constexpr auto kGrace = std::chrono::seconds(5);

enum class Kind : std::uint8_t {
  kJoin,
  kSetupFailed,
  kAsk,
  kResult,
  kAbandoned,
  kError,
  kLeave
};

struct Message {
  Kind kind = Kind::kAsk;
  std::int32_t thread = 0;
  std::int64_t block = -1;
  std::string_view payload;  // into the bytes sent or received: not copied
};

template <typename T>
void Put(T value, std::string& out) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}
template <typename T>
T Take(std::string_view& in) {
  T value{};
  if (in.size() < sizeof(T)) throw std::invalid_argument("a short message");
  std::memcpy(&value, in.data(), sizeof(T));
  in.remove_prefix(sizeof(T));
  return value;
}

std::string Encode(const Message& m) {
  std::string out;
  out.reserve(1 + sizeof m.thread + sizeof m.block + m.payload.size());
  Put(static_cast<std::uint8_t>(m.kind), out);
  Put(m.thread, out);
  Put(m.block, out);
  out += m.payload;
  return out;
}
Message Decode(std::string_view in) {
  Message m;
  m.kind = static_cast<Kind>(Take<std::uint8_t>(in));
  m.thread = Take<std::int32_t>(in);
  m.block = Take<std::int64_t>(in);
  m.payload = in;
  return m;
}

// The MPI calls of every thread, under one mutex and non-blocking, completed by
// polling with the mutex released in between: no thread holds the library while it
// waits, and a thread waiting for an answer costs no core (Open MPI's blocking calls
// spin).
class Mpi {
 public:
  void Send(int dest, int tag, const std::string& bytes) {
    MPI_Request request;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      MPI_Isend(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, dest, tag,
                MPI_COMM_WORLD, &request);
    }
    Complete(request);
  }
  std::string Receive(int source, int tag) {
    for (Backoff wait;; wait.Sleep()) {
      int source_found = 0;
      if (std::string bytes; TryReceive(source, tag, &source_found, &bytes)) return bytes;
    }
  }
  // A message with `tag` from `source` (MPI_ANY_SOURCE: any), if one has arrived.
  bool TryReceive(int source, int tag, int* from, std::string* bytes) {
    const std::lock_guard<std::mutex> lock(mutex_);
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &status);
    if (!flag) return false;
    int count = 0;
    MPI_Get_count(&status, MPI_BYTE, &count);
    bytes->resize(static_cast<std::size_t>(count));
    MPI_Recv(bytes->data(), count, MPI_BYTE, status.MPI_SOURCE, tag, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    *from = status.MPI_SOURCE;
    return true;
  }

  // Sleeps of 10 us doubling up to 1 ms: quick answers stay quick, long waits idle.
  struct Backoff {
    std::chrono::microseconds next{10};
    void Sleep() {
      std::this_thread::sleep_for(next);
      next = std::min(next * 2, std::chrono::microseconds(1000));
    }
    void Reset() { next = std::chrono::microseconds(10); }
  };

 private:
  void Complete(MPI_Request& request) {
    for (Backoff wait;; wait.Sleep()) {
      int done = 0;
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        MPI_Test(&request, &done, MPI_STATUS_IGNORE);
      }
      if (done) return;
    }
  }
  std::mutex mutex_;
};

using Batch = BlockPort<BlockResult>::Batch;

std::string BatchAnswer(const Batch& batch) {
  std::string out;
  Put(batch.first, out);
  Put(batch.end, out);
  return out;
}

// Rank 0's side: what every other rank's threads asked and hold.
class Root final : public RemoteWorkers<BlockResult> {
 public:
  Root(Mpi& mpi, int size) : mpi_(mpi), size_(size) {}

  // Until every rank has joined or failed, or `stop` is set; throws the first
  // failure, or StoppedBeforeJoin.
  void AwaitRanks(const std::atomic<bool>* stop) {
    const auto stopped = [&] { return stop != nullptr && stop->load(); };
    // An early ask waits (kNoRoom) until the run starts.
    Loop(
        [] {
          return Batch{BlockPort<BlockResult>::kNoRoom, BlockPort<BlockResult>::kNoRoom};
        },
        nullptr, [&] { return AllHeard() || stopped(); }, /*grace=*/false);
    if (failure_) throw *failure_;
    if (!AllHeard()) throw StoppedBeforeJoin(Unheard());
  }
  int threads() const override { return threads_total_; }
  bool interrupted() const override { return interrupted_; }
  void Serve(BlockPort<BlockResult>& port) override {
    Loop([&] { return port.ClaimBatch(); }, &port, [&] { return AllDone(); }, true);
    if (failure_) throw *failure_;
  }
  // Answers none to every ask until all are done, then sends every rank `status`.
  void Finish(int status) {
    if (!stop_seen_) stop_seen_ = Clock::now();
    Loop([] { return Batch{}; }, nullptr, [&] { return AllDone(); }, true);
    std::string bytes;
    Put(static_cast<std::int32_t>(status), bytes);
    for (int r = 1; r < size_; ++r) mpi_.Send(r, kExitTag, bytes);
  }

 private:
  struct Thread {
    bool asking = false;
    bool closed = false;
    std::map<std::int64_t, std::int64_t> out;  // batches handed to it: first -> end
  };
  using Key = std::pair<int, int>;  // rank, thread

  // "rank 2 (of 3) had not joined the job": the ranks not heard from.
  std::string Unheard() const {
    std::string ranks;
    int count = 0;
    for (int r = 1; r < size_; ++r) {
      if (heard_.contains(r)) continue;
      ranks += (ranks.empty() ? "" : ", ") + std::to_string(r);
      ++count;
    }
    return (count == 1 ? "rank " : "ranks ") + ranks + " (of " + std::to_string(size_) +
           ") had not joined the job";
  }

  bool AllHeard() const { return static_cast<int>(heard_.size()) == size_ - 1; }

  bool AllDone() const {
    if (!AllHeard()) return false;
    for (const auto& [key, t] : threads_) {
      if (!t.closed || !t.out.empty()) return false;
    }
    return static_cast<int>(threads_.size()) == threads_total_;
  }

  // Answers asks by `claim` and handles messages until `done`; with `grace`, gives
  // up kGrace after the run began to stop (a rank that was killed never answers).
  void Loop(const std::function<Batch()>& claim, BlockPort<BlockResult>* port,
            const std::function<bool()>& done, bool grace) {
    for (Mpi::Backoff wait; !done();) {
      Answer(claim);
      int from = 0;
      std::string bytes;
      if (mpi_.TryReceive(MPI_ANY_SOURCE, kToRoot, &from, &bytes)) {
        Handle(from, Decode(bytes), port);
        wait.Reset();
        continue;
      }
      if (grace) {
        const bool stopping = failure_ || port == nullptr || port->Stopping();
        if (stopping && !stop_seen_) stop_seen_ = Clock::now();
        if (stop_seen_ && Clock::now() - *stop_seen_ > kGrace) return;
      }
      if (port != nullptr) {
        port->Wait(wait.next);
        wait.next = std::min(wait.next * 2, std::chrono::microseconds(1000));
      } else {
        wait.Sleep();
      }
    }
  }

  // The asks that wait, answered in order while there is room.
  void Answer(const std::function<Batch()>& claim) {
    while (!asks_.empty()) {
      const Batch batch = failure_ ? Batch{} : claim();
      if (batch.first == BlockPort<BlockResult>::kNoRoom) return;
      const Key key = asks_.front();
      asks_.pop_front();
      Thread& t = threads_[key];
      t.asking = false;
      if (batch.first >= 0) {
        t.out.emplace(batch.first, batch.end);
      } else {
        t.closed = true;
      }
      mpi_.Send(key.first, kReplyTag + key.second, BatchAnswer(batch));
    }
  }

  // A batch's result from a thread: handed to the engine when it is the batch the
  // thread was given, whole.
  void Deliver(Thread& t, const Message& m, BlockPort<BlockResult>* port,
               const std::function<void(const std::string&)>& fail) {
    const auto given = t.out.find(m.block);
    const std::int64_t end = given == t.out.end() ? -1 : given->second;
    if (given != t.out.end()) t.out.erase(given);
    if (port == nullptr) return;  // the run is over: dropped
    try {
      BlockResult batch = DecodeBatchResult(m.payload);
      if (m.block + batch.blocks != end) {
        throw std::invalid_argument("it is not the batch handed out");
      }
      port->Deliver(m.block, end, std::move(batch));
    } catch (const std::exception& e) {
      fail(std::string("its result of block ") + std::to_string(m.block) +
           " is damaged: " + e.what());
    }
  }

  void Handle(int from, const Message& m, BlockPort<BlockResult>* port) {
    const Key key{from, m.thread};
    const auto fail = [&](int status, const std::string& what) {
      const RankFailure failure(status, "rank " + std::to_string(from) + ": " + what);
      if (!failure_) failure_ = failure;
      if (port != nullptr) port->Fail(std::make_exception_ptr(failure));
    };
    switch (m.kind) {
      case Kind::kJoin:
        threads_total_ += m.thread;
        heard_.insert(from);
        return;
      case Kind::kSetupFailed: {
        std::string_view payload = m.payload;
        const auto status = Take<std::int32_t>(payload);
        heard_.insert(from);
        fail(status, std::string(payload));
        return;
      }
      case Kind::kAsk:
        threads_[key].asking = true;
        asks_.push_back(key);
        return;
      case Kind::kResult:
        Deliver(threads_[key], m, port, [&](const std::string& what) { fail(1, what); });
        return;
      case Kind::kAbandoned:
        threads_[key].out.erase(m.block);
        interrupted_ = true;
        if (port != nullptr) port->Abandon(m.block);
        return;
      case Kind::kError: {
        Thread& t = threads_[key];
        t.out.clear();
        t.closed = !t.asking;  // an ask that waits is answered none
        fail(1,
             "block " + std::to_string(m.block) + " failed: " + std::string(m.payload));
        return;
      }
      case Kind::kLeave:
        threads_[key].closed = true;
        return;
    }
    fail(1, "an unknown message");
  }

  Mpi& mpi_;
  int size_;
  std::set<int> heard_;  // the ranks that joined or failed
  int threads_total_ = 0;
  std::map<Key, Thread> threads_;
  std::deque<Key> asks_;
  std::optional<RankFailure> failure_;
  std::optional<Clock::time_point> stop_seen_;
  bool interrupted_ = false;
};

// MPCAL_TEST_FAIL_BLOCK on this rank (TestFaults): the first block of index `from`
// or more that one of the rank's threads starts throws; every other block runs.
class InjectedFault {
 public:
  explicit InjectedFault(std::optional<std::int64_t> from) : from_(from) {}
  void Check(std::int64_t block) {
    if (!from_ || block < *from_ || fired_.exchange(true)) return;
    throw std::runtime_error("a fault injected for a test (MPCAL_TEST_FAIL_BLOCK)");
  }

 private:
  std::optional<std::int64_t> from_;
  std::atomic<bool> fired_{false};
};

// What the threads of a rank other than 0 share.
struct RankContext {
  Mpi& mpi;
  std::span<const PlanPoint> plan;
  const BlockSchedule& schedule;
  const std::atomic<bool>* stop;
  InjectedFault& fault;
};

// The blocks [first, end) of one point, computed in order into one batch
// (engine/block_batch.h), encoded. Throws what a block throws; `failed` is then the
// block.
std::string ComputeBatch(const RankContext& rank, std::int64_t first, std::int64_t end,
                         std::int64_t& failed) {
  const BlockResult batch =
      RunBatch(rank.plan, rank.schedule, first, end, rank.stop, [&](std::int64_t block) {
        failed = block;
        rank.fault.Check(block);
      });
  const PlanPoint& point = rank.plan[rank.schedule.at(first).point];
  std::string bytes;
  AppendBatchResult(batch, static_cast<int>(point.sensors.size()), bytes);
  return bytes;
}

// One thread of another rank: asks for a batch, asks for the next while computing
// it, sends it; until rank 0 answers none or the rank stops.
void ServeThread(const RankContext& rank, int thread) {
  Mpi& mpi = rank.mpi;
  const std::atomic<bool>* stop = rank.stop;
  const auto send = [&](Kind kind, std::int64_t block, std::string payload = {}) {
    mpi.Send(0, kToRoot, Encode({kind, thread, block, payload}));
  };
  const auto answer = [&] {
    const std::string received = mpi.Receive(0, kReplyTag + thread);
    std::string_view bytes = received;
    const auto first = Take<std::int64_t>(bytes);
    return Batch{first, Take<std::int64_t>(bytes)};
  };
  send(Kind::kAsk, -1);
  for (Batch batch = answer(); batch.first >= 0; batch = answer()) {
    if (stop != nullptr && stop->load()) {
      send(Kind::kAbandoned, batch.first);
      send(Kind::kLeave, -1);
      return;
    }
    send(Kind::kAsk, -1);
    std::int64_t block = batch.first;
    try {
      send(Kind::kResult, batch.first, ComputeBatch(rank, batch.first, batch.end, block));
    } catch (const BlockAbandoned&) {
      send(Kind::kAbandoned, batch.first);
    } catch (const std::exception& e) {
      send(Kind::kError, block, e.what());
      answer();  // rank 0 answers none (or a batch it no longer expects)
      return;
    }
  }
}

class Job final : public MpiJob {
 public:
  Job(int rank, int size, const TestFaults& faults)
      : rank_(rank), size_(size), faults_(faults), root_(mpi_, size) {}
  ~Job() override { MPI_Finalize(); }
  int rank() const override { return rank_; }
  int size() const override { return size_; }

  RemoteWorkers<BlockResult>& Workers(const std::atomic<bool>* stop) override {
    root_.AwaitRanks(stop);
    return root_;
  }
  int Finish(int status) override {
    root_.Finish(status);
    return status;
  }
  int Serve(std::span<const PlanPoint> plan, const BlockSchedule& schedule, int threads,
            const std::atomic<bool>* stop) override {
    if (faults_.exit_rank == rank_) std::_Exit(1);
    mpi_.Send(0, kToRoot, Encode({Kind::kJoin, threads, -1, {}}));
    InjectedFault fault(faults_.fail_rank == rank_
                            ? std::optional(faults_.fail_from_block)
                            : std::nullopt);
    const RankContext context{mpi_, plan, schedule, stop, fault};
    std::vector<std::thread> workers;
    for (int t = 0; t < threads; ++t) {
      workers.emplace_back([&, t] { ServeThread(context, t); });
    }
    for (std::thread& w : workers) w.join();
    return ExitStatus();
  }
  int Fail(int status, const std::string& message) override {
    std::string payload;
    Put(static_cast<std::int32_t>(status), payload);
    mpi_.Send(0, kToRoot, Encode({Kind::kSetupFailed, 0, -1, payload + message}));
    return ExitStatus();
  }

 private:
  int ExitStatus() {
    const std::string received = mpi_.Receive(0, kExitTag);
    std::string_view bytes = received;
    return Take<std::int32_t>(bytes);
  }

  int rank_, size_;
  TestFaults faults_;
  Mpi mpi_;
  Root root_;
};

}  // namespace

std::unique_ptr<MpiJob> JoinMpiJob() {
  if (LaunchedRanks() <= 1) return nullptr;
  const TestFaults faults = TestFaultsFromEnvironment();
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_MULTIPLE, &provided);
  if (provided < MPI_THREAD_SERIALIZED) {
    MPI_Finalize();
    throw ConfigError(
        "the MPI library offers no thread support (MPI_THREAD_SERIALIZED or more), "
        "which mpcal's ranks need");
  }
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return std::make_unique<Job>(rank, size, faults);
}

}  // namespace mpcal::experiments
