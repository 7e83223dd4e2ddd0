// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/calibration/calibration_report.h"

#include <sstream>

#include "estimators/base/number_format.h"
#include "estimators/base/number_text.h"
#include "estimators/base/units.h"
#include "estimators/model/mounting_rotation.h"

namespace mpcal::experiments {
namespace {

constexpr std::string_view kIntervalColumns[] = {
    "interval", "kind",  "start_s", "end_s", "samples", "mean_x", "mean_y",
    "mean_z",   "std_x", "std_y",   "std_z", "used",    "reason", "standardized_residual",
    "outlier"};

// The display factor of parameter j: 1 (SF), mg or deg/s per SI (bias: the study
// file's unit, log_units.h), deg (angle).
double Factor(int j, const LogScale& scale) {
  if (j <= estimators::kSfZ) return 1.0;
  if (j <= estimators::kBiasZ) return BiasUnitPerSi(scale.sensor);
  return kDegPerRad;
}

std::string ParamUnit(int j, const LogScale& scale) {
  if (j <= estimators::kSfZ) return "1";
  if (j <= estimators::kBiasZ) return std::string(BiasUnitName(scale.sensor));
  return "deg";
}

// A standard deviation or RMS as report.md shows it: two significant digits.
std::string SigmaText(double sigma) { return ReadableNumber(sigma, sigma); }

// The position in the fit of interval i, if it is used.
std::optional<std::size_t> FitIndex(const CalibrationResult& r, std::size_t i) {
  for (std::size_t k = 0; k < r.used.size(); ++k) {
    if (r.used[k] == i) return k;
  }
  return std::nullopt;
}

void ParameterTable(std::ostringstream& s, const CalibrationResult& r,
                    const CalibrationSetup& q,
                    const std::optional<CalibrationPrediction>& prediction) {
  const estimators::ParamMatrix& reported = r.covariance;
  s << "| parameter | value | σ | σ (a priori: the bound) |"
    << (prediction ? " RMS (Monte Carlo) |" : "") << " unit |\n|---|---|---|---|"
    << (prediction ? "---|" : "") << "---|\n";
  for (int j = 0; j < estimators::kNumParams; ++j) {
    const double f = Factor(j, q.scale);
    const double sigma = std::sqrt(reported(j, j)) * f;
    s << "| " << estimators::ParamName(j) << " | "
      << ReadableNumber(r.estimate.xi[j] * f, sigma) << " | "
      << ReadableNumber(sigma, sigma) << " | " << SigmaText(r.bound.std[j] * f) << " | ";
    if (prediction) s << SigmaText(prediction->rms[j] * f) << " | ";
    s << ParamUnit(j, q.scale) << " |\n";
  }
  if (!r.mounting) return;
  for (int a = 0; a < 3; ++a) {  // the mounting rotation, in the fixture's frame
    const double sigma = std::sqrt(r.mounting->covariance(a, a)) * kDegPerRad;
    s << "| mounting_"
      << "xyz"[a] << " | " << ReadableNumber(r.mounting->phi_rad[a] * kDegPerRad, sigma)
      << " | " << ReadableNumber(sigma, sigma) << " | "
      << SigmaText(r.mounting->bound.std[estimators::kMountingX + a] * kDegPerRad)
      << " | " << (prediction ? "– | " : "") << "deg |\n";
  }
  s << "\nThe mounting rotation φ turns the sensor's axes into the fixture's "
       "(l = T Rᵀ x + b, R = exp([φ]×)): the calibrated output is in the fixture's "
       "frame.\n";
}

void DetectionSection(std::ostringstream& s, const CalibrationResult& r) {
  s << "\n## Positions\n\n"
    << r.used.size() << " intervals used of " << r.intervals.size()
    << " found (intervals.csv); " << r.choice << ".\n";
  if (!r.candidates.empty()) {
    s << "\n| multiplier | intervals | σ0² |\n|---|---|---|\n";
    for (const ThresholdCandidate& c : r.candidates) {
      s << "| " << NumberText(c.multiplier) << " | " << c.intervals << " | "
        << (c.variance_factor ? ReadableNumber(*c.variance_factor) : "– (" + c.note + ")")
        << " |\n";
    }
  }
  if (r.outliers_removed > 0) {
    s << "\n"
      << r.outliers_removed << " outlier interval(s) removed and the fit "
      << "repeated without them (intervals.csv says which).\n";
  }
}

// What the log contradicted, before the parameters it concerns.
void NotesSection(std::ostringstream& s, const CalibrationResult& r) {
  if (r.notes.empty()) return;
  s << "**What the log contradicted**, and what this calibration did about it:\n\n";
  for (const std::string& note : r.notes) s << "- " << note << "\n";
  s << "\n";
}

void ResidualSection(std::ostringstream& s, const CalibrationResult& r,
                     const CalibrationSetup& q) {
  const estimators::FitDiagnostics& d = r.diagnostics;
  s << "\n## Residuals\n\nσ0 of the diagonal-weight fit = "
    << (d.variance_factor ? ReadableNumber(std::sqrt(*d.variance_factor))
                          : "– (no redundancy)")
    << " (1 when the intervals scatter as their white noise says), redundancy "
    << d.redundancy << ", P(χ² > observed) = " << ReadableNumber(d.global_p_value)
    << ". White noise per sample (pooled over the intervals): " << ReadableNumber(r.sigma)
    << " " << SiUnitName(q.scale.sensor) << ". Outliers at a false-alarm rate of "
    << ReadableNumber(d.false_alarm_rate) << ": " << d.outliers.size() << ".\n";
  if (r.random_walk) {
    s << "\nWeighting full: the intervals above were fitted again, weighted by the "
         "covariance of their means under the white noise and the random walk K = "
      << ReadableNumber(r.random_walk->random_walk) << " " << SiUnitName(q.scale.sensor)
      << "/√s measured in the initial static stretch (Allan fit of "
      << r.random_walk->points << " points); σ0 of the full-weight fit = "
      << (r.full_weight_variance_factor
              ? ReadableNumber(std::sqrt(*r.full_weight_variance_factor))
              : "– (no redundancy)")
      << " scales the σ column. The χ² test, the outlier test and the residuals of "
         "intervals.csv are the diagonal fit's.\n";
  }
}

void AlternativesSection(std::ostringstream& s, const CalibrationResult& r,
                         const CalibrationSetup& q,
                         const std::vector<ProcedureBound>& alternatives) {
  if (alternatives.empty()) return;
  s << "\n## What another procedure would give (the bound at this truth and noise)\n\n"
    << "| procedure | σ(SF_x) | σ(b_x) | σ(θ_zx) |\n|---|---|---|---|\n"
    << "| this calibration | " << SigmaText(r.bound.std[estimators::kSfX]) << " | "
    << SigmaText(r.bound.std[estimators::kBiasX] * Factor(estimators::kBiasX, q.scale))
    << " | " << SigmaText(r.bound.std[estimators::kThetaZx] * kDegPerRad) << " |\n";
  for (const ProcedureBound& a : alternatives) {
    s << "| " << a.label << " | " << SigmaText(a.std[estimators::kSfX]) << " | "
      << SigmaText(a.std[estimators::kBiasX] * Factor(estimators::kBiasX, q.scale))
      << " | " << SigmaText(a.std[estimators::kThetaZx] * kDegPerRad) << " |\n";
  }
}

// How the SF of a count log are relative to its nominal scale.
std::string ScaleNote(const LogScale& scale) {
  if (scale.unit != LogUnit::kCounts) return "";
  const bool one = scale.nominal_scale.isConstant(scale.nominal_scale.x());
  std::string value =
      one ? ReadableNumber(scale.nominal_scale.x()) : VectorText(scale.nominal_scale);
  return ", SF relative to the nominal scale " + value + " counts per " +
         std::string(LogUnitName(scale.nominal_unit)) +
         (scale.nominal_scale_estimated
              ? " (estimated: the radius of the sphere through the static interval "
                "means over K; give --nominal-scale for the datasheet's)"
              : "");
}

}  // namespace

std::string IntervalsCsv(const CalibrationResult& result, const LogScale& scale) {
  std::ostringstream out;
  WriteCsvHeader(out, kIntervalColumns);
  for (std::size_t i = 0; i < result.intervals.size(); ++i) {
    const LogInterval& in = result.intervals[i];
    const Eigen::Vector3d mean = scale.FromSi(in.mean), sd = scale.FromSi(in.std);
    out << i << ',' << (in.kind == IntervalKind::kStatic ? "static" : "rotation") << ','
        << NumberText(in.start_s) << ',' << NumberText(in.end_s) << ',' << in.samples;
    for (const double v : {mean.x(), mean.y(), mean.z(), sd.x(), sd.y(), sd.z()}) {
      out << ',' << FormatNumber(v);
    }
    const std::optional<std::size_t> k = FitIndex(result, i);
    out << ',' << (k ? "true" : "false") << ',' << (k ? "" : CsvText(in.reason)) << ',';
    if (k) {
      const estimators::PositionDiagnostic& p = result.diagnostics.positions[*k];
      if (p.testable)
        out << FormatNumber(p.standardized != 0.0 ? p.standardized : p.statistic);
      out << ',' << (p.outlier ? "true" : "false");
    } else {
      out << ',';
    }
    out << '\n';
  }
  return out.str();
}

std::string NormCsv(std::span<const double> t, std::span<const Eigen::Vector3d> readings,
                    const CalibrationResult& result, const LogScale& scale,
                    std::size_t max_rows) {
  std::vector<char> in_used(t.size(), 0);
  for (const std::size_t i : result.used) {
    for (std::size_t k = result.intervals[i].begin; k < result.intervals[i].end; ++k) {
      in_used[k] = 1;
    }
  }
  const std::size_t step = std::max<std::size_t>(1, (t.size() + max_rows - 1) / max_rows);
  const estimators::CalibrationModel model(result.estimate.xi);
  std::ostringstream out;
  out << "t_s,x_si,y_si,z_si,norm_si,in_used_interval\n";
  for (std::size_t k = 0; k < t.size(); k += step) {
    const Eigen::Vector3d x = model.Inverse(scale.ToSi(readings[k]));
    out << FormatNumber(t[k]) << ',' << FormatNumber(x.x()) << ',' << FormatNumber(x.y())
        << ',' << FormatNumber(x.z()) << ',' << FormatNumber(x.norm()) << ','
        << (in_used[k] ? 1 : 0) << '\n';
  }
  return out.str();
}

std::string CalibrationReport(const CalibrationResult& result,
                              const CalibrationProvenance& provenance,
                              const std::optional<CalibrationPrediction>& prediction,
                              const std::vector<ProcedureBound>& alternatives) {
  const CalibrationSetup& request = result.setup;
  std::ostringstream s;
  s << "# Calibration of `" << provenance.log_path << "`\n\nMade by `"
    << provenance.command << "` (mpcal " << provenance.version << ", "
    << provenance.revision << "). " << LogSensorName(request.sensor) << ", "
    << result.used.size() << " intervals, "
    << "reference K = " << NumberText(request.reference) << " "
    << SiUnitName(request.scale.sensor)
    << (request.reference_default ? " (the default standard gravity: give "
                                    "--gravity-mps2 with the local value)"
                                  : "")
    << "; the log in " << LogUnitName(request.scale.unit) << ScaleNote(request.scale)
    << ".\n\n";
  NotesSection(s, result);
  ParameterTable(s, result, request, prediction);
  s << "\nσ is max(1, σ0) times the bound of this calibration's own design "
       "(design.yaml: the fitted directions, each interval's samples, the measured "
       "white noise), which `mpcal crlb design.yaml` prints: a σ0 below 1 is no "
       "evidence of less noise than the scatter measured within the intervals (and "
       "the threshold chosen for the smallest σ0 biases it low), one above 1 is "
       "misclosure the noise does not explain.";
  if (prediction) {
    s << " The Monte Carlo of that design (" << prediction->trials << " trials, "
      << prediction->study_dir << ") gives the RMS column: what repeating this "
      << "calibration would scatter by.";
  }
  s << "\n";
  DetectionSection(s, result);
  ResidualSection(s, result, request);
  AlternativesSection(s, result, request, alternatives);
  s << "\nPictures: `scripts/plot_calibration.py` on this folder draws the norm of the "
       "reading over time with the intervals shaded (norm.csv) and the residual per "
       "interval (intervals.csv).\n";
  return s.str();
}

namespace {

// The corrected gyroscope at rest (gyro_rests.h), one row per static interval.
void RestSection(std::ostream& s, const GyroCalibrationResult& g) {
  int zero = 0;
  for (const GyroRest& r : g.rests) zero += r.reads_zero ? 1 : 0;
  s << "\n### Gyroscope at rest\n\n"
    << zero << " of " << g.rests.size()
    << " static intervals read zero after the correction: on every axis |mean| <= 3 "
       "sd of that mean (its own samples' and the bias's) plus the Earth's rate, "
       "7.3e-5 rad/s = 0.0042 deg/s, which the model does not take out (rests.csv; "
       "`scripts/plot_calibration.py` draws it).\n";
  s << "\n| interval | start [s] | mean x, y, z [deg/s] | sd x, y, z [deg/s] | reads "
       "zero |\n|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < g.rests.size(); ++k) {
    const GyroRest& r = g.rests[k];
    s << "| " << k << " | " << ReadableNumber(r.start_s) << " | ";
    for (int a = 0; a < 3; ++a) {
      s << (a ? ", " : "")
        << ReadableNumber(RadToDeg(r.mean_radps[a]), RadToDeg(r.sd_radps[a]));
    }
    s << " | ";
    for (int a = 0; a < 3; ++a) {
      s << (a ? ", " : "") << SigmaText(RadToDeg(r.sd_radps[a]));
    }
    s << " | " << (r.reads_zero ? "yes" : "no") << " |\n";
  }
}

// The motions' misfits (gyro_motions.h): how many the noise explains, the worst.
void MotionSection(std::ostream& s, const GyroCalibrationResult& g) {
  int fitted = 0, off = 0;
  double chi2 = 0.0;
  for (const GyroMotionCheck& m : g.motions) {
    if (m.left_out) continue;
    ++fitted;
    chi2 += m.chi2;
    off += m.p_value < kMisfitP ? 1 : 0;
  }
  s << "\n### Gyroscope over the motions\n\n"
    << fitted << " motions fitted ("
    << g.motions.size() - static_cast<std::size_t>(fitted)
    << " left out); their misfit, the angle by which the integrated rotation misses "
       "the next rest's gravity direction, against its own noise: chi2 "
    << ReadableNumber(chi2) << " over " << fitted
    << " motions (2 each under the model, less the twelve fitted), " << off
    << " beyond p < 0.001 (motions.csv: each motion's times, peak rate, misfit, sd, "
       "chi2 and p).\n";
}

// The method's paragraph of the gyroscope's section.
void GyroMethodParagraph(std::ostream& s, const GyroCalibrationResult& g) {
  if (g.method == GyroMethod::kKnownAngle) {
    s << "\n## Gyroscope: by turns of known angle\n\n"
      << "Known-angle method [Ferraris1995] (estimators/gyro/known_angle.h): the "
         "trapezoid integral of the raw readings over each turn about one of the "
         "fixture's axes, less the bias times its duration, is A theta e, A = T R^T; "
      << g.segments.size() << " turns ("
      << (g.segments_given ? "given" : "found between the static intervals") << "), "
      << g.poses << " static intervals, " << g.estimate.residuals
      << " residuals; the bias " << GyroBiasFrom(g) << ". σ0 "
      << ReadableNumber(std::sqrt(g.estimate.variance_factor))
      << "; white noise per sample (pooled over the intervals) "
      << ReadableNumber(g.sigma)
      << " rad/s. The correction maps the gyro's reading into the fixture's frame; "
         "frame_rotation is the rotation of the gyro's axes in the fixture.\n\n"
      << "| turn | start [s] | end [s] | axis | angle [deg] | χ² "
         "|\n|---|---|---|---|---|---|\n";
    for (const KnownAngleSegment& t : g.segments) {
      s << "| " << t.name << " | " << ReadableNumber(t.start_s) << " | "
        << ReadableNumber(t.end_s) << " | "
        << "xyz"[t.axis] << " | " << ReadableNumber(RadToDeg(t.angle_rad)) << " | "
        << ReadableNumber(t.chi2) << " |\n";
    }
    s << "\n";
    return;
  }
  s << "\n## Gyroscope: by the rotations between the static intervals\n\n"
    << "Integration method [Tedaldi2014] (estimators/gyro/gyro_integration.h): the "
       "gyro's "
       "rotation over each motion, integrated by RK4 on the samples' own times, must "
       "carry the gravity direction the calibrated accelerometer measured before it "
       "onto the one after it; "
    << g.poses << " static intervals, " << g.estimate.residuals << " residuals; the bias "
    << GyroBiasFrom(g) << "; its stream's time offset " << g.time_offset.from << ". σ0 "
    << ReadableNumber(std::sqrt(g.estimate.variance_factor))
    << "; white noise per sample (pooled over the intervals) " << ReadableNumber(g.sigma)
    << " rad/s. The correction maps the gyro's reading into the accelerometer's "
       "frame; frame_rotation is the rotation of the gyro's axes relative to it, "
       "which a turntable's norm condition (MMPM) cannot see.\n\n";
  if (const std::optional<GSensitivityCheck>& c = g.g_sensitivity) {
    s << "g-sensitivity (not modelled): adding G f to the bias lowers the rests' chi2 by "
      << FormatNumber(c->chi2) << " over 9 terms, p = " << FormatNumber(c->p_value)
      << (c->p_value < kGSensitivityP ? ": the rests show it, and the fit leaves it in "
                                        "the bias and the rotations.\n\n"
                                      : ": the rests do not show it.\n\n");
  }
}

}  // namespace

namespace {

// What the prediction of the gyroscope's rows assumed (calibrate_imu_command.cc).
void GyroPredictionParagraph(std::ostream& s, const GyroCalibrationResult& g,
                             const CalibrationPrediction& p) {
  const double sigma0 = std::sqrt(g.estimate.variance_factor);
  s << "\nThe RMS column is the Monte Carlo of design.yaml (" << p.trials << " trials, "
    << p.study_dir
    << "): the gyroscope by integration on this log's own motion (motion.csv: the "
       "calibrated readings, each rest's exactly), with the white noise the fit "
       "measured, "
    << ReadableNumber(g.sigma) << " rad/s per sample, and the accelerometer's. "
    << (g.bias == estimators::GyroBiasSource::kAllRests
            ? "Its fit observes the bias at every rest, as this one did"
            : "Its fit observes the bias at the first rest (gyroscope.bias_from: "
              "initial_rest_observed): this calibration fixed it there, whose spread "
              "the motions' information on the bias, which that fit uses, makes a "
              "little larger")
    << (g.clipped.empty() ? "" : ", and leaves out the motions this one left out") << "."
    << (g.latitude_rad ? " It leaves out the Earth's rate, which this fit "
                         "modelled: the headings it fitted are not in it."
                       : "");
  if (sigma0 > 2.0 || sigma0 < 0.5) {
    s << " σ0 = " << ReadableNumber(sigma0)
      << " is far from 1: the prediction assumes the model holds (the noise "
         "alone), so it is "
      << (sigma0 > 1.0 ? "smaller than σ, which carries the misfit"
                       : "a noise the motions do not show");
    s << ".";
  }
  s << "\n";
}

}  // namespace

std::string GyroscopeReportSection(
    const GyroCalibrationResult& g,
    const std::optional<CalibrationPrediction>& prediction) {
  std::ostringstream s;
  GyroMethodParagraph(s, g);
  for (const std::string& note : g.notes) s << "- " << note << "\n\n";
  const std::optional<estimators::GyroParamVector> rms =
      prediction ? prediction->gyroscope_rms : std::nullopt;
  s << "| parameter | estimate | σ | σ a priori |" << (rms ? " RMS (Monte Carlo) |" : "")
    << "\n|---|---|---|---|" << (rms ? "---|" : "") << "\n";
  for (int j = 0; j < estimators::kNumGyroParams; ++j) {
    const double f = j <= estimators::kSfZ     ? 1.0
                     : j <= estimators::kBiasZ ? BiasUnitPerSi(LogSensor::kGyroscope)
                                               : kDegPerRad;
    s << "| " << estimators::GyroParamName(j);
    if (j >= estimators::kBiasX && j <= estimators::kBiasZ) {
      s << " [" << BiasUnitName(LogSensor::kGyroscope) << "]";
    } else if (j > estimators::kBiasZ) {
      s << " [deg]";
    }
    const double sigma = std::sqrt(g.covariance(j, j)) * f;
    s << " | " << ReadableNumber(g.estimate.xi[j] * f, sigma) << " | " << SigmaText(sigma)
      << " | " << SigmaText(std::sqrt(g.estimate.covariance(j, j)) * f) << " |";
    if (rms) s << " " << SigmaText((*rms)[j] * f) << " |";
    s << "\n";
  }
  if (rms) GyroPredictionParagraph(s, g, *prediction);
  s << "\nσ is max(1, σ0) times the a-priori σ, the Cramér–Rao bound of these "
    << (g.method == GyroMethod::kKnownAngle
            ? "turns' integrals and rests' means under the measured white noise.\n"
            : "residuals under the measured white noise of both sensors (the "
              "accelerometer's calibration error included).\n");
  if (g.method == GyroMethod::kIntegration) {
    RestSection(s, g);
    MotionSection(s, g);
  }
  return s.str();
}

}  // namespace mpcal::experiments
