// SPDX-License-Identifier: BSD-3-Clause
// mpcal.design: the search of `mpcal design` (commands/design_command.h);
// mpcal.simulate_log: the log `mpcal simulate-log` writes
// (commands/simulate_log_command.h), read back by the log reader calibrate uses, so
// that the arrays are exactly the file's numbers.

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "experiments/commands/design_command.h"
#include "experiments/commands/simulate_log_command.h"
#include "experiments/logs/recorded_log.h"
#include "experiments/python/py_common.h"
#include "experiments/python/py_study.h"

namespace mpcal::python {
namespace {

namespace ex = experiments;

py::array_t<double> Rows(const std::vector<Eigen::Vector3d>& rows) {
  py::array_t<double> out({static_cast<py::ssize_t>(rows.size()), py::ssize_t{3}});
  auto x = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < rows.size(); ++k) {
    for (int axis = 0; axis < 3; ++axis) {
      x(static_cast<py::ssize_t>(k), axis) = rows[k][axis];
    }
  }
  return out;
}

struct PyDesign {
  py::array_t<double> directions;
  std::string method, criterion;
  std::optional<double> a, d, condition_number;
  int rank = 0;
  std::int64_t evaluations = 0;
  std::string csv;
};

PyDesign Design(int positions, const std::string& criterion, const std::string& method,
                std::optional<double> max_tilt_deg, const std::string& reachable,
                int starts, std::int64_t seed) {
  using C = estimators::DesignCriterion;
  using M = ex::DesignMethod;
  if (seed < 0)
    throw ConfigError("design: seed " + std::to_string(seed) + " must be >= 0");
  const ex::DesignArgs args{
      .count = positions,
      .criterion = ChoiceOf("criterion", criterion, {C::kA, C::kD}, ex::CriterionName),
      .method =
          ChoiceOf("method", method, {M::kMpm, M::kMmpm, M::kMspm}, ex::DesignMethodName),
      .max_tilt_deg = max_tilt_deg,
      .reachable = reachable,
      .starts = starts,
      .seed = static_cast<std::uint64_t>(seed),
      .out_csv = {},
      .command_line = "mpcal Python module: design()"};
  estimators::DesignSearchResult best;
  {
    py::gil_scoped_release release;
    best = ex::SearchDesign(args);
  }
  const auto& c = best.scores.criteria;
  return {.directions = Rows(best.directions),
          .method = std::string(ex::DesignMethodName(args.method)),
          .criterion = std::string(ex::CriterionName(args.criterion)),
          .a = c ? std::optional(c->a) : std::nullopt,
          .d = c ? std::optional(c->d) : std::nullopt,
          .condition_number = c ? std::optional(c->condition_number) : std::nullopt,
          .rank = best.scores.rank,
          .evaluations = best.evaluations,
          .csv = ex::DesignCsv(args, best)};
}

struct PyLog {
  py::array_t<double> t, acc, gyro;
  py::object truth;
  std::string text, truth_json;
};

PyLog SimulateLog(const PyStudy& study, const py::object& seed_arg) {
  const std::uint64_t seed =
      seed_arg.is_none() ? study.config.seed : seed_arg.cast<std::uint64_t>();
  if (seed > static_cast<std::uint64_t>(ex::kMaxSeed)) {
    throw ConfigError("simulate_log: seed " + std::to_string(seed) + " must be in [0, " +
                      std::to_string(ex::kMaxSeed) + "]");
  }
  ex::SimulatedLogFiles files;
  ex::RecordedLog log;
  {
    py::gil_scoped_release release;
    files = ex::SimulateLog(study.config, study.source, seed,
                            "made by: mpcal Python module: simulate_log()");
    log = ex::ParseRecordedLog(files.log, "simulate_log", {"0,1,2,3", "0,4,5,6"});
  }
  py::array_t<double> t(static_cast<py::ssize_t>(log.t.size()), log.t.data());
  return {.t = t,
          .acc = Rows(log.series[0]),
          .gyro = Rows(log.series[1]),
          .truth = JsonValue(files.truth_json),
          .text = std::move(files.log),
          .truth_json = std::move(files.truth_json)};
}

}  // namespace

void BindDesign(py::module_& m) {
  py::class_<PyDesign>(m, "Design", "The best design `mpcal design` finds.")
      .def_readonly("directions", &PyDesign::directions,
                    "The positions (N, 3): unit directions of the reference in the "
                    "sensor frame; study.set('positions', d.directions) uses them.")
      .def_readonly("method", &PyDesign::method, "mpm, mmpm or mspm.")
      .def_readonly("criterion", &PyDesign::criterion, "A or D, as searched.")
      .def_readonly("a", &PyDesign::a, "Its A-criterion (smaller is better).")
      .def_readonly("d", &PyDesign::d, "Its D-criterion (larger is better).")
      .def_readonly("condition_number", &PyDesign::condition_number,
                    "Of its scaled information matrix.")
      .def_readonly("rank", &PyDesign::rank, "Of its information matrix.")
      .def_readonly("evaluations", &PyDesign::evaluations, "Criterion values computed.")
      .def_readonly("csv", &PyDesign::csv,
                    "The positions CSV `mpcal design --out` writes (what `positions:` "
                    "reads).");
  m.def("design", &Design, py::arg("positions"), py::kw_only(),
        py::arg("criterion") = "A", py::arg("method") = "mpm",
        py::arg("max_tilt_deg") = py::none(), py::arg("reachable") = "",
        py::arg("starts") = 32, py::arg("seed") = 1,
        "The search of `mpcal design --positions N`: the N directions that minimise "
        "the A- (or maximise the D-) criterion of the method's information, within a "
        "tilt limit or chosen from a reachable set (a set name or positions CSV); the "
        "same result for the same arguments. Raises ConfigError for arguments out of "
        "range and when no identifiable design is found.");

  py::class_<PyLog>(m, "SimulatedLog",
                    "One trial of a study as the log `mpcal simulate-log` writes, read "
                    "back as calibrate reads a log.")
      .def_readonly("t", &PyLog::t, "Sample times (n,) [s].")
      .def_readonly("acc", &PyLog::acc,
                    "Accelerometer readings (n, 3), as the log holds them: raw counts "
                    "when the study's log section gives adc_offset_counts, else m/s^2.")
      .def_readonly("gyro", &PyLog::gyro, "Gyroscope readings (n, 3): counts or deg/s.")
      .def_readonly("truth", &PyLog::truth,
                    "The truth (the <log>.truth.json simulate-log writes beside the "
                    "log) as Python values: parameters, segments, ADC settings.")
      .def_readonly("text", &PyLog::text, "The log's text, as simulate-log writes it.")
      .def_readonly("truth_json", &PyLog::truth_json, "The truth's JSON text.");
  m.def("simulate_log", &SimulateLog, py::arg("study"), py::kw_only(),
        py::arg("seed") = py::none(),
        "The log of one trial of `study`, as `mpcal simulate-log STUDY --seed SEED` "
        "writes it (default: the study's seed); nothing is written.");
}

}  // namespace mpcal::python
