# SPDX-License-Identifier: BSD-3-Clause
# mpcal::commands: one file per subcommand of the CLI, Args -> Run(Args); internal/:
# what the subcommands share and nothing else includes (tests/layering_test.cmake).
add_library(mpcal_commands
  allan_command.cc
  apply_command.cc
  calibrate_command.cc
  calibrate_imu_command.cc
  calibration_study.cc
  cli.cc
  crlb_command.cc
  design_command.cc
  fit_table_command.cc
  internal/log_input.cc
  internal/noise_figures.cc
  merge_command.cc
  order_command.cc
  plan_command.cc
  run_command.cc
  shipped_files.cc
  simulate_log_command.cc
)
add_library(mpcal::commands ALIAS mpcal_commands)
target_include_directories(mpcal_commands PUBLIC ${PROJECT_SOURCE_DIR})
# Where the binary finds the shipped studies and tables: the install's path from its
# bin/ to share/mpcal/ (shipped_files.h; top-level CMakeLists.txt).
target_compile_definitions(mpcal_commands PRIVATE
  MPCAL_SHIPPED_FROM_BINARY="${MPCAL_SHIPPED_FROM_BINARY}")
target_link_libraries(mpcal_commands PUBLIC mpcal::studies mpcal::cluster mpcal::calibration mpcal::logs mpcal::output
  mpcal::config CLI11::CLI11 OpenMP::OpenMP_CXX)
