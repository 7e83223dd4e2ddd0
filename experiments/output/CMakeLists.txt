# SPDX-License-Identifier: BSD-3-Clause
# mpcal::output: summary rows, CSV, Markdown, the trials file, the
# progress bar, checkpoint.json and the build's provenance.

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

add_library(mpcal_output
  checkpoint_file.cc
  crlb_table.cc
  fixture_table.cc
  navigation_table.cc
  output_folder.cc
  point_cells.cc
  progress.cc
  report.cc
  shard_file.cc
  summary.cc
  trials_csv.cc
  ${MPCAL_BUILD_INFO_CC}
)
add_dependencies(mpcal_output mpcal_build_info)
add_library(mpcal::output ALIAS mpcal_output)
mpcal_unity(mpcal_output EXCLUDE shard_file.cc)
target_include_directories(mpcal_output PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mpcal_output
  PUBLIC mpcal::engine mpcal::config nlohmann_json::nlohmann_json
  PRIVATE Boost::headers)
