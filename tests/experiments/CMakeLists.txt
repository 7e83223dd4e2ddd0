mpcal_add_test(experiments_tests
  LIBS mpcal::experiments
  SOURCES
    accumulator_test.cc
    block_engine_test.cc
    crlb_command_test.cc
    fit_table_test.cc
    fuzz_regressions_test.cc
    parameter_sweep_test.cc
    position_sets_test.cc
    resume_test.cc
    run_study_test.cc
    sample_size_sweep_test.cc
    study_config_test.cc
    test_files.cc
)
# The shipped study files (experiments/configs/*.yaml) are read from the source tree.
target_compile_definitions(experiments_tests PRIVATE MPCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# resume_test runs the mpcal binary as a child process.
add_dependencies(experiments_tests mpcal)
target_compile_definitions(experiments_tests PRIVATE MPCAL_BINARY="$<TARGET_FILE:mpcal>")
