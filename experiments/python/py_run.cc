// SPDX-License-Identifier: BSD-3-Clause
// Study.run: the study runner of `mpcal run` (experiments/studies/run_study.h) on a
// worker thread, with the calling thread waiting for it without the GIL and
// checking for signals ten times a second; the result's tables are the files the
// run wrote (in memory, or also into `out`), as the CLI writes them.

#include <omp.h>
#include <pybind11/stl.h>

#include <chrono>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "experiments/commands/cli.h"
#include "experiments/config/key_error.h"
#include "experiments/config/study_patch.h"
#include "experiments/python/py_common.h"
#include "experiments/python/py_study.h"
#include "experiments/studies/run_study.h"

namespace mpcal::python {
namespace {

using experiments::RunStudyOptions;
using experiments::StudyConfig;
using experiments::StudyRun;

// What Python gets of a run: its files by name, the tables among them parsed, and
// its counts.
struct PyRunResult {
  std::map<std::string, std::string> files;
  experiments::RunStudyOutcome outcome;

  py::object TableOf(const std::string& name) const {
    const auto it = files.find(name);
    return it == files.end() ? py::none() : Table(it->second);
  }
};

StudyConfig WithTrials(const PyStudy& study, const py::object& trials) {
  if (trials.is_none()) return study.config;
  try {
    return experiments::Patched(
        study.config,
        {{.key = "trials", .value = trials.cast<std::int64_t>(), .origin = "trials"}});
  } catch (const py::cast_error&) {
    throw ConfigError("run(trials=" + py::repr(trials).cast<std::string>() +
                      "): must be an integer");
  } catch (const experiments::KeyError& e) {
    throw ConfigError(study.source + ": run(trials=" +
                      py::repr(trials).cast<std::string>() + "): " + e.what());
  }
}

int ThreadsOf(const py::object& threads) {
  if (threads.is_none()) return omp_get_max_threads();
  constexpr int kMaxThreads = 1024;  // as --threads
  const auto fail = [&] {
    throw ConfigError("run(threads=" + py::repr(threads).cast<std::string>() +
                      "): must be an integer in [1, " + std::to_string(kMaxThreads) +
                      "]");
  };
  if (!py::isinstance<py::int_>(threads) || py::isinstance<py::bool_>(threads)) fail();
  const auto n = threads.cast<long long>();
  if (n < 1 || n > kMaxThreads) fail();
  return static_cast<int>(n);
}

// The worker's end: its run, or the error as the CLI would report it (a ConfigError
// as it is; any other with what the run was doing, estimators/base/activity.h).
struct WorkerEnd {
  std::optional<StudyRun> run;
  std::exception_ptr config_error;
  std::optional<std::string> failure;
};

WorkerEnd RunOnWorker(const StudyConfig& config, const RunStudyOptions& options) {
  WorkerEnd end;
  try {
    end.run = experiments::RunStudy(config, options);
  } catch (const ConfigError&) {
    end.config_error = std::current_exception();
  } catch (...) {
    end.failure =
        experiments::DescribeFailure(std::current_exception(), options.command_line)
            .message;
  }
  return end;
}

// Runs on a worker while this thread, without the GIL, wakes every 0.1 s to let
// Python handle its signals; a handler's exception (KeyboardInterrupt) stops the
// run and, once the worker has ended, propagates.
StudyRun RunInterruptibly(const StudyConfig& config, RunStudyOptions options) {
  std::atomic<bool> stop{false};
  options.stop = &stop;
  std::mutex mutex;
  std::condition_variable ended;
  bool done = false;
  bool interrupted = false;
  WorkerEnd end;
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      WorkerEnd e = RunOnWorker(config, options);
      const std::lock_guard lock(mutex);
      end = std::move(e);
      done = true;
      ended.notify_one();
    });
    std::unique_lock lock(mutex);
    while (!ended.wait_for(lock, std::chrono::milliseconds(100), [&] { return done; })) {
      lock.unlock();
      {
        py::gil_scoped_acquire acquire;
        interrupted = PyErr_CheckSignals() != 0;
      }
      lock.lock();
      if (interrupted) {
        stop = true;
        ended.wait(lock, [&] { return done; });
        break;
      }
    }
    lock.unlock();
    worker.join();
  }
  if (interrupted) throw py::error_already_set();
  if (end.config_error) std::rethrow_exception(end.config_error);
  if (end.failure) throw std::runtime_error(*end.failure);
  return std::move(*end.run);
}

// A run into a folder streams trials.csv there rather than keeping it: read back.
void AddStreamedTrials(const std::filesystem::path& dir,
                       std::map<std::string, std::string>& files) {
  if (dir.empty() || !std::filesystem::exists(dir / "trials.csv")) return;
  std::ifstream in(dir / "trials.csv", std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  files["trials.csv"] = text.str();
}

}  // namespace

py::object RunStudyFromPython(const PyStudy& study, py::object trials, py::object threads,
                              bool progress, py::object out) {
  const StudyConfig config = WithTrials(study, trials);
  RunStudyOptions options;
  options.threads = ThreadsOf(threads);
  if (!out.is_none()) {
    options.out_dir = py::str(py::module_::import("os").attr("fspath")(out));
  }
  options.study_source = study.path;
  options.command_line = "mpcal Python module: Study(" + study.source + ").run()";
  options.study_command = options.command_line;
  std::optional<experiments::ProgressBar> bar;
  options.on_progress =
      experiments::TrialsProgress(progress && experiments::StderrIsTerminal(), bar);
  StudyRun run = RunInterruptibly(config, options);
  bar.reset();
  AddStreamedTrials(options.out_dir, run.files);
  return py::cast(PyRunResult{std::move(run.files), run.outcome});
}

void BindRunResult(py::module_& m) {
  py::class_<PyRunResult>(m, "RunResult",
                          "What Study.run computed: the tables `mpcal run` writes, with "
                          "the same columns and values.")
      .def_property_readonly(
          "summary", [](const PyRunResult& r) { return r.TableOf("summary.csv"); },
          "summary.csv: one row per sensor, parameter and axis (and point of a "
          "multi-point study): Monte Carlo statistics against the bound.")
      .def_property_readonly(
          "navigation", [](const PyRunResult& r) { return r.TableOf("navigation.csv"); },
          "navigation.csv, when the study has a `navigation` section; else None.")
      .def_property_readonly(
          "trials", [](const PyRunResult& r) { return r.TableOf("trials.csv"); },
          "trials.csv: every fit, when the study keeps them (write_trials: true, or "
          "a sample_size_sweep's trials_at_samples_per_position); else None.")
      .def_property_readonly(
          "report",
          [](const PyRunResult& r) -> py::object {
            const auto it = r.files.find("report.md");
            if (it == r.files.end()) return py::none();
            return py::str(it->second);
          },
          "report.md, as text (None when no point of the study completed).")
      .def_readonly("files", &PyRunResult::files,
                    "Every file of the run by name (summary.csv, report.md, "
                    "manifest.json, ...), as text.")
      .def_property_readonly(
          "trials_done", [](const PyRunResult& r) { return r.outcome.trials_done; },
          "Trials run, over every point.")
      .def_property_readonly(
          "failed_fits", [](const PyRunResult& r) { return r.outcome.failed_fits; },
          "Fits that failed (counted, never in a statistic).")
      .def_property_readonly(
          "wall_seconds", [](const PyRunResult& r) { return r.outcome.wall_seconds; },
          "How long the run took [s].");
}

}  // namespace mpcal::python
