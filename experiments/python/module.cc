// SPDX-License-Identifier: BSD-3-Clause
// `import mpcal`: the Python module's entry (mpcal/_mpcal), the bindings of
// py_study.cc, py_calibration.cc, py_design.cc and py_plan.cc.

#include "experiments/python/py_common.h"

PYBIND11_MODULE(_mpcal, m) {
  m.doc() =
      "The compiled part of mpcal: the study as a value, its bound and its Monte "
      "Carlo run, the calibration of a log, the design search and the simulated "
      "log, by the libraries the mpcal CLI links. Import `mpcal`, not this.";
  mpcal::python::RegisterErrors(m);
  mpcal::python::BindStudy(m);
  mpcal::python::BindRunResult(m);
  mpcal::python::BindCalibration(m);
  mpcal::python::BindDesign(m);
  mpcal::python::BindPlan(m);
}
