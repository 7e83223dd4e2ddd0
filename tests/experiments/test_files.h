// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Files the experiments tests write and read back: study files built from shared
// sensor sections, a fresh directory for a run's outputs, and reading an output.
// The tests that use them are written inside mpcal::experiments::testing.

#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace mpcal::experiments::testing {

// The accelerometer of [Paper, Table 1] as a study-file section: MPM; SF 5e-4,
// b 2 mg, th 0.05 deg; white noise 4.7 mg (ADIS16354).
inline constexpr char kAccelerometerYaml[] = R"(accelerometer:
  method: mpm
  scale_factor: [5.0e-4, 5.0e-4, 5.0e-4]
  bias_mg: [2.0, 2.0, 2.0]
  nonorthogonality_deg: [0.05, 0.05, 0.05]
  noise: { white_sigma_mg: 4.7 }
)";

// The gyroscope of [Paper, Table 1] on a 30 deg/s turntable, as a study-file section:
// MMPM; SF 3e-4, b 0.05 deg/s, th 0.02 deg; white noise 0.60 deg/s.
inline constexpr char kGyroscopeYaml[] = R"(gyroscope:
  method: mmpm
  turntable_rate_dps: 30.0
  scale_factor: [3.0e-4, 3.0e-4, 3.0e-4]
  bias_dps: [0.05, 0.05, 0.05]
  nonorthogonality_deg: [0.02, 0.02, 0.02]
  noise: { white_sigma_dps: 0.60 }
)";

// The sensors of the simulated recordings (experiments/configs/log_handheld.yaml,
// log_turntable.yaml, log_imu.yaml) as study-file sections: the errors of an
// uncalibrated MEMS part, white noise only. The accelerometer by MPM: SF 0.4 %,
// -0.3 %, 0.6 %; b 12, -8, 20 mg; th 0.08, -0.05, 0.12 deg; 4.7 mg.
inline constexpr char kLogAccelerometerYaml[] = R"(accelerometer:
  method: mpm
  scale_factor: [0.004, -0.003, 0.006]
  bias_mg: [12.0, -8.0, 20.0]
  nonorthogonality_deg: [0.08, -0.05, 0.12]
  noise: { white_sigma_mg: 4.7 }
)";
// The gyroscope by `method` ("mmpm", "mspm", ...) on a 30 deg/s turntable: SF 0.2 %,
// 0.3 %, -0.2 %; b 0.3, -0.2, 0.1 deg/s; th 0.03, 0.05, -0.04 deg; 0.60 deg/s. Keys
// of its own (rig, frame_rotation_deg) may follow.
std::string LogGyroscopeYaml(std::string_view method);

// `parts` one after another: a study file from its header and sections. (It
// appends: operator+ chains on strings trip GCC 12's -Wrestrict.)
std::string Concat(std::initializer_list<std::string_view> parts);

// The lines of a monte_carlo study of [Paper, Table 1]'s design before its sensor
// sections: cube26, 4100 samples a position at 819.2 Hz, aggregate noise; the study
// `name`, `trials` trials from `seed`.
std::string Table1Header(std::string_view name, int trials, int seed);

// A small study of every kind, each after `header` (name, seed, ...): monte_carlo of
// both sensors on cube26 with 2 x `trials` trials; then, with `trials` a point,
// sample_size_sweep of the accelerometer at N = 100 and 1000 keeping the fits at 100,
// position_sets of the gyroscope on cube26 and cube14, and parameter_sweep of the
// accelerometer's pose error (0, 0.1 deg) with MSPM and MPM.
std::vector<std::string> EveryStudyKind(std::string_view header, int trials);

// The bytes of the file at `path` (empty if it cannot be opened).
std::string ReadFile(const std::filesystem::path& path);

// The lines of `text`, without their ends.
std::vector<std::string> Lines(const std::string& text);
// The comma-separated cells of one CSV line (no quoting), a trailing empty one
// included.
std::vector<std::string> CsvCells(const std::string& line);

// The folder <temp>/mpcal_<name>_<pid>, with whatever was there removed (it is not
// created): a place of this process's own for one run's outputs, removed again when
// the TempDir goes out of scope, also when an assertion ends the test early.
class TempDir {
 public:
  explicit TempDir(std::filesystem::path path);
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  operator const std::filesystem::path&() const { return path_; }  // NOLINT
  std::string string() const { return path_.string(); }
  template <typename T>
  std::filesystem::path operator/(const T& leaf) const {
    return path_ / leaf;
  }

 private:
  std::filesystem::path path_;
};
TempDir FreshTempDir(std::string_view name);

// A sparse file of 2 GiB of zeros at `path` (its folder is made): costs no disk, and a
// reader that reads it whole costs 2 GiB of memory; each reader must refuse it at once.
std::filesystem::path SparseFile(const std::filesystem::path& path);

}  // namespace mpcal::experiments::testing
