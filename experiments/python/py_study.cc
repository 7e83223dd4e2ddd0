// SPDX-License-Identifier: BSD-3-Clause
// mpcal.Study: read from a study file or a dict, changed by set() through the typed
// patch that --set takes, written by to_yaml(), bounded by crlb(), run by run()
// (py_run.cc).

#include "experiments/python/py_study.h"

#include <sstream>

#include "experiments/config/key_error.h"
#include "experiments/config/study_patch.h"
#include "experiments/config/study_yaml.h"
#include "experiments/python/py_common.h"
#include "experiments/studies/study_bound.h"

namespace mpcal::python {
namespace {

using experiments::KeyError;
using experiments::StudyConfig;

PyStudy FromYaml(const py::object& path) {
  const std::string file = py::str(py::module_::import("os").attr("fspath")(path));
  return {experiments::LoadStudyConfig(file), file, file};
}

PyStudy FromDict(const py::object& d) {
  const std::string source = "Study.from_dict";
  return {experiments::ReadStudyConfigTree(ToNode(d, ""), source), source, ""};
}

// key=value as --set gives it, read by the key's own reader and applied as a typed
// setting; a message names the study and the call, as the CLI's name the file and
// the override.
void Set(PyStudy& study, const std::string& key, const py::handle value) {
  const std::string call =
      "set('" + key + "', " + py::repr(value).cast<std::string>() + ")";
  try {
    const experiments::Setting setting{
        .key = key,
        .value = experiments::ReadValueNode(key, ToNode(value, key), study.config.kind()),
        .origin = call};
    study.config = experiments::Patched(study.config, {setting});
  } catch (const KeyError& e) {
    throw ConfigError(study.source + ": " + call + ": " + e.what());
  }
}

std::string CrlbCsv(const PyStudy& study) {
  return experiments::StudyCrlbCsv(study.config);
}

std::string Repr(const PyStudy& study) {
  const StudyConfig& c = study.config;
  return "<mpcal.Study '" + c.name + "' (" +
         std::string(experiments::StudyKindName(c.kind())) + ", " +
         std::to_string(c.trials) + " trials, seed " + std::to_string(c.seed) +
         ") from " + study.source + ">";
}

}  // namespace

void BindStudy(py::module_& m) {
  py::class_<PyStudy>(m, "Study",
                      "A study as a value: what a study file says (keys: "
                      "experiments/configs/README.md), validated. Build it with "
                      "Study.from_yaml or Study.from_dict; change it with set(); "
                      "compute its bound with crlb() and its Monte Carlo with run().")
      .def_static("from_yaml", &FromYaml, py::arg("path"),
                  "The study of a study file, as `mpcal run FILE` reads it (a relative "
                  "PATH.csv of positions is relative to the file's folder). Raises "
                  "ConfigError naming the file, line and key.")
      .def_static("from_dict", &FromDict, py::arg("d"),
                  "The study of a dict with the keys of a study file, nested as the "
                  "file nests them ({'study': 'monte_carlo', 'accelerometer': {...}}); "
                  "numbers as numbers, lists as lists. Raises ConfigError naming the "
                  "key.")
      .def(
          "set",
          [](PyStudy& s, const std::string& key, const py::object& value) -> PyStudy& {
            Set(s, key, value);
            return s;
          },
          py::arg("key"), py::arg("value"),
          "Sets one key, dotted as --set takes it ('gyroscope.turntable_rate_dps', "
          "'positions', 'accelerometer.bias_mg'), in the key's unit; the study is "
          "validated again. Changes this study and returns it. Raises ConfigError "
          "naming the key and the value; the study is then unchanged.",
          py::return_value_policy::reference_internal)
      .def(
          "copy", [](const PyStudy& s) { return s; }, "An independent copy.")
      .def(
          "to_yaml",
          [](const PyStudy& s) { return experiments::WriteStudyYaml(s.config); },
          "The study as a study file, resolved (every default written out); "
          "Study.from_yaml of it gives an equal study.")
      .def(
          "crlb", [](const PyStudy& s) { return Table(CrlbCsv(s)); },
          "The Cramer-Rao bound at every design point, as `mpcal crlb --out` writes "
          "crlb.csv: a pandas DataFrame (a dict of numpy arrays without pandas), one "
          "row per point, sensor, parameter and axis (a study of several points "
          "leads with its summary.csv's columns, e.g. samples_per_position).")
      .def("run", &RunStudyFromPython, py::arg("trials") = py::none(),
           py::arg("threads") = py::none(), py::arg("progress") = true,
           py::arg("out") = py::none(),
           "Runs the Monte Carlo study, as `mpcal run` does (the same bits for any "
           "number of threads), and returns a RunResult. trials: instead of the "
           "key `trials`; threads: default all cores; progress: the CLI's bar on "
           "stderr when it is a terminal; out: a folder to write the CLI's files "
           "into (nothing is written without it). The GIL is released while it "
           "runs; Ctrl-C stops it within a block of trials and raises "
           "KeyboardInterrupt.")
      .def_property_readonly(
          "name", [](const PyStudy& s) { return s.config.name; }, "The key `name`.")
      .def_property_readonly(
          "kind",
          [](const PyStudy& s) {
            return std::string(experiments::StudyKindName(s.config.kind()));
          },
          "The key `study`: monte_carlo, sample_size_sweep, position_sets or "
          "parameter_sweep.")
      .def_property_readonly(
          "trials", [](const PyStudy& s) { return s.config.trials; }, "The key `trials`.")
      .def_property_readonly(
          "seed", [](const PyStudy& s) { return s.config.seed; }, "The key `seed`.")
      .def_property_readonly(
          "source", [](const PyStudy& s) { return s.source; },
          "The study file it was read from, or 'Study.from_dict'.")
      .def(
          "__eq__",
          [](const PyStudy& a, const PyStudy& b) { return a.config == b.config; },
          py::is_operator())
      .def("__repr__", &Repr);
}

}  // namespace mpcal::python
