# SPDX-License-Identifier: BSD-3-Clause
# mpcal::commands: one file per subcommand of the CLI, Args -> Run(Args); internal/:
# what the subcommands share and nothing else includes (tests/layering_test.cmake).
add_library(mpcal_commands
  allan_command.cc
  apply_command.cc
  calibrate_command.cc
  calibrate_imu_command.cc
  calibration_study.cc
  imu_calibration_study.cc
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
# Compiled in batches of 8 files, one translation unit each: every file includes
# CLI11, whose headers compile to code in each unit that includes them (~5 s of CPU a
# file), so one batch of 8 took 24 s where its files alone took 95 s. Two files of one
# batch must share no file-local name (anonymous namespace, static): the second would
# not compile, or silently join the first's overloads; simulate_log_command.cc has an
# Options() as run_command.cc has, and compiles alone. So does run_command.cc, the one
# file that calls the cluster's JoinMpiJob: the Python module links the library
# without a cluster, and a batch holding run_command.cc would leave that call
# unresolved in the module whenever the module used any other file of the batch.
set_target_properties(mpcal_commands PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
set_source_files_properties(simulate_log_command.cc run_command.cc PROPERTIES
  SKIP_UNITY_BUILD_INCLUSION ON)
target_include_directories(mpcal_commands PUBLIC ${PROJECT_SOURCE_DIR})
# Where the binary finds the shipped studies and tables: the install's path from its
# bin/ to share/mpcal/ (shipped_files.h; top-level CMakeLists.txt).
target_compile_definitions(mpcal_commands PRIVATE
  MPCAL_SHIPPED_FROM_BINARY="${MPCAL_SHIPPED_FROM_BINARY}")
target_link_libraries(mpcal_commands PUBLIC mpcal::studies mpcal::cluster mpcal::calibration mpcal::logs mpcal::output
  mpcal::config CLI11::CLI11 OpenMP::OpenMP_CXX)
