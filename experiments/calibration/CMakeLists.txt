# SPDX-License-Identifier: BSD-3-Clause
# mpcal::calibration: the calibration of a recorded log by the estimators, its
# calibration.json and its report. Depends on estimators/ (and the base layer) and
# logs/, never on sim/ or the engine: what it fits from a log must not know a
# simulated truth (tests/link_sets_test.cmake checks what it links).
add_library(mpcal_calibration
  apply_calibration.cc
  calibration_file.cc
  calibration_report.cc
  calibration_request.cc
  drift_weight.cc
  header_units.cc
  gyro_g_sensitivity.cc
  gyro_motions.cc
  gyro_rests.cc
  gyro_saturation.cc
  gyro_time_offset.cc
  identifiability.cc
  imu_calibration.cc
  imucal_file.cc
  interval_checks.cc
  known_angle_calibration.cc
  known_angle_turns.cc
  log_calibration.cc
  log_units.cc
  nominal_scale.cc
)
add_library(mpcal::calibration ALIAS mpcal_calibration)
mpcal_unity(mpcal_calibration EXCLUDE imu_calibration.cc imucal_file.cc)
target_include_directories(mpcal_calibration PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mpcal_calibration PUBLIC mpcal::logs nlohmann_json::nlohmann_json
  PRIVATE Boost::headers)
