// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/studies/fit_table.h"

#include <Eigen/Dense>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "estimators/base/atomic_files.h"
#include "estimators/base/config_error.h"
#include "estimators/base/decimal_number.h"
#include "estimators/base/number_format.h"
#include "estimators/solvers/nonlinear_least_squares.h"
#include "experiments/config/parameter_labels.h"
#include "experiments/config/published_table.h"
#include "experiments/config/study_patch.h"
#include "experiments/config/study_schema.h"
#include "experiments/output/summary.h"
#include "experiments/studies/sensor_setup.h"

namespace mpcal::experiments {
namespace {

constexpr double kPrintedResolutionPct = 0.1;  // [Paper, Table 1] prints one decimal
enum Unknown { kSigmaAcc = 0, kSigmaGyro = 1, kRateGyro = 2 };

struct Problem {
  const StudyConfig* config = nullptr;
  std::vector<PublishedCell> cells;
  std::vector<Unknown> unknowns;  // those the table determines
  Eigen::Vector3d base;           // log sigma_acc, log sigma_gyro, log K_gyro (config)
  Eigen::VectorXd y;              // log r_c
};

const SensorStudyConfig& SensorOf(const StudyConfig& config, sim::SensorKind kind) {
  for (const SensorStudyConfig& s : config.sensors) {
    if (s.kind == kind) return s;
  }
  throw ConfigError("the table has " + std::string(SensorName(kind)) +
                    " cells but the study file has no " + std::string(SensorName(kind)));
}

Problem MakeProblem(const StudyConfig& config, std::vector<PublishedCell> cells) {
  Problem p;
  p.config = &config;
  p.cells = std::move(cells);
  p.base.setZero();
  bool acc = false, gyro = false, gyro_bias = false, gyro_other = false;
  for (const PublishedCell& c : p.cells) {
    const SensorStudyConfig& s = SensorOf(config, c.sensor);
    const bool is_acc = c.sensor == sim::SensorKind::kAccelerometer;
    (is_acc ? acc : gyro) = true;
    if (!is_acc)
      (c.parameter >= estimators::kBiasX && c.parameter <= estimators::kBiasZ
           ? gyro_bias
           : gyro_other) = true;
    if (s.truth.xi()[c.parameter] == 0.0) {
      throw ConfigError(
          "table line " + std::to_string(c.line) +
          ": the study's true value of this parameter is 0, so its relative "
          "error is undefined");
    }
    p.base[is_acc ? kSigmaAcc : kSigmaGyro] =
        std::log(PerSampleNoise(s, config.sample_rate_hz).white_sigma);
    if (!is_acc) p.base[kRateGyro] = std::log(std::abs(s.reference));
  }
  if (acc) p.unknowns.push_back(kSigmaAcc);
  if (gyro) p.unknowns.push_back(kSigmaGyro);
  // The rate is separable from sigma only through the ratio of the bias cells
  // (~sigma) to the scale-factor and angle cells (~sigma / K).
  if (gyro_bias && gyro_other) p.unknowns.push_back(kRateGyro);
  p.y.resize(static_cast<Eigen::Index>(p.cells.size()));
  for (std::size_t c = 0; c < p.cells.size(); ++c) {
    p.y[static_cast<Eigen::Index>(c)] = std::log(p.cells[c].relative_rms_pct);
  }
  return p;
}

Eigen::Vector3d FullTheta(const Problem& p, const Eigen::VectorXd& active) {
  Eigen::Vector3d theta = p.base;
  for (std::size_t k = 0; k < p.unknowns.size(); ++k) {
    theta[p.unknowns[k]] = active[static_cast<Eigen::Index>(k)];
  }
  return theta;
}

// The study's sensor `kind` with sigma and |K| taken from theta.
SensorStudyConfig WithTheta(const StudyConfig& config, sim::SensorKind kind,
                            const Eigen::Vector3d& theta) {
  SensorStudyConfig s = SensorOf(config, kind);
  const bool is_acc = kind == sim::SensorKind::kAccelerometer;
  s.noise.white_sigma = std::exp(theta[is_acc ? kSigmaAcc : kSigmaGyro]);
  s.noise.white_density_per_sqrt_hz = 0.0;
  if (!is_acc) s.reference = std::copysign(std::exp(theta[kRateGyro]), s.reference);
  return s;
}

// log of the relative CRLB [%] of every cell at theta.
Eigen::VectorXd Predict(const Problem& p, const Eigen::Vector3d& theta) {
  std::map<sim::SensorKind, estimators::Crlb> bounds;
  Eigen::VectorXd f(static_cast<Eigen::Index>(p.cells.size()));
  for (std::size_t c = 0; c < p.cells.size(); ++c) {
    const PublishedCell& cell = p.cells[c];
    const SensorStudyConfig s = WithTheta(*p.config, cell.sensor, theta);
    if (!bounds.count(cell.sensor)) bounds.emplace(cell.sensor, SensorCrlb(*p.config, s));
    const estimators::Crlb& b = bounds.at(cell.sensor);
    if (!b.observable[static_cast<std::size_t>(cell.parameter)]) {
      throw ConfigError("table line " + std::to_string(cell.line) +
                        ": the parameter is not observable with the study's design");
    }
    f[static_cast<Eigen::Index>(c)] =
        std::log(100.0 * b.std[cell.parameter] / std::abs(s.truth.xi()[cell.parameter]));
  }
  return f;
}

// The fit of the log errors by the shared nonlinear least squares
// (estimators/solvers/nonlinear_least_squares.h), residual r = y - f(theta) and its
// central-difference Jacobian. The bound is exactly proportional to sigma, and the
// scale-factor and angle bounds exactly to 1/K (the information of xi at reference K
// is D_K J(1) D_K, D_K = K on SF and th, 1 on b, also with the nuisances), so f is
// linear in (log sigma, log K) and the fit ends in a step or two.
estimators::NonlinearLeastSquaresResult FitLogErrors(const Problem& p) {
  const auto k = static_cast<Eigen::Index>(p.unknowns.size());
  Eigen::VectorXd start(k);
  for (Eigen::Index i = 0; i < k; ++i)
    start[i] = p.base[p.unknowns[static_cast<std::size_t>(i)]];
  estimators::NonlinearLeastSquaresProblem problem;
  problem.num_residuals = static_cast<int>(p.cells.size());
  problem.residual = [&p](const Eigen::VectorXd& theta, Eigen::VectorXd& r) {
    r = p.y - Predict(p, FullTheta(p, theta));
  };
  return estimators::SolveNonlinearLeastSquares(problem, start);
}

// Residuals minus their (sensor, parameter group) mean; the number of groups.
std::pair<Eigen::VectorXd, int> WithinGroup(const Problem& p, const Eigen::VectorXd& r) {
  std::map<std::pair<int, int>, std::vector<Eigen::Index>> groups;
  for (std::size_t c = 0; c < p.cells.size(); ++c) {
    groups[{static_cast<int>(p.cells[c].sensor), p.cells[c].parameter / 3}].push_back(
        static_cast<Eigen::Index>(c));
  }
  Eigen::VectorXd within = r;
  for (const auto& [key, members] : groups) {
    double mean = 0.0;
    for (Eigen::Index c : members) mean += r[c];
    mean /= static_cast<double>(members.size());
    for (Eigen::Index c : members) within[c] -= mean;
  }
  return {within, static_cast<int>(groups.size())};
}

double ScatterStatistic(const Problem& p, const Eigen::VectorXd& within, double trials) {
  double s = 0.0;
  for (Eigen::Index c = 0; c < within.size(); ++c) {
    const double rounding =
        kPrintedResolutionPct / p.cells[static_cast<std::size_t>(c)].relative_rms_pct;
    s += within[c] * within[c] / (0.5 / trials + rounding * rounding / 12.0);
  }
  return s;
}

// The M at which the scatter statistic equals `target` (increasing in M), by
// bisection in log M on [1, 1e9]; nullopt when even M = 1e9 stays below it.
std::optional<double> SolveTrials(const Problem& p, const Eigen::VectorXd& within,
                                  double target) {
  double lo = 0.0, hi = std::log(1e9);
  if (ScatterStatistic(p, within, std::exp(hi)) < target) return std::nullopt;
  if (ScatterStatistic(p, within, std::exp(lo)) > target) return 1.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ScatterStatistic(p, within, std::exp(mid)) < target ? lo : hi) = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

}  // namespace

namespace {

// A fitted unknown as the setting of a study key, in the key's unit.
struct FittedValue {
  std::string key;  // "accelerometer.noise.white_sigma_mg"
  double value = 0.0;
  double low = 0.0, high = 0.0;  // its 95 % interval
};

// The key an unknown sets and its value there [SI]: the white noise in the form
// the study states it (a per-sample sigma, or a density sigma / sqrt(fs),
// sim::WhiteSigmaPerSample), or the signed turntable rate.
std::pair<std::string, double> KeyAndSi(const Problem& p, Unknown u, double magnitude) {
  if (u == kRateGyro) {
    const double sign =
        std::copysign(1.0, SensorOf(*p.config, sim::SensorKind::kGyroscope).reference);
    return {"gyroscope.turntable_rate_dps", sign * magnitude};
  }
  const sim::SensorKind kind =
      u == kSigmaAcc ? sim::SensorKind::kAccelerometer : sim::SensorKind::kGyroscope;
  const bool density = SensorOf(*p.config, kind).noise.white_density_per_sqrt_hz > 0.0;
  const std::string key = std::string(SensorName(kind)) + ".noise." +
                          std::string(NoiseKeyOf(kind, density ? NoiseKey::kWhiteDensity
                                                               : NoiseKey::kWhiteSigma));
  return {key, density ? magnitude / std::sqrt(p.config->sample_rate_hz) : magnitude};
}

std::vector<FittedValue> FittedValues(const Problem& p,
                                      const estimators::NonlinearLeastSquaresResult& ls,
                                      double t975) {
  const Eigen::MatrixXd& cov = ls.covariance;  // s^2 (J^T J)^-1
  std::vector<FittedValue> out;
  for (std::size_t k = 0; k < p.unknowns.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    const double half = t975 * std::sqrt(cov(i, i));
    const auto [key, si] = KeyAndSi(p, p.unknowns[k], std::exp(ls.x[i]));
    const double v = FromSi(FindValueKey(key)->row->value.unit, si);
    out.push_back({key, v, v * std::exp(-half), v * std::exp(half)});
  }
  return out;
}

// The fitted values as a patch of the study, each to the nine digits the fit prints
// (and fit_overrides.txt gives --set).
StudyPatch FittedPatch(const std::vector<FittedValue>& fitted) {
  StudyPatch patch;
  for (const FittedValue& v : fitted) {
    patch.push_back({.key = v.key, .value = *ParseDecimal(FormatNumber(v.value)).value});
  }
  return patch;
}

std::string Number(double v) { return FormatNumber(v); }
std::string Number(const std::optional<double>& v) {
  return v ? FormatNumber(*v) : std::string("unbounded");
}
nlohmann::json Json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

// The F test of the groups against the design (see fit_table.h).
void ReportConsistency(int n, int k, int groups, double rss, double rss_groups,
                       nlohmann::json& j, std::ostringstream& text) {
  if (groups <= k || n <= groups) return;
  const double f = ((rss - rss_groups) / (groups - k)) / (rss_groups / (n - groups));
  const double p_value = boost::math::cdf(boost::math::complement(
      boost::math::fisher_f(groups - k, n - groups), std::max(f, 0.0)));
  j["consistency"] = {{"f_statistic", f},
                      {"dof", {groups - k, n - groups}},
                      {"p_value", p_value},
                      {"consistent_at_5pct", p_value >= 0.05}};
  text << "  consistency of the groups with the design: F(" << groups - k << ", "
       << n - groups << ") = " << Number(f) << ", p = " << Number(p_value) << "\n";
}

// The trials M implied by the within-group scatter, with its interval.
void ReportImpliedTrials(const Problem& p, const Eigen::VectorXd& within, int dof,
                         nlohmann::json& j, std::ostringstream& text) {
  if (dof < 1) return;
  const boost::math::chi_squared chi2(dof);
  const auto m = SolveTrials(p, within, dof);
  const auto low = SolveTrials(p, within, boost::math::quantile(chi2, 0.025));
  const auto high = SolveTrials(p, within, boost::math::quantile(chi2, 0.975));
  j["implied_trials"] = {{"value", Json(m)},
                         {"ci95", {Json(low), Json(high)}},
                         {"note",
                          "null: the scatter is explained by rounding alone "
                          "(no upper limit on M)"}};
  text << "  trials implied by the within-group scatter: " << Number(m) << "  (95 % CI "
       << Number(low) << " .. " << Number(high) << ")\n";
}

// Every cell: published, fitted bound and log residual.
void ReportCells(const Problem& p, const estimators::NonlinearLeastSquaresResult& ls,
                 nlohmann::json& j, std::ostringstream& text) {
  const Eigen::VectorXd predicted = Predict(p, FullTheta(p, ls.x));
  text << "\n  sensor         parameter         axis  paper_%  fitted_crlb_%  "
          "residual_log\n";
  for (std::size_t c = 0; c < p.cells.size(); ++c) {
    const PublishedCell& cell = p.cells[c];
    const ParameterLabel l = LabelOf(cell.sensor, cell.parameter);
    const auto i = static_cast<Eigen::Index>(c);
    j["cells"].push_back({{"sensor", SensorName(cell.sensor)},
                          {"parameter", l.parameter},
                          {"axis", l.axis},
                          {"paper_pct", cell.relative_rms_pct},
                          {"fitted_crlb_pct", std::exp(predicted[i])},
                          {"residual_log", ls.residual[i]}});
    char line[128];
    std::snprintf(line, sizeof line, "  %-14s %-17s %-5s %7.3g  %13.4g  %+12.3f\n",
                  std::string(SensorName(cell.sensor)).c_str(),
                  std::string(l.parameter).c_str(), std::string(l.axis).c_str(),
                  cell.relative_rms_pct, std::exp(predicted[i]), ls.residual[i]);
    text << line;
  }
}

// fit.json, and fit_overrides.txt: the patch, one --set key=value per line.
void WriteFitFiles(const FitTableArgs& args, const StudyPatch& patch,
                   const nlohmann::json& j) {
  EnsureDirectory(args.out_dir);
  WriteFileAtomically(args.out_dir / "fit.json", j.dump(2) + "\n");
  std::string overrides;
  for (const Setting& s : patch) overrides += SettingText(s) + "\n";
  WriteFileAtomically(args.out_dir / "fit_overrides.txt", overrides);
}

}  // namespace

std::string RunFitTable(const StudyConfig& config, const FitTableArgs& args) {
  const Problem p = MakeProblem(config, ReadPublishedTable(args.table_csv));
  const auto n = static_cast<int>(p.cells.size());
  const auto k = static_cast<int>(p.unknowns.size());
  if (n <= k) {
    throw ConfigError("the table has " + std::to_string(n) +
                      " cells; the fit needs more than " + std::to_string(k));
  }
  const estimators::NonlinearLeastSquaresResult ls = FitLogErrors(p);
  if (!ls.ok()) {
    throw std::runtime_error(
        "fit-table: the fit of " + args.table_csv.string() + " failed (" +
        std::string(estimators::StatusName(ls.status)) + "): " + ls.message);
  }
  const double rss = ls.residual.squaredNorm();
  const double s2 = ls.residual_variance;  // rss / (n - k)
  const double t975 = boost::math::quantile(boost::math::students_t(n - k), 0.975);
  const std::vector<FittedValue> fitted = FittedValues(p, ls, t975);
  const auto [within, groups] = WithinGroup(p, ls.residual);

  nlohmann::json j;
  j["table"] = args.table_csv.string();
  j["design"] = {{"positions", config.positions.name},
                 {"samples_per_position", config.samples_per_position}};
  std::ostringstream text;
  text << "fit of " << args.table_csv.string() << " with the bound of positions "
       << config.positions.name << ", " << config.samples_per_position
       << " samples per position\n";
  for (const FittedValue& v : fitted) {
    // fit.json names each value <sensor>.<last key component>.
    j[v.key.substr(0, v.key.find('.'))][v.key.substr(v.key.rfind('.') + 1)] = {
        {"value", v.value}, {"ci95", {v.low, v.high}}};
    text << "  " << v.key << " = " << Number(v.value) << "  (95 % CI " << Number(v.low)
         << " .. " << Number(v.high) << ")\n";
  }
  j["status"] = estimators::StatusName(ls.status);
  j["iterations"] = ls.iterations;
  j["residual_sd_log"] = std::sqrt(s2);
  j["dof"] = n - k;
  ReportConsistency(n, k, groups, rss, within.squaredNorm(), j, text);
  ReportImpliedTrials(p, within, n - groups, j, text);
  ReportCells(p, ls, j, text);
  if (args.out_dir.empty()) {
    text << "\n(no --out: nothing written)\n";
  } else {
    WriteFitFiles(args, FittedPatch(fitted), j);
    text << "\nwrote " << (args.out_dir / "fit.json").string() << "\n";
  }
  return text.str();
}

}  // namespace mpcal::experiments
