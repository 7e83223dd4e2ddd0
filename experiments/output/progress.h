// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A one-line progress bar with rate and ETA on stderr, redrawn at most 10 times a
// second; silent when disabled (stderr not a terminal, or --no-progress).

#include <chrono>
#include <cstdint>
#include <string>

namespace mpcal::experiments {

class ProgressBar {
 public:
  ProgressBar(bool enabled, std::int64_t total, std::string unit);
  ~ProgressBar();  // ends the line if anything was drawn

  void Update(std::int64_t done);

 private:
  void Draw(std::int64_t done, double elapsed_s);

  bool enabled_;
  bool drawn_ = false;
  std::int64_t total_;
  std::string unit_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

// Whether stderr is a terminal.
bool StderrIsTerminal();

}  // namespace mpcal::experiments
