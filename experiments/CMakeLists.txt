# mpcal::experiments: studies, the Monte Carlo engine, config and reports; the CLI.

# build_info.cc is regenerated at every build so the manifest's git revision is
# the binary's.
set(MPCAL_BUILD_INFO_CC ${CMAKE_CURRENT_BINARY_DIR}/build_info.cc)
add_custom_target(mpcal_build_info
  COMMAND ${CMAKE_COMMAND}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/build_info.cc.in
    -DOUTPUT=${MPCAL_BUILD_INFO_CC}
    -DPROJECT_VERSION=${PROJECT_VERSION}
    -DCMAKE_CXX_COMPILER_ID=${CMAKE_CXX_COMPILER_ID}
    -DCMAKE_CXX_COMPILER_VERSION=${CMAKE_CXX_COMPILER_VERSION}
    -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/write_build_info.cmake
  BYPRODUCTS ${MPCAL_BUILD_INFO_CC}
  COMMENT "Recording the git revision")

find_package(Boost 1.74 REQUIRED)  # header-only Boost.Math: t, chi-square, F quantiles

add_library(mpcal_experiments
  accumulator.cc
  allan_command.cc
  checkpoint.cc
  config_yaml.cc
  design_command.cc
  fit_table.cc
  monte_carlo.cc
  output_files.cc
  parameter_table.cc
  parameter_sweep.cc
  position_sets_study.cc
  progress.cc
  published_table.cc
  report.cc
  run_study.cc
  sample_size_sweep.cc
  study_config.cc
  study_points.cc
  summary.cc
  ${MPCAL_BUILD_INFO_CC}
)
add_dependencies(mpcal_experiments mpcal_build_info)
add_library(mpcal::experiments ALIAS mpcal_experiments)
target_include_directories(mpcal_experiments PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mpcal_experiments
  PUBLIC mpcal::sim mpcal::estimators yaml-cpp nlohmann_json::nlohmann_json
         OpenMP::OpenMP_CXX
  PRIVATE Boost::headers)

add_executable(mpcal main.cc)
target_link_libraries(mpcal PRIVATE mpcal::experiments CLI11::CLI11)
target_compile_definitions(mpcal PRIVATE MPCAL_VERSION="${PROJECT_VERSION}")
