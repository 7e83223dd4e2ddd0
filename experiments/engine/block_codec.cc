// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/engine/block_codec.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "experiments/engine/block_batch.h"
#include "experiments/engine/internal/sketch_codec.h"

namespace mpcal::experiments {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the block encoding is little-endian");

// The format before kBlockFormatVersion, still read (shards and tests hold it).
constexpr std::uint32_t kBlockFormatVersion3 = 3;

template <typename T>
void Put(T value, std::string& out) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

// A count as a varint; a negative one (never the engine's) as 2^64 + n, which the
// reader refuses.
void PutCount(std::int64_t n, std::string& out) {
  PutVarint(static_cast<std::uint64_t>(n), out);
}

void PutMoments(const RunningMoments& m, std::string& out) {
  PutCount(m.count, out);
  Put(m.mean, out);
  Put(m.m2, out);
}

// Writes a state's fields in the order of its list (the layout of block_codec.h);
// without `moments`, all but the moments (a batch's).
class FieldWriter {
 public:
  // `states`: how many of an array of states the block has (its sensors).
  FieldWriter(std::string& out, std::uint32_t states, bool moments = true)
      : out_(out), states_(states), moments_(moments) {}

  void operator()(const char*, std::int64_t n) { PutCount(n, out_); }
  void operator()(const char*, const RunningMoments& m) {
    if (moments_) PutMoments(m, out_);
  }
  void operator()(const char*, const RunningMax& m) {
    PutCount(m.count, out_);
    Put(m.value, out_);
  }
  void operator()(const char*, const QuantileSketch& q) { AppendSketch(q, out_); }
  template <HasFieldList T>
  void operator()(const char*, const T& state) {
    T::VisitFields(*this, state);
  }
  template <class T, std::size_t N>
  void operator()(const char* name, const std::array<T, N>& fields) {
    std::size_t n = N;
    if constexpr (HasFieldList<T>) {
      PutVarint(states_, out_);
      n = states_;
    }
    for (std::size_t k = 0; k < n; ++k) (*this)(name, fields[k]);
  }
  template <HasFieldList T>
  void operator()(const char* name, const std::vector<T>& cells) {
    PutVarint(cells.size(), out_);
    for (const T& c : cells) (*this)(name, c);
  }

 private:
  std::string& out_;
  std::uint32_t states_;
  bool moments_;
};

// The bytes of a default (empty) T: the fewest any T takes.
template <HasFieldList T>
std::size_t FewestBytes() {
  static const std::size_t bytes = [] {
    std::string out;
    FieldWriter(out, 1)("", T{});
    return out.size();
  }();
  return bytes;
}

// Reads the encoding front to back; every read checks that the bytes are there.
// Integers are fixed-width (format 3, release 0.1) until UseVarints (format 4).
class Cursor {
 public:
  explicit Cursor(std::string_view bytes) : bytes_(bytes) {}

  void UseVarints() { varints_ = true; }
  template <typename T>
  T Get(const char* what) {
    if (bytes_.size() < sizeof(T)) Fail(std::string("it ends inside ") + what);
    T value;
    std::memcpy(&value, bytes_.data(), sizeof(T));
    bytes_.remove_prefix(sizeof(T));
    return value;
  }
  std::int64_t Count(const char* what) {
    if (!varints_) return FixedCount(what);
    const auto n = Unsigned<std::uint64_t>(what);
    if (n > static_cast<std::uint64_t>(kMaxCount)) {
      Fail(std::string(what) + " out of range");
    }
    return static_cast<std::int64_t>(n);
  }
  // An i64 count in any format (a record's trial).
  std::int64_t FixedCount(const char* what) {
    const auto n = Get<std::int64_t>(what);
    if (n < 0 || n > kMaxCount) Fail(std::string(what) + " out of range");
    return n;
  }
  // A length or a word of the array of states: a T, or a varint of at most T's max.
  template <typename T>
  T Unsigned(const char* what) {
    if (!varints_) return Get<T>(what);
    std::uint64_t n = 0;
    if (!TakeVarint(bytes_, n)) Fail(std::string("it ends inside ") + what);
    if (n > std::numeric_limits<T>::max()) Fail(std::string(what) + " out of range");
    return static_cast<T>(n);
  }
  double Finite(const char* what) {
    const auto x = Get<double>(what);
    if (!std::isfinite(x)) Fail(std::string(what) + " is not finite");
    return x;
  }
  RunningMoments Moments() {
    RunningMoments m;
    m.count = Count("a moment count");
    m.mean = Finite("a mean");
    m.m2 = Finite("a sum of squares");
    if (m.m2 < 0) Fail("a sum of squares is negative");
    return m;
  }
  RunningMax Max() {
    RunningMax m;
    m.count = Count("a maximum's count");
    m.value = Finite("a maximum");
    if (!RunningMax::Admits(m.count, m.value)) Fail("a maximum is not a magnitude's");
    return m;
  }
  QuantileSketch Sketch() {
    if (varints_) {
      try {
        return TakeSketch(bytes_);
      } catch (const std::invalid_argument& e) {
        Fail(e.what());
      }
    }
    const std::int64_t n = Count("a sketch's value count");
    if (static_cast<std::uint64_t>(n) > bytes_.size() / sizeof(double)) {
      Fail("it ends inside a sketch's values");
    }
    std::vector<double> values(static_cast<std::size_t>(n));
    for (double& v : values) v = Get<double>("a sketch's value");
    const std::int64_t zeros = Count("a sketch's zero count");
    const std::int64_t bins = Count("a sketch's bin count");
    constexpr std::size_t kBinBytes = sizeof(std::int32_t) + sizeof(std::int64_t);
    if (static_cast<std::uint64_t>(bins) > bytes_.size() / kBinBytes) {
      Fail("it ends inside a sketch's bins");
    }
    std::vector<QuantileSketch::Bin> parts(static_cast<std::size_t>(bins));
    for (QuantileSketch::Bin& b : parts) {
      b.index = Get<std::int32_t>("a sketch's bin");
      b.count = Count("a sketch's bin count");
    }
    try {
      return QuantileSketch::FromParts(std::move(values), zeros, std::move(parts));
    } catch (const std::invalid_argument& e) {
      Fail(e.what());
    }
  }
  std::size_t left() const { return bytes_.size(); }
  [[noreturn]] static void Fail(const std::string& what) {
    throw std::invalid_argument("a block result is invalid: " + what);
  }

 private:
  // Beyond any run (a point has < 2^32 trials), far from overflow in any sum.
  static constexpr std::int64_t kMaxCount = std::int64_t{1} << 53;
  std::string_view bytes_;
  bool varints_ = false;
};

// Reads a state's fields in the order of its list, each checked (Cursor); without
// `moments`, all but the moments (a batch's), which stay empty.
class FieldReader {
 public:
  explicit FieldReader(Cursor& in, bool moments = true) : in_(in), moments_(moments) {}

  void operator()(const char* name, std::int64_t& n) { n = in_.Count(name); }
  void operator()(const char*, RunningMoments& m) {
    if (moments_) m = in_.Moments();
  }
  void operator()(const char*, RunningMax& m) { m = in_.Max(); }
  void operator()(const char*, QuantileSketch& q) { q = in_.Sketch(); }
  template <HasFieldList T>
  void operator()(const char*, T& state) {
    T::VisitFields(*this, state);
  }
  template <class T, std::size_t N>
  void operator()(const char* name, std::array<T, N>& fields) {
    std::size_t n = N;
    if constexpr (HasFieldList<T>) {
      states_ = in_.Unsigned<std::uint32_t>(name);
      if (states_ < 1 || states_ > N) {
        Cursor::Fail("it has " + std::to_string(states_) + " " + name + ", not 1 or " +
                     std::to_string(N));
      }
      n = states_;
    }
    for (std::size_t k = 0; k < n; ++k) (*this)(name, fields[k]);
  }
  template <HasFieldList T>
  void operator()(const char* name, std::vector<T>& cells) {
    const auto n = in_.Unsigned<std::uint64_t>(name);
    // The fewest of format 4, below format 3's: a bound for both.
    if (n > in_.left() / FewestBytes<T>()) {
      Cursor::Fail(std::string("it ends inside ") + name);
    }
    cells.resize(static_cast<std::size_t>(n));
    for (T& c : cells) (*this)(name, c);
  }
  // How many of the array of states the bytes held (the block's sensors).
  std::uint32_t states() const { return states_; }

 private:
  Cursor& in_;
  bool moments_;
  std::uint32_t states_ = 0;
};

// Release 0.1's encoding, as that release read it (block_codec.h): the sensor word's
// bits say which parts follow. Frozen: a field added since is never read here.
namespace release_0_1 {

constexpr std::uint32_t kFrameRotationFlag = 0x100;
constexpr std::uint32_t kSketchFlag = 0x200;
constexpr std::uint32_t kNavigationFlag = 0x400;
constexpr std::uint32_t kFlags = kFrameRotationFlag | kSketchFlag | kNavigationFlag;

// Whether `word`, the first of an encoding, is a sensor word of release 0.1.
bool IsSensorWord(std::uint32_t word) {
  const std::uint32_t sensors = word & ~kFlags;
  return sensors == 1 || sensors == 2;
}

SensorAccumulator GetSensor(Cursor& in, bool frame_rotation, bool sketches) {
  SensorAccumulator a;
  for (std::size_t k = 0; k < a.error.size(); ++k) {
    a.error[k] = in.Moments();
    a.squared_error[k] = in.Moments();
  }
  for (std::int64_t& n : a.status_count) n = in.Count("a status count");
  for (std::int64_t& n : a.iteration_count) n = in.Count("an iteration count");
  if (frame_rotation) {
    for (std::size_t k = 0; k < a.frame_rotation_error.size(); ++k) {
      a.frame_rotation_error[k] = in.Moments();
      a.frame_rotation_squared_error[k] = in.Moments();
    }
  }
  if (!sketches) return a;
  for (QuantileSketch& q : a.abs_error) q = in.Sketch();
  if (frame_rotation) {
    for (QuantileSketch& q : a.frame_rotation_abs_error) q = in.Sketch();
  }
  for (std::int64_t& n : a.within_spec) n = in.Count("a within-spec count");
  a.all_within_spec = in.Count("a within-spec count");
  return a;
}

std::vector<MagnitudeStatistics> GetNavigation(Cursor& in) {
  const auto cells = in.Get<std::uint64_t>("the navigation cell count");
  // A cell takes at least 72 bytes (two moments, an empty sketch).
  if (cells > in.left() / 72) Cursor::Fail("it ends inside the navigation cells");
  std::vector<MagnitudeStatistics> out(cells);
  for (MagnitudeStatistics& c : out) {
    c.moments = in.Moments();
    c.squared = in.Moments();
    c.sketch = in.Sketch();
  }
  return out;
}

// The accumulator after the sensor word `word`; returns the block's sensors.
std::uint32_t GetAccumulator(std::uint32_t word, Cursor& in, StudyAccumulator& a) {
  const std::uint32_t sensors = word & ~kFlags;
  a.trials = in.Count("the trials");
  for (std::uint32_t s = 0; s < sensors; ++s) {
    a.sensors[s] =
        GetSensor(in, (word & kFrameRotationFlag) != 0, (word & kSketchFlag) != 0);
  }
  if ((word & kNavigationFlag) != 0) a.navigation = GetNavigation(in);
  return sensors;
}

}  // namespace release_0_1

TrialRecord GetRecord(Cursor& in, int sensors) {
  TrialRecord t;
  t.trial = in.FixedCount("a record's trial");
  t.sensor = in.Get<std::int32_t>("a record's sensor");
  const auto status = in.Get<std::int32_t>("a record's status");
  t.iterations = in.Get<std::int32_t>("a record's iterations");
  if (t.sensor < 0 || t.sensor >= sensors) Cursor::Fail("a record's sensor is unknown");
  if (status < 0 || status >= estimators::kNumStatuses) {
    Cursor::Fail("a record's status is unknown");
  }
  if (t.iterations < 0) Cursor::Fail("a record's iterations are negative");
  t.status = static_cast<estimators::Status>(status);
  for (int j = 0; j < estimators::kNumParams; ++j) t.xi[j] = in.Get<double>("a record");
  return t;
}

// The accumulator of any format; returns the block's sensors. Format 3 is format 4
// with fixed-width integers and sketches (block_codec.h).
std::uint32_t GetAccumulator(Cursor& in, StudyAccumulator& a) {
  const auto word = in.Get<std::uint32_t>("the format version");
  if (word == kBlockFormatVersion || word == kBlockFormatVersion3) {
    if (word == kBlockFormatVersion) in.UseVarints();
    FieldReader reader(in);
    StudyAccumulator::VisitFields(reader, a);
    return reader.states();
  }
  if (release_0_1::IsSensorWord(word)) return release_0_1::GetAccumulator(word, in, a);
  Cursor::Fail("its format " + std::to_string(word) + " is neither version " +
               std::to_string(kBlockFormatVersion) + " nor " +
               std::to_string(kBlockFormatVersion3) + " nor release 0.1's");
}

void PutRecords(const std::vector<TrialRecord>& records, std::string& out) {
  PutVarint(records.size(), out);
  for (const TrialRecord& t : records) {
    Put(t.trial, out);
    Put(static_cast<std::int32_t>(t.sensor), out);
    Put(static_cast<std::int32_t>(t.status), out);
    Put(static_cast<std::int32_t>(t.iterations), out);
    for (int j = 0; j < estimators::kNumParams; ++j) Put(t.xi[j], out);
  }
}

// The records that end every encoding: no more than the fits, exactly to the end.
void GetRecords(Cursor& in, std::uint32_t sensors, BlockResult& result) {
  const auto records = in.Unsigned<std::uint64_t>("the record count");
  const auto fits = static_cast<std::uint64_t>(result.accumulator.trials) * sensors;
  if (records > fits) Cursor::Fail("it has more records than fits");
  constexpr std::size_t kRecordBytes = 8 + 3 * 4 + 8 * estimators::kNumParams;
  if (in.left() != records * kRecordBytes) {
    Cursor::Fail("its length does not match its record count");
  }
  result.records.reserve(records);
  for (std::uint64_t k = 0; k < records; ++k) {
    result.records.push_back(GetRecord(in, static_cast<int>(sensors)));
  }
}

// A batch's blocks' moments (block_codec.h) into result.block_moments, those of the
// sensors it lacks empty, their counts summed into its accumulator's moments.
void GetBlockMoments(Cursor& in, std::uint32_t sensors, BlockResult& result) {
  const std::size_t per_block = MomentsPerBlock(result.accumulator.navigation.size());
  const std::size_t sensor_moments = sensors * MomentsPerSensor();
  const std::size_t cells_from = kMaxSensors * MomentsPerSensor();
  const std::size_t written = per_block - (cells_from - sensor_moments);
  constexpr std::size_t kFewestMomentBytes = 1 + 2 * sizeof(double);
  if (static_cast<std::uint64_t>(result.blocks) >
      in.left() / (written * kFewestMomentBytes)) {
    Cursor::Fail("it ends inside its blocks' moments");
  }
  result.block_moments.resize(per_block * static_cast<std::size_t>(result.blocks));
  for (std::size_t at = 0; at < result.block_moments.size(); at += per_block) {
    RunningMoments* block = &result.block_moments[at];
    for (std::size_t k = 0; k < sensor_moments; ++k) block[k] = in.Moments();
    for (std::size_t k = cells_from; k < per_block; ++k) block[k] = in.Moments();
    try {
      AddMomentCounts({block, per_block}, QuantileSketch::kMaxCount, result.accumulator);
    } catch (const std::invalid_argument& e) {
      Cursor::Fail(e.what());
    }
  }
}

}  // namespace

void AppendBlockResult(const BlockResult& result, int sensors, std::string& out) {
  if (sensors < 1 || sensors > kMaxSensors) {
    throw std::invalid_argument(
        "AppendBlockResult: sensors = " + std::to_string(sensors) + " (must be 1 or 2)");
  }
  Put(kBlockFormatVersion, out);
  FieldWriter writer(out, static_cast<std::uint32_t>(sensors));
  StudyAccumulator::VisitFields(writer, result.accumulator);
  PutRecords(result.records, out);
}

BlockResult DecodeBlockResult(std::string_view bytes) {
  Cursor in(bytes);
  BlockResult result;
  const std::uint32_t sensors = GetAccumulator(in, result.accumulator);
  if (const auto why = AccumulatorInconsistency(result.accumulator)) Cursor::Fail(*why);
  GetRecords(in, sensors, result);
  return result;
}

void AppendBatchResult(const BlockResult& batch, int sensors, std::string& out) {
  const std::size_t per_block = MomentsPerBlock(batch.accumulator.navigation.size());
  if (sensors < 1 || sensors > kMaxSensors || batch.blocks < 1 ||
      batch.block_moments.size() != per_block * static_cast<std::size_t>(batch.blocks)) {
    throw std::invalid_argument("AppendBatchResult: not a batch of " +
                                std::to_string(sensors) + " sensors");
  }
  Put(kBatchFormat, out);
  PutCount(batch.blocks, out);
  FieldWriter writer(out, static_cast<std::uint32_t>(sensors), /*moments=*/false);
  StudyAccumulator::VisitFields(writer, batch.accumulator);
  const std::size_t sensor_moments =
      static_cast<std::size_t>(sensors) * MomentsPerSensor();
  const std::size_t cells_from = kMaxSensors * MomentsPerSensor();
  for (std::size_t at = 0; at < batch.block_moments.size(); at += per_block) {
    for (std::size_t k = 0; k < per_block; ++k) {
      if (k < sensor_moments || k >= cells_from)
        PutMoments(batch.block_moments[at + k], out);
    }
  }
  PutRecords(batch.records, out);
}

BlockResult DecodeBatchResult(std::string_view bytes) {
  Cursor in(bytes);
  const auto word = in.Get<std::uint32_t>("the format version");
  if (word != kBatchFormat) {
    Cursor::Fail("its format " + std::to_string(word) + " is not a batch's");
  }
  in.UseVarints();
  BlockResult result;
  result.blocks = in.Count("the batch's blocks");
  if (result.blocks < 1) Cursor::Fail("a batch of no blocks");
  FieldReader reader(in, /*moments=*/false);
  StudyAccumulator::VisitFields(reader, result.accumulator);
  const std::uint32_t sensors = reader.states();
  GetBlockMoments(in, sensors, result);
  if (const auto why = AccumulatorInconsistency(result.accumulator)) Cursor::Fail(*why);
  GetRecords(in, sensors, result);
  return result;
}

}  // namespace mpcal::experiments
