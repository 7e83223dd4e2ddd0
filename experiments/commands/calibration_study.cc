#include "experiments/commands/calibration_study.h"

#include <algorithm>
#include <numeric>
#include <sstream>

#include "estimators/base/number_text.h"
#include "estimators/base/units.h"
#include "estimators/design/design_search.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "experiments/studies/run_study.h"
#include "sim/position_set.h"

namespace mpcal::experiments {
namespace {

// "[x, y, z]" of v * factor. (Appends: a chain of operator+ trips GCC 12's
// -Wrestrict.)
std::string List(const Eigen::Vector3d& v, double factor) {
  std::string text = "[";
  text.append(NumberText(v.x() * factor)).append(", ").append(NumberText(v.y() * factor));
  return text.append(", ").append(NumberText(v.z() * factor)).append("]");
}

// The sensor section of the study: the fitted parameters as the truth, the measured
// white noise, the method and the reference.
std::string SensorSection(const CalibrationResult& r, const CalibrationSetup& q) {
  const estimators::CalibrationModel model(r.estimate.xi);
  const bool acc = q.sensor == LogSensor::kAccelerometer;
  const double unit = acc ? 1.0 / MilliGToMps2(1.0) : kDegPerRad;  // SI -> mg | dps
  std::ostringstream s;
  s << (acc ? "accelerometer" : "gyroscope") << ":\n  method: "
    << estimators::MethodName(q.method, acc ? estimators::Reference::kGravity
                                            : estimators::Reference::kTurntableRate)
    << "\n  "
    << (acc ? "gravity_mps2: " + NumberText(q.reference)
            : "turntable_rate_dps: " + NumberText(RadToDeg(q.reference)))
    << "\n  scale_factor: " << List(model.scale_factor(), 1.0) << "\n  "
    << (acc ? "bias_mg: " : "bias_dps: ") << List(model.bias(), unit)
    << "\n  nonorthogonality_deg: " << List(model.theta_rad(), kDegPerRad)
    << "\n  noise:\n    " << (acc ? "white_sigma_mg: " : "white_sigma_dps: ")
    << NumberText(r.sigma * unit) << "\n";
  if (r.random_walk) {
    s << "    " << (acc ? "random_walk_mg_per_sqrt_s: " : "random_walk_dps_per_sqrt_s: ")
      << NumberText(r.random_walk->random_walk * unit) << "\n  weighting: full\n";
  }
  return s.str();
}

// The mean time from the last sample of one used interval to the first of the next,
// less one sample period: the study's transition_s (its gaps are all equal; the
// log's are not, so a full-weight design approximates them by their mean).
double MeanTransition(const CalibrationResult& r, double sample_rate_hz) {
  double sum = 0.0;
  for (std::size_t k = 1; k < r.used.size(); ++k) {
    sum += r.intervals[r.used[k]].start_s - r.intervals[r.used[k - 1]].end_s;
  }
  const double gaps = static_cast<double>(r.used.size()) - 1.0;
  return gaps > 0.0 ? std::max(0.0, sum / gaps - 1.0 / sample_rate_hz) : 0.0;
}

estimators::ParamVector BoundStd(const CalibrationSetup& q,
                                 const estimators::CalibrationModel& truth,
                                 const estimators::Design& design) {
  return estimators::ComputeCrlb(q.method, truth, design).std;
}

}  // namespace

std::string CalibrationDesignYaml(const CalibrationResult& result,
                                  const std::string& name, double sample_rate_hz,
                                  const std::filesystem::path& positions_csv, int trials,
                                  const std::string& made_by) {
  std::ostringstream s;
  s << "# The Monte Carlo study of one calibration: its positions (the fitted\n"
       "# directions, each interval's sample count), the white noise measured in the\n"
       "# intervals and the fitted parameters as the truth. `mpcal crlb` on this file\n"
       "# prints the a-priori standard deviations of calibration.json; `mpcal run`\n"
       "# predicts how much repeating the calibration would scatter.\n# "
    << made_by << "\n\nstudy: monte_carlo\nname: " << name << "\ntrials: " << trials
    << "\nseed: 1\nnoise_generation: aggregate\npositions: " << positions_csv.string()
    << "\nsample_rate_hz: " << NumberText(sample_rate_hz) << "\n";
  if (result.random_walk) {
    s << "transition_s: " << NumberText(MeanTransition(result, sample_rate_hz))
      << "            # the mean gap between the log's intervals\n";
  }
  s << "\n" << SensorSection(result, result.setup);
  return s.str();
}

std::string CalibrationPositionsCsv(const CalibrationResult& result,
                                    const std::string& made_by) {
  return sim::PositionSetCsv(result.design.directions,
                             made_by +
                                 "\nthe positions of one calibration, each with "
                                 "its interval's sample count",
                             result.design.samples);
}

CalibrationPrediction PredictCalibration(const std::filesystem::path& design_yaml,
                                         const std::filesystem::path& out_dir,
                                         int threads) {
  const StudyConfig config = LoadStudyConfig(design_yaml.string());
  RunStudyOptions options;
  options.out_dir = out_dir;
  options.threads = threads;
  options.command_line = "mpcal run " + design_yaml.string();
  const StudyRun run = RunStudy(config, options);
  const SensorAccumulator& a = run.points.front().accumulator.sensors.front();
  CalibrationPrediction p{run.outcome.trials_done, {}, out_dir.string()};
  for (int j = 0; j < estimators::kNumParams; ++j) {
    p.rms[j] = std::sqrt(a.squared_error[static_cast<std::size_t>(j)].mean);
  }
  return p;
}

std::vector<ProcedureBound> AlternativeProcedures(const CalibrationResult& result) {
  const CalibrationSetup& request = result.setup;
  const estimators::CalibrationModel truth(result.estimate.xi);
  const estimators::Design& own = result.design;
  const int n = static_cast<int>(own.directions.size());
  const long long total = std::accumulate(own.samples.begin(), own.samples.end(), 0LL);
  std::vector<ProcedureBound> out;
  const auto cube = sim::MakePositionSet("cube26").directions;
  out.push_back({"cube26 at the same total time",
                 BoundStd(request, truth,
                          {cube, own.K, own.sigma, static_cast<int>(total / 26), {}})});
  estimators::Design longer = own;
  for (int& s : longer.samples) s *= 2;
  out.push_back(
      {"the same positions, twice the dwell", BoundStd(request, truth, longer)});
  if (request.method != estimators::Method::kSixPosition) {
    estimators::DesignProblem problem;
    problem.method = request.method;
    problem.count = n;
    problem.K = own.K;
    problem.sigma = own.sigma;
    problem.samples_per_position = static_cast<int>(total / n);
    problem.truth = truth;
    const estimators::DesignSearchResult best =
        estimators::OptimizeDesign(problem, {.starts = 4});
    out.push_back(
        {"the best " + std::to_string(n) + " positions (A-criterion), same time",
         best.scores.crlb_std});
  }
  return out;
}

}  // namespace mpcal::experiments
