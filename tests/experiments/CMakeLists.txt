# SPDX-License-Identifier: BSD-3-Clause
# One test program per sub-folder of experiments/, mirroring it; the shared helpers
# (study snippets, temporary folders, reading files, replaying fuzz inputs) are a
# small library.
add_library(mpcal_experiments_test_files STATIC fuzz_inputs.cc test_files.cc)
target_include_directories(mpcal_experiments_test_files PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mpcal_experiments_test_files PUBLIC GTest::gtest)
target_compile_definitions(mpcal_experiments_test_files PUBLIC
  MPCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

mpcal_add_test(config_tests UNITY
  LIBS mpcal::config mpcal_experiments_test_files
  SOURCES
    config/config_yaml_test.cc
    config/fuzz_regressions_test.cc
    config/schema_docs_test.cc
    config/study_config_counts_test.cc
    config/study_config_test.cc
    config/study_value_test.cc
  UNITY_EXCLUDE
    config/study_config_counts_test.cc
    config/study_value_test.cc
)
mpcal_add_test(engine_tests UNITY
  LIBS mpcal::engine mpcal_experiments_test_files
  SOURCES
    engine/accumulator_test.cc
    engine/block_batch_test.cc
    engine/block_codec_test.cc
    engine/block_engine_test.cc
    engine/internal/bit_runs_test.cc
    engine/internal/sketch_codec_test.cc
    engine/population_test.cc
    engine/quantile_sketch_test.cc
  UNITY_EXCLUDE
    engine/block_batch_test.cc
    engine/internal/bit_runs_test.cc
    engine/internal/sketch_codec_test.cc
)
# The budget and the strapdown against each other; its own program, as it counts
# the C allocator's calls (the trial loop must not allocate).
mpcal_add_test(navigation_tests
  LIBS mpcal::navigation
  SOURCES navigation/navigation_error_test.cc
)
# 400 trials of the integration method, each a whole raw log: a statistical test.
mpcal_add_test(integration_trial_tests
  LIBS mpcal::engine
  SOURCES engine/integration_trial_test.cc
  LABELS statistical
)
mpcal_add_test(known_angle_trial_tests
  LIBS mpcal::engine
  SOURCES engine/known_angle_trial_test.cc
  LABELS statistical
)
mpcal_add_test(output_tests UNITY
  LIBS mpcal::output mpcal_experiments_test_files
  SOURCES
    output/checkpoint_file_fuzz_inputs_test.cc
    output/checkpoint_file_test.cc
    output/output_folder_test.cc
    output/shard_file_fuzz_inputs_test.cc
    output/summary_test.cc
    output/trials_csv_test.cc
  UNITY_EXCLUDE
    output/checkpoint_file_test.cc
)
# The generated logs of the readers' and the calibration's tests, compiled once.
add_library(mpcal_synthetic_log STATIC logs/synthetic_log.cc)
target_include_directories(mpcal_synthetic_log PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mpcal_synthetic_log PUBLIC Eigen3::Eigen)
# allan_test draws noise with sim/, and the positions CSV reader (sim/) shares a fuzz
# target with the user intervals; the tests of the readers and detectors generate
# their logs themselves (logs/synthetic_log.h), as the library may not use sim/.
mpcal_add_test(logs_tests UNITY
  LIBS mpcal::logs mpcal::sim mpcal_experiments_test_files mpcal_synthetic_log
  SOURCES
    logs/allan_fit_test.cc
    logs/allan_test.cc
    logs/positions_intervals_csv_fuzz_inputs_test.cc
    logs/recorded_motion_fuzz_inputs_test.cc
    logs/imucal_sections_fuzz_inputs_test.cc
    logs/imucal_sections_test.cc
    logs/log_alignment_test.cc
    logs/recorded_log_formats_test.cc
    logs/recorded_log_fuzz_inputs_test.cc
    logs/recorded_log_test.cc
    logs/sample_index_test.cc
    logs/static_intervals_test.cc
    logs/user_intervals_test.cc
  UNITY_EXCLUDE
    logs/imucal_sections_test.cc
    logs/static_intervals_test.cc
    logs/allan_fit_test.cc
    logs/sample_index_test.cc
    logs/recorded_log_test.cc
)
mpcal_add_test(studies_tests UNITY
  LIBS mpcal::studies mpcal_experiments_test_files
  SOURCES
    studies/fit_table_test.cc
    studies/known_angle_study_test.cc
    studies/manifest_test.cc
    studies/monte_carlo_study_test.cc
    studies/parameter_sweep_test.cc
    studies/plan_handheld_test.cc
    studies/plan_methods_test.cc
    studies/plan_search_test.cc
    studies/plan_target_test.cc
    studies/population_study_test.cc
    studies/position_sets_test.cc
    studies/previous_release_test.cc
    studies/sample_size_sweep_test.cc
    studies/sensor_setup_test.cc
    studies/point_runner_test.cc
    studies/study_order_test.cc
    studies/study_shard_test.cc
    studies/study_tables_test.cc
  UNITY_EXCLUDE
    studies/known_angle_study_test.cc
    studies/point_runner_test.cc
    studies/manifest_test.cc
    studies/plan_handheld_test.cc
    studies/plan_methods_test.cc
    studies/plan_search_test.cc
    studies/monte_carlo_study_test.cc
    studies/study_tables_test.cc
    studies/previous_release_test.cc
    studies/position_sets_test.cc
)
mpcal_add_test(cluster_tests
  LIBS mpcal::cluster_alone
  SOURCES cluster/launch_test.cc
)
# mpirun -n 1, 2, 3, 16 of mpcal-mpi against one process, a killed rank, a bad study
# (a script: the ranks are processes of the launcher's).
if(MPCAL_WITH_MPI)
  add_test(NAME mpi_jobs
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/mpi_jobs_test.sh
            $<TARGET_FILE:mpcal-mpi> ${MPIEXEC_EXECUTABLE} ${PROJECT_SOURCE_DIR})
  # ~35 s, the longest test: COST starts it first on a fresh clone (tests/CMakeLists.txt).
  set_tests_properties(mpi_jobs PROPERTIES TIMEOUT 900 COST 35)
  # README's Slurm blocks on a one-node cluster of this machine's (label slurm).
  add_test(NAME slurm
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster/slurm_test.sh
            $<TARGET_FILE:mpcal> ${PROJECT_SOURCE_DIR})
  set_tests_properties(slurm PROPERTIES TIMEOUT 900 LABELS slurm SKIP_RETURN_CODE 77
                       RUN_SERIAL TRUE)
endif()
# The calibration layer is tested on the logs of `mpcal simulate-log` (a command), as
# `mpcal calibrate` reads them: a small library of that simulation and its truth.
add_library(mpcal_simulated_calibration STATIC calibration/simulated_calibration.cc)
target_link_libraries(mpcal_simulated_calibration PUBLIC mpcal::experiments
  mpcal_experiments_test_files)
mpcal_add_test(calibration_tests UNITY
  LIBS mpcal_simulated_calibration mpcal_synthetic_log
  SOURCES
    calibration/apply_calibration_test.cc
    calibration/drift_weight_test.cc
    calibration/imu_calibration_test.cc
    calibration/imucal_file_fuzz_inputs_test.cc
    calibration/imucal_file_test.cc
    calibration/calibration_file_fuzz_inputs_test.cc
    calibration/calibration_request_test.cc
    calibration/log_calibration_test.cc
    calibration/log_checks_test.cc
    calibration/nominal_scale_test.cc
)
# 200 seeds of simulate-log and calibrate each for two sensors; Student's t quantiles
# from Boost.Math (header-only).
find_package(Boost 1.74 REQUIRED)
# Short simulated handheld logs with each misfit of a real IMU, calibrated by the
# library directly (no simulate-log text): the gyroscope's bias source and its
# clipped motions. Statistical: the coverage tests calibrate 200 logs each (27 s in
# Release, 4 min for one of them under the sanitizers), so they run in Release only,
# with the rail and bias-fixing checks beside them; the sanitizer stage still runs
# the clipped-motion path through calibrate (CalibrateImuRests).
mpcal_add_test(gyro_misfit_tests UNITY
  LIBS mpcal::calibration mpcal::sim
  SOURCES
    calibration/gyro_bias_source_test.cc
    calibration/gyro_earth_rate_test.cc
    calibration/gyro_saturation_test.cc
  LABELS statistical
)
mpcal_add_test(calibration_coverage_tests
  LIBS mpcal_simulated_calibration Boost::headers
  SOURCES calibration/calibration_coverage_test.cc
  LABELS statistical
)
mpcal_add_test(commands_tests UNITY
  LIBS mpcal::experiments mpcal_simulated_calibration mpcal_experiments_test_files
  SOURCES
    commands/allan_command_test.cc
    commands/apply_command_test.cc
    commands/calibrate_command_test.cc
    commands/calibrate_formats_test.cc
    commands/calibrate_imu_prediction_test.cc
    commands/calibrate_imu_rests_test.cc
    commands/calibrate_log_checks_test.cc
    commands/calibrate_outputs_test.cc
    commands/cli_test.cc
    commands/crlb_command_test.cc
    commands/design_command_test.cc
    commands/mounting_rotation_session_test.cc
    commands/mpcal_binary.cc
    commands/no_default_out_test.cc
    commands/out_of_memory_test.cc
    commands/output_safety_test.cc
    commands/plan_command_test.cc
    commands/resume_test.cc
    commands/unknown_names_test.cc
    commands/shipped_files_test.cc
    commands/known_angle_session_test.cc
    commands/six_face_session_test.cc
    commands/user_messages_test.cc
  UNITY_EXCLUDE
    commands/allan_command_test.cc
    commands/known_angle_session_test.cc
    commands/mounting_rotation_session_test.cc
    commands/unknown_names_test.cc
    commands/no_default_out_test.cc
    commands/calibrate_imu_rests_test.cc
    commands/calibrate_outputs_test.cc
    commands/output_safety_test.cc
)
# The tests of what a user sees run the mpcal binary as a child process.
add_dependencies(commands_tests mpcal)
target_compile_definitions(commands_tests PRIVATE MPCAL_BINARY="$<TARGET_FILE:mpcal>")
