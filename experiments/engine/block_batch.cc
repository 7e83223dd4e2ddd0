// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/engine/block_batch.h"

#include <array>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "experiments/engine/state_fields.h"

namespace mpcal::experiments {
namespace {

template <class T>
struct IsSequence : std::false_type {};
template <class T, std::size_t N>
struct IsSequence<std::array<T, N>> : std::true_type {};
template <class T>
struct IsSequence<std::vector<T>> : std::true_type {};

// Calls f(m) on every moment (RunningMoments) of a state, in the order of its field
// list: every sensor, every cell. Counts, sketches and maxima are not walked.
template <class F>
class MomentsWalker {
 public:
  explicit MomentsWalker(F& f) : f_(f) {}
  template <class T>
  void operator()(const char* name, T& field) {
    using U = std::remove_const_t<T>;
    if constexpr (std::is_same_v<U, RunningMoments>) {
      f_(field);
    } else if constexpr (HasFieldList<U>) {
      U::VisitFields(*this, field);
    } else if constexpr (IsSequence<U>::value) {
      for (auto& element : field) (*this)(name, element);
    }
  }

 private:
  F& f_;
};

template <class State, class F>
void ForEachMoments(State& state, F f) {
  MomentsWalker<F> walker(f);
  std::remove_const_t<State>::VisitFields(walker, state);
}

template <class State>
std::size_t CountMoments() {
  const State state;
  std::size_t n = 0;
  ForEachMoments(state, [&](const RunningMoments&) { ++n; });
  return n;
}

// Merges the fields of `from` into `into` that merge exactly (block_batch.h): counts
// add, sketches and maxima merge, the moments are left; a list of cells as
// StudyAccumulator::Merge does (an empty list takes the other's).
struct MergeExactFields {
  template <class T>
  void operator()(const char* name, T& into, const T& from) {
    if constexpr (std::is_same_v<T, RunningMoments>) {
      return;
    } else if constexpr (std::is_same_v<T, std::int64_t>) {
      into += from;
    } else if constexpr (HasFieldList<T>) {
      T::VisitFields(*this, into, from);
    } else if constexpr (IsSequence<T>::value) {
      MergeElements(name, into, from);
    } else {
      into.Merge(from);  // QuantileSketch, RunningMax
    }
  }

 private:
  template <class T, std::size_t N>
  void MergeElements(const char* name, std::array<T, N>& into,
                     const std::array<T, N>& from) {
    for (std::size_t k = 0; k < N; ++k) (*this)(name, into[k], from[k]);
  }
  template <class T>
  void MergeElements(const char* name, std::vector<T>& into, const std::vector<T>& from) {
    if (into.empty()) into.resize(from.size());
    if (!from.empty() && from.size() != into.size()) {
      throw std::invalid_argument(std::string("a batch's ") + name + " differ in length");
    }
    for (std::size_t k = 0; k < from.size(); ++k) (*this)(name, into[k], from[k]);
  }
};

void MergeExact(StudyAccumulator& into, const StudyAccumulator& from) {
  MergeExactFields merge;
  StudyAccumulator::VisitFields(merge, into, from);
}

}  // namespace

std::size_t MomentsPerSensor() {
  static const std::size_t n = CountMoments<SensorAccumulator>();
  return n;
}

std::size_t MomentsPerCell() {
  static const std::size_t n = CountMoments<MagnitudeStatistics>();
  return n;
}

std::size_t MomentsPerBlock(std::size_t cells) {
  return kMaxSensors * MomentsPerSensor() + cells * MomentsPerCell();
}

void BatchBuilder::Add(BlockResult block) {
  if (!block.block_moments.empty()) {
    throw std::invalid_argument("BatchBuilder::Add: a batch is not a block");
  }
  StudyAccumulator& a = batch_.accumulator;
  if (!empty() && block.accumulator.navigation.size() != a.navigation.size()) {
    throw std::invalid_argument("BatchBuilder::Add: the blocks' navigation cells differ");
  }
  const std::size_t first = batch_.block_moments.size();
  ForEachMoments(std::as_const(block.accumulator),
                 [&](const RunningMoments& m) { batch_.block_moments.push_back(m); });
  MergeExact(a, block.accumulator);
  AddMomentCounts(std::span(batch_.block_moments).subspan(first),
                  QuantileSketch::kMaxCount, a);
  batch_.records.insert(batch_.records.end(), block.records.begin(), block.records.end());
  ++batch_.blocks;
}

BlockResult RunBatch(std::span<const PlanPoint> plan, const BlockSchedule& schedule,
                     std::int64_t first, std::int64_t end, const std::atomic<bool>* stop,
                     const std::function<void(std::int64_t)>& before_block) {
  BatchBuilder batch;
  for (std::int64_t block = first; block < end; ++block) {
    if (before_block) before_block(block);
    const BlockSchedule::Block b = schedule.at(block);
    batch.Add(RunBlock(plan[b.point], b.begin, b.end, stop));
  }
  return std::move(batch).Take();
}

void AddMomentCounts(std::span<const RunningMoments> block, std::int64_t most,
                     StudyAccumulator& batch) {
  if (block.size() != MomentsPerBlock(batch.navigation.size())) {
    throw std::invalid_argument("a block's moments do not fit its navigation cells");
  }
  std::size_t k = 0;
  ForEachMoments(batch, [&](RunningMoments& m) {
    const std::int64_t n = block[k++].count;
    if (n < 0 || n > most - m.count) {
      throw std::invalid_argument("a moment count out of range");
    }
    m.count += n;
  });
}

void MergeBlockResult(StudyAccumulator& into, const BlockResult& result) {
  if (result.block_moments.empty()) {
    into.Merge(result.accumulator);
    return;
  }
  const std::size_t cells = result.accumulator.navigation.size();
  const std::size_t per_block = MomentsPerBlock(cells);
  if (result.blocks < 1 || result.block_moments.size() !=
                               per_block * static_cast<std::size_t>(result.blocks)) {
    throw std::invalid_argument("MergeBlockResult: a batch of " +
                                std::to_string(result.blocks) + " blocks has " +
                                std::to_string(result.block_moments.size()) + " moments");
  }
  MergeExact(into, result.accumulator);
  if (into.navigation.size() != cells) {
    throw std::invalid_argument("MergeBlockResult: navigation cells differ");
  }
  // Block after block, every moment by Chan's merge: one process's operations.
  const RunningMoments* next = result.block_moments.data();
  for (std::int64_t b = 0; b < result.blocks; ++b) {
    ForEachMoments(into, [&](RunningMoments& m) { m.Merge(*next++); });
  }
}

}  // namespace mpcal::experiments
