// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// mpcal.Study: a study as a value (experiments/config/study_config.h) with the
// place it came from, for messages and for the files a run refuses to write over.

#include <pybind11/pybind11.h>

#include <string>

#include "experiments/config/study_config.h"

namespace mpcal::python {

struct PyStudy {
  experiments::StudyConfig config;
  std::string source;  // the study file, or "Study.from_dict": the start of messages
  std::string path;    // the study file; "" when built from a dict
};

// The run of `study` in memory, or into `out` (a folder, as `mpcal run --out`), on
// a worker thread while the calling thread waits without the GIL and polls for
// signals: a KeyboardInterrupt sets the engine's stop flag, waits for the worker to
// end (within a block of trials) and propagates. Returns mpcal.RunResult.
pybind11::object RunStudyFromPython(const PyStudy& study, pybind11::object trials,
                                    pybind11::object threads, bool progress,
                                    pybind11::object out);

}  // namespace mpcal::python
