#include "experiments/engine/block_codec.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <utility>
#include <vector>

namespace mpcal::experiments {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the block encoding is little-endian");

template <typename T>
void Put(T value, std::string& out) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

void PutMoments(const RunningMoments& m, std::string& out) {
  Put(m.count, out);
  Put(m.mean, out);
  Put(m.m2, out);
}

void PutSketch(const QuantileSketch& q, std::string& out) {
  Put(static_cast<std::int64_t>(q.exact_values().size()), out);
  for (const double v : q.exact_values()) Put(v, out);
  Put(q.zero_count(), out);
  Put(static_cast<std::int64_t>(q.bins().size()), out);
  for (const QuantileSketch::Bin& b : q.bins()) {
    Put(b.index, out);
    Put(b.count, out);
  }
}

// Reads the encoding front to back; every read checks that the bytes are there.
class Cursor {
 public:
  explicit Cursor(std::string_view bytes) : bytes_(bytes) {}

  template <typename T>
  T Get(const char* what) {
    if (bytes_.size() < sizeof(T)) Fail(std::string("it ends inside ") + what);
    T value;
    std::memcpy(&value, bytes_.data(), sizeof(T));
    bytes_.remove_prefix(sizeof(T));
    return value;
  }
  std::int64_t Count(const char* what) {
    const auto n = Get<std::int64_t>(what);
    if (n < 0 || n > kMaxCount) Fail(std::string(what) + " out of range");
    return n;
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
  QuantileSketch Sketch() {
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
};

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

TrialRecord GetRecord(Cursor& in, int sensors) {
  TrialRecord t;
  t.trial = in.Count("a record's trial");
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

}  // namespace

void AppendBlockResult(const BlockResult& result, int sensors, std::string& out) {
  bool frame_rotation = false;
  for (int s = 0; s < sensors; ++s) {
    frame_rotation |=
        result.accumulator.sensors[static_cast<std::size_t>(s)].has_frame_rotation();
  }
  const bool navigation = !result.accumulator.navigation.empty();
  Put(static_cast<std::uint32_t>(sensors) | (frame_rotation ? kFrameRotationFlag : 0u) |
          kSketchFlag | (navigation ? kNavigationFlag : 0u),
      out);
  Put(result.accumulator.trials, out);
  for (int s = 0; s < sensors; ++s) {
    const SensorAccumulator& a = result.accumulator.sensors[static_cast<std::size_t>(s)];
    for (std::size_t k = 0; k < a.error.size(); ++k) {
      PutMoments(a.error[k], out);
      PutMoments(a.squared_error[k], out);
    }
    for (const std::int64_t n : a.status_count) Put(n, out);
    for (const std::int64_t n : a.iteration_count) Put(n, out);
    if (frame_rotation) {
      for (std::size_t k = 0; k < a.frame_rotation_error.size(); ++k) {
        PutMoments(a.frame_rotation_error[k], out);
        PutMoments(a.frame_rotation_squared_error[k], out);
      }
    }
    for (const QuantileSketch& q : a.abs_error) PutSketch(q, out);
    if (frame_rotation) {
      for (const QuantileSketch& q : a.frame_rotation_abs_error) PutSketch(q, out);
    }
    for (const std::int64_t n : a.within_spec) Put(n, out);
    Put(a.all_within_spec, out);
  }
  if (navigation) {
    Put(static_cast<std::uint64_t>(result.accumulator.navigation.size()), out);
    for (const MagnitudeStatistics& c : result.accumulator.navigation) {
      PutMoments(c.moments, out);
      PutMoments(c.squared, out);
      PutSketch(c.sketch, out);
    }
  }
  Put(static_cast<std::uint64_t>(result.records.size()), out);
  for (const TrialRecord& t : result.records) {
    Put(t.trial, out);
    Put(static_cast<std::int32_t>(t.sensor), out);
    Put(static_cast<std::int32_t>(t.status), out);
    Put(static_cast<std::int32_t>(t.iterations), out);
    for (int j = 0; j < estimators::kNumParams; ++j) Put(t.xi[j], out);
  }
}

BlockResult DecodeBlockResult(std::string_view bytes) {
  Cursor in(bytes);
  const auto word = in.Get<std::uint32_t>("the sensor count");
  const bool frame_rotation = (word & kFrameRotationFlag) != 0;
  const bool sketches = (word & kSketchFlag) != 0;
  const bool navigation = (word & kNavigationFlag) != 0;
  const std::uint32_t sensors =
      word & ~(kFrameRotationFlag | kSketchFlag | kNavigationFlag);
  if (sensors < 1 || sensors > static_cast<std::uint32_t>(kMaxSensors)) {
    Cursor::Fail("it has " + std::to_string(sensors) + " sensors, not 1 or 2");
  }
  BlockResult result;
  result.accumulator.trials = in.Count("the trials");
  for (std::uint32_t s = 0; s < sensors; ++s) {
    result.accumulator.sensors[s] = GetSensor(in, frame_rotation, sketches);
  }
  if (navigation) result.accumulator.navigation = GetNavigation(in);
  if (const auto why = AccumulatorInconsistency(result.accumulator)) Cursor::Fail(*why);
  const auto records = in.Get<std::uint64_t>("the record count");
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
  return result;
}

}  // namespace mpcal::experiments
