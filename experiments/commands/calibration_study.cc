// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/commands/calibration_study.h"

#include <algorithm>
#include <numeric>
#include <sstream>

#include "estimators/base/digest.h"
#include "estimators/base/units.h"
#include "estimators/design/design_search.h"
#include "experiments/config/study_config.h"
#include "experiments/config/study_yaml.h"
#include "experiments/studies/run_study.h"
#include "sim/position_set.h"

namespace mpcal::experiments {
namespace {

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

StudyConfig CalibrationStudy(const CalibrationResult& result, double sample_rate_hz,
                             const std::filesystem::path& positions_csv, int trials,
                             const std::string& made_by) {
  const CalibrationSetup& q = result.setup;
  StudyConfig study;
  study.name = "calibration_study";
  study.trials = trials;
  study.seed = 1;
  study.noise_generation = sim::NoiseGeneration::kAggregate;
  // The fitted directions normalised once more to be their own normalisation, so
  // that positions.csv reads back as these very positions.
  study.positions = sim::MakePositionSet(result.design.directions);
  study.positions.name = positions_csv.string();
  study.positions.samples = result.design.samples;
  study.positions.sha256 = Sha256Hex(CalibrationPositionsCsv(study, made_by));
  study.sample_rate_hz = sample_rate_hz;
  SensorStudyConfig sensor;
  sensor.kind = q.sensor == LogSensor::kAccelerometer ? sim::SensorKind::kAccelerometer
                                                      : sim::SensorKind::kGyroscope;
  sensor.method = q.method;
  sensor.reference = q.reference;
  sensor.truth = estimators::CalibrationModel(result.estimate.xi);
  sensor.noise.white_sigma = result.sigma;
  if (result.random_walk) {
    sensor.noise.random_walk_per_sqrt_s = result.random_walk->random_walk;
    sensor.weighting = Weighting::kFull;
    study.transition_s = MeanTransition(result, sample_rate_hz);
  }
  study.sensors = {sensor};
  Validate(study);
  return study;
}

std::string CalibrationPositionsCsv(const StudyConfig& study,
                                    const std::string& made_by) {
  return sim::PositionSetCsv(study.positions.directions,
                             made_by +
                                 "\nthe positions of one calibration, each with "
                                 "its interval's sample count",
                             study.positions.samples);
}

std::string CalibrationDesignYaml(const StudyConfig& study, const std::string& made_by) {
  return WriteStudyYaml(
      study,
      "The Monte Carlo study of one calibration: its positions (the fitted\n"
      "directions, each interval's sample count), the white noise measured in the\n"
      "intervals (with weighting: full, the random walk of the initial stretch and\n"
      "the mean gap between the intervals as transition_s) and the fitted parameters\n"
      "as the truth. `mpcal crlb` on this file prints the a-priori standard deviations\n"
      "of calibration.json; `mpcal run` predicts how much repeating the calibration\n"
      "would scatter.\n" +
          made_by);
}

CalibrationPrediction PredictCalibration(const StudyConfig& study,
                                         const std::filesystem::path& design_yaml,
                                         const std::filesystem::path& out_dir,
                                         int threads, const std::string& made_by,
                                         const std::atomic<bool>* stop) {
  RunStudyOptions options;
  options.stop = stop;
  options.out_dir = out_dir;
  options.threads = threads;
  options.command_line = "mpcal run " + design_yaml.string();
  options.study_source = design_yaml.string();
  options.study_command = made_by;
  const StudyRun run = RunStudy(study, options);
  const auto& sensors = run.points.front().accumulator.sensors;
  CalibrationPrediction p{.trials = run.outcome.trials_done,
                          .of = study.trials,
                          .rms = {},
                          .study_dir = out_dir.string()};
  for (int j = 0; j < estimators::kNumParams; ++j) {
    p.rms[j] = std::sqrt(sensors.front().squared_error[static_cast<std::size_t>(j)].mean);
  }
  if (study.sensors.size() == 2 && study.sensors[1].integration) {
    const SensorAccumulator& g = sensors[1];
    estimators::GyroParamVector rms;
    for (std::size_t j = 0; j < estimators::kNumParams; ++j) {
      rms[static_cast<int>(j)] = std::sqrt(g.squared_error[j].mean);
    }
    for (std::size_t a = 0; a < 3; ++a) {
      rms[estimators::kRhoX + static_cast<int>(a)] =
          std::sqrt(g.frame_rotation_squared_error[a].mean);
    }
    p.gyroscope_rms = rms;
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
