// SPDX-License-Identifier: BSD-3-Clause
#include "experiments/python/py_common.h"

#include <pybind11/numpy.h>

#include "experiments/calibration/log_calibration.h"

namespace mpcal::python {

void RegisterErrors(py::module_& m) {
  py::register_exception<ConfigError>(m, "ConfigError", PyExc_ValueError).doc() =
      "A bad study, key, value, argument or input file: the message names the file "
      "(and line), the key or argument, the value and the rule, as the CLI's exit-2 "
      "messages do.";
  py::register_exception<experiments::CalibrationError>(m, "CalibrationError",
                                                        PyExc_RuntimeError)
      .doc() =
      "A log that cannot be calibrated as asked: the fit fails, or the positions do "
      "not determine the parameters (the CLI's exit 1).";
}

py::object Table(const std::string& csv_text) {
  return py::module_::import("mpcal._tables").attr("table")(csv_text);
}

py::object JsonValue(const std::string& json_text) {
  return py::module_::import("json").attr("loads")(json_text);
}

namespace {

YAML::Node Scalar(const std::string& text, const char* tag) {
  YAML::Node node(text);
  node.SetTag(tag);  // "?": plain, as a file writes a number; "!": a quoted string
  return node;
}

}  // namespace

YAML::Node ToNode(py::handle value, const std::string& path) {
  if (value.is_none()) return YAML::Node(YAML::NodeType::Null);
  if (py::isinstance<py::bool_>(value)) {
    return Scalar(value.cast<bool>() ? "true" : "false", "?");
  }
  if (py::hasattr(value, "tolist") && !py::isinstance<py::str>(value)) {
    return ToNode(value.attr("tolist")(), path);  // a numpy array or scalar
  }
  if (PyLong_Check(value.ptr())) return Scalar(py::str(value).cast<std::string>(), "?");
  if (PyFloat_Check(value.ptr())) return Scalar(py::repr(value).cast<std::string>(), "?");
  if (py::isinstance<py::str>(value)) return Scalar(value.cast<std::string>(), "!");
  if (py::hasattr(value, "__fspath__")) {
    return Scalar(py::str(value.attr("__fspath__")()).cast<std::string>(), "!");
  }
  if (py::isinstance<py::dict>(value)) {
    YAML::Node map(YAML::NodeType::Map);
    for (const auto& [k, v] : value.cast<py::dict>()) {
      if (!py::isinstance<py::str>(k)) {
        throw ConfigError("key '" + path + "': the keys of a section are texts, not " +
                          py::repr(k).cast<std::string>());
      }
      const std::string name = k.cast<std::string>();
      map[name] = ToNode(v, path.empty() ? name : path + "." + name);
    }
    return map;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    YAML::Node sequence(YAML::NodeType::Sequence);
    std::size_t i = 0;
    for (const py::handle item : value) {
      sequence.push_back(ToNode(item, path + "[" + std::to_string(i++) + "]"));
    }
    return sequence;
  }
  throw ConfigError("key '" + path + "': value " + py::repr(value).cast<std::string>() +
                    " is not a number, text, bool, list or dict");
}

}  // namespace mpcal::python
