// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What the bindings of the Python module (`import mpcal`) share: the error classes,
// tables as the CLI writes them turned into Python values, Python values turned
// into the study file's nodes, and names turned into the libraries' enums. The
// module is a door onto the libraries the CLI links: it converts, it decides
// nothing.

#include <pybind11/pybind11.h>
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>
#include <string_view>

#include "estimators/base/config_error.h"

namespace mpcal::python {

namespace py = pybind11;

// mpcal.ConfigError (a ValueError) for ConfigError and its kinds, mpcal.CalibrationError
// (a RuntimeError) for a log that cannot be calibrated as asked.
void RegisterErrors(py::module_& m);

// A CSV table as the CLI writes it (summary.csv, crlb.csv, ...): a pandas DataFrame,
// or a dict of numpy arrays when pandas is absent (mpcal/_tables.py).
py::object Table(const std::string& csv_text);

// A JSON text as Python values (json.loads).
py::object JsonValue(const std::string& json_text);

// A Python value as a node of a study file: a mapping a map (text keys), a list,
// tuple or numpy array a sequence, a bool true/false, an integer or a real its
// shortest text (repr), a str or path a quoted string, None a null. Throws
// ConfigError naming `path` (the dotted key) for anything else.
YAML::Node ToNode(py::handle value, const std::string& path);

// The value of `names(v)` equal to `text` among `values`; ConfigError naming the
// argument and the choices otherwise.
template <class E, class Names>
E ChoiceOf(std::string_view argument, const std::string& text,
           std::initializer_list<E> values, Names names) {
  std::string choices;
  for (const E value : values) {
    if (names(value) == text) return value;
    choices += (choices.empty() ? "" : ", ") + std::string(names(value));
  }
  throw ConfigError(std::string(argument) + "='" + text + "': must be one of " + choices);
}

void BindStudy(py::module_& m);
void BindRunResult(py::module_& m);
void BindCalibration(py::module_& m);
void BindDesign(py::module_& m);
void BindPlan(py::module_& m);

}  // namespace mpcal::python
