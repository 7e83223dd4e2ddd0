// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Where a recorded log holds still: the static intervals of an accelerometer log (SPM,
// MSPM, MPM) and the constant-rate segments of a gyroscope log on a turntable (MMPM),
// by a moving-variance detector whose threshold is relative to the sensor's own noise
// in a stretch at the start known to be static [Tedaldi2014].
//
// Samples x_i (3 axes) at times t_i, i = 0 .. n-1, jittered: lengths of time come
// from t, and the window from the median period T = median(t_{i+1} - t_i). A centred
// window of w = 2h + 1 samples, h = round(window_s / (2 T)) >= 1, W_i = [i-h, i+h]
// (cut at the ends of the log, m_i samples):
//
//   v_a(i) = 1/(m_i - 1) sum_{j in W_i} (x_ja - xbar_a(i))^2             (V)
//   rho_a  = mean of v_a(i) over the i whose window lies in the init stretch (R)
//   r(i)   = max_a v_a(i) / rho_a                                        (M)
//
// the init stretch being the samples with t_i < t_0 + init_static_s. Sample i is
// static when it is in the init stretch (static by the caller's word) or r(i) <=
// multiplier. Each axis is measured against its own noise and the worst axis decides
// (the max of ratios): a sum of variances, or a max of variances, would be set by the
// noisiest axis, and motion seen mostly on a quieter one could hide under it. Under
// white noise v_a(i)/rho_a ~ chi^2_{w-1}/(w-1): mean 1, sd sqrt(2/(w-1)) (0.14 for
// w = 101), so multipliers of a few keep a dwell whole; the caller tries several and
// keeps the one its fit likes best [Tedaldi2014].
//
// An interval is a maximal run of static samples less a margin of h samples (half a
// window, so the means hold no motion) at each end that borders motion; the ends of
// the log are not motion. Its duration is t[end-1] - t[begin]; an interval shorter
// than min_interval_s is reported, rejected ("too short"). The first interval holds
// the init stretch.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace mpcal::experiments {

// Beyond this multiple of the init stretch's robust noise a window in it is motion.
inline constexpr double kInitialMotionRatio = 30.0;
// The fewest windows of rest that remain a noise reference.
inline constexpr std::size_t kMinInitialWindows = 3;

struct IntervalOptions {
  double window_s = 1.0;        // the moving-variance window, > 0 [s]
  double init_static_s = 30.0;  // the stretch at the start known static, > 0 [s]
  double min_interval_s = 1.0;  // the shortest interval used, >= 0 [s]
};

// What a turntable gyroscope's constant-rate segment is compared with.
struct RateOptions {
  // The table's rate, > 0, in the units of the readings (convert the readings with
  // their nominal scale first, or give the rate in counts).
  double table_rate = 0.0;
  double tolerance = 0.2;  // relative, in (0, 0.5): static and rotating do not overlap
};

enum class IntervalKind {
  kStatic,    // holding still: an accelerometer dwell, a gyroscope on a stopped table
  kRotation,  // a gyroscope on the table turning at its rate, either sense
};

struct LogInterval {
  IntervalKind kind = IntervalKind::kStatic;
  std::size_t begin = 0;                           // the first sample
  std::size_t end = 0;                             // one past the last
  double start_s = 0.0;                            // t[begin]
  double end_s = 0.0;                              // t[end - 1]
  std::size_t samples = 0;                         // end - begin
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  // per axis [units of the log]
  // Sample standard deviation (n - 1 in the denominator) per axis; 0 for one sample.
  Eigen::Vector3d std = Eigen::Vector3d::Zero();
  bool used = true;
  std::string reason;  // why it is not used; empty when used
};

// Samples [begin, end) as an interval (kind static, used): mean and sample standard
// deviation, two-pass. Throws std::invalid_argument unless begin < end <= size.
LogInterval IntervalOf(std::span<const double> t,
                       std::span<const Eigen::Vector3d> samples, std::size_t begin,
                       std::size_t end);

// The init stretch as asked and as used: cut at the first motion inside it.
struct InitialStretch {
  double requested_s = 0.0;  // init_static_s
  double static_s = 0.0;     // t[init_samples - 1] - t[0]: what the reference holds
  // Where the first motion inside the requested stretch was seen (the centre of its
  // window) [s], none when the whole stretch is static.
  std::optional<double> motion_at_s;
};

// Built once per sensor's series (the moving variance of every sample), then asked
// for intervals at any multiplier in O(n). The ratio (M) does not depend on the
// series' units (each axis is measured against its own rho), so a log in raw counts
// is detected once and its intervals read in SI by WithSamples.
class MovingVarianceDetector {
 public:
  // Copies t and samples. Throws std::invalid_argument for options out of range or
  // t and samples of different sizes, naming the field; ConfigError naming `source`
  // for a log the detector cannot use: it lasts less than init_static_s, the window
  // is less than 3 samples, the init stretch holds less than one window, or motion in
  // it leaves less than kMinInitialWindows windows of rest (naming --init-static-s).
  // An axis
  // without noise in the init stretch (a noise-free simulated log) is taken relative
  // to the rounding of its readings instead.
  MovingVarianceDetector(std::span<const double> t,
                         std::span<const Eigen::Vector3d> samples,
                         const IntervalOptions& options, std::string source);

  // The static intervals at `multiplier` (> 0, finite; else std::invalid_argument),
  // in time order, every one of kind static; used, or rejected as too short.
  std::vector<LogInterval> StaticIntervals(double multiplier) const;

  // The constant-rate segments of a turntable gyroscope log: the static intervals at
  // `multiplier`, each classified by omega = |mean - b0|, b0 the mean of the init
  // stretch (a first bias estimate), Omega the table rate, tol the tolerance:
  //   |omega - Omega| <= tol Omega   kind rotation (either sense)
  //   omega <= tol Omega             kind static (for the bias, or to ignore)
  //   otherwise                      rejected: neither at rest nor at the table's rate
  // A too-short one keeps its reason from StaticIntervals; its kind is rotation when
  // at the table's rate, else static.
  std::vector<LogInterval> RateSegments(double multiplier, const RateOptions& rate) const;

  // The same detection over another series of the same log, e.g. its readings in SI
  // when this detector was built on its raw counts: the motion ratio r (M), and so
  // the bounds of every interval at every multiplier, are this detector's (nothing is
  // computed again); the intervals' means and standard deviations, and b0, are
  // those of `samples`. noise_variance() stays rho (R) of the series r was computed
  // on. Throws std::invalid_argument unless samples has one finite value per time.
  MovingVarianceDetector WithSamples(std::span<const Eigen::Vector3d> samples) const;

  std::size_t half_window() const { return half_window_; }        // h [samples]
  double median_period_s() const { return median_period_s_; }     // T [s]
  std::size_t init_samples() const { return init_samples_; }      // the init stretch
  const Eigen::Vector3d& noise_variance() const { return rho_; }  // rho (R)
  const Eigen::Vector3d& initial_mean() const { return initial_mean_; }  // b0
  const std::vector<double>& motion_ratio() const { return ratio_; }     // r (M)
  const InitialStretch& initial_stretch() const { return initial_stretch_; }

 private:
  // Cuts init_samples_ at the first motion inside the stretch (header).
  void CheckInitialStretch(const std::vector<Eigen::Vector3d>& v);
  void ComputeMotionRatio();
  bool IsStatic(std::size_t i, double multiplier) const;
  // The interval of the static run [begin, end) less its margins.
  LogInterval RunInterval(std::size_t begin, std::size_t end) const;

  std::vector<double> t_;
  std::vector<Eigen::Vector3d> samples_;
  IntervalOptions options_;
  std::string source_;
  double median_period_s_ = 0.0;
  std::size_t half_window_ = 0;
  std::size_t init_samples_ = 0;
  Eigen::Vector3d rho_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d initial_mean_ = Eigen::Vector3d::Zero();
  std::vector<double> ratio_;
  InitialStretch initial_stretch_;
};

}  // namespace mpcal::experiments
