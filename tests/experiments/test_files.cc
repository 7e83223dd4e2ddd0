// SPDX-License-Identifier: BSD-3-Clause
#include "tests/experiments/test_files.h"

#include <unistd.h>

#include <fstream>
#include <sstream>
#include <system_error>
#include <utility>

namespace mpcal::experiments::testing {

std::string Concat(std::initializer_list<std::string_view> parts) {
  std::string text;
  for (const std::string_view part : parts) text.append(part);
  return text;
}

std::string LogGyroscopeYaml(std::string_view method) {
  return Concat({"gyroscope:\n  method: ", method,
                 "\n  turntable_rate_dps: 30.0\n"
                 "  scale_factor: [0.002, 0.003, -0.002]\n"
                 "  bias_dps: [0.3, -0.2, 0.1]\n"
                 "  nonorthogonality_deg: [0.03, 0.05, -0.04]\n"
                 "  noise: { white_sigma_dps: 0.60 }\n"});
}

std::string Table1Header(std::string_view name, int trials, int seed) {
  return Concat({"study: monte_carlo\nname: ", name, "\ntrials: ", std::to_string(trials),
                 "\nseed: ", std::to_string(seed),
                 "\nnoise_generation: aggregate\npositions: cube26\n"
                 "samples_per_position: 4100\nsample_rate_hz: 819.2\n"});
}

std::vector<std::string> EveryStudyKind(std::string_view header, int trials) {
  const std::string n = std::to_string(trials);
  const std::string twice = std::to_string(2 * trials);
  return {
      Concat({"study: monte_carlo\npositions: cube26\nsamples_per_position: 4100\n"
              "trials: ",
              twice, header, kAccelerometerYaml, kGyroscopeYaml}),
      Concat({"study: sample_size_sweep\npositions: cube26\n"
              "samples_per_position: [100, 1000]\ntrials_at_samples_per_position: [100]\n"
              "trials: ",
              n, header, kAccelerometerYaml}),
      Concat({"study: position_sets\npositions: [cube26, cube14]\n"
              "samples_per_position: 4100\ntrials: ",
              n, header, kGyroscopeYaml}),
      Concat({"study: parameter_sweep\npositions: cube26\nsamples_per_position: 4100\n"
              "sweep:\n  keys: [accelerometer.rig.pose_error_deg]\n  values: [0, 0.1]\n"
              "  methods: [mspm, mpm]\ntrials: ",
              n, header, kAccelerometerYaml}),
  };
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream s(text);
  for (std::string line; std::getline(s, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> CsvCells(const std::string& line) {
  std::vector<std::string> cells;
  std::istringstream s(line);
  for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

TempDir::TempDir(std::filesystem::path path) : path_(std::move(path)) {
  std::filesystem::remove_all(path_);
}

TempDir::~TempDir() {
  std::error_code ignored;  // a destructor must not throw; a leftover is harmless
  std::filesystem::remove_all(path_, ignored);
}

TempDir FreshTempDir(std::string_view name) {
  std::ostringstream leaf;
  leaf << "mpcal_" << name << '_' << ::getpid();
  return TempDir(std::filesystem::temp_directory_path() / leaf.str());
}

std::filesystem::path SparseFile(const std::filesystem::path& path) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path).close();
  std::filesystem::resize_file(path, std::uintmax_t{2} << 30);
  return path;
}

}  // namespace mpcal::experiments::testing
