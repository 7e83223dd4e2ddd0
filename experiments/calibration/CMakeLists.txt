# mpcal::calibration: the calibration of a recorded log by the estimators, its
# calibration.json and its report. Depends on estimators/, config/, output/ and logs/,
# never on sim/: what it fits from a log must not know a simulated truth.
add_library(mpcal_calibration
  apply_calibration.cc
  calibration_file.cc
  calibration_report.cc
  drift_weight.cc
  imu_calibration.cc
  log_calibration.cc
  log_units.cc
  nominal_scale.cc
)
add_library(mpcal::calibration ALIAS mpcal_calibration)
target_include_directories(mpcal_calibration PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mpcal_calibration PUBLIC mpcal::logs mpcal::output mpcal::config
  nlohmann_json::nlohmann_json)
