# SPDX-License-Identifier: BSD-3-Clause
include(GoogleTest)

# mpcal_add_test(NAME [UNITY] LIBS <libraries> SOURCES <files> [LABELS <labels>]
#                [UNITY_EXCLUDE <files>])
# Label `statistical`: Monte Carlo coverage checks of hundreds of seeds, run in the
# Release suite and left out of the sanitizer one (CMakePresets.json), where they
# would take most of CI's time and check nothing the Release run does not.
# UNITY compiles the program's sources in batches of 8, one translation unit each:
# gtest, Eigen and the headers under test are parsed and instantiated once a batch,
# which cuts the compile's CPU time by 40-55 % (the 18 files of calibration_tests,
# base_tests and gyro_misfit_tests: 100 s alone, 44 s in 4 units). Two files of one
# unit must share no file-local name (anonymous namespace, static, constant): the
# names would collide, or one file's helper silently join another's overloads.
# UNITY_EXCLUDE lists the files that compile alone because they share such a name.
function(mpcal_add_test name)
  cmake_parse_arguments(ARG "UNITY" "" "LIBS;SOURCES;LABELS;UNITY_EXCLUDE" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  if(ARG_UNITY)
    set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
    set_source_files_properties(${ARG_UNITY_EXCLUDE} PROPERTIES
      SKIP_UNITY_BUILD_INCLUSION ON)
  endif()
  if(ARG_LABELS)
    # A statistical suite's tests take up to half a minute each: a COST starts them
    # first where ctest has no timings of its own yet (a fresh clone), rather than
    # last, one core running the slowest while the other waits.
    set(cost "")
    if("statistical" IN_LIST ARG_LABELS)
      set(cost COST 20)
    endif()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
      PROPERTIES LABELS "${ARG_LABELS}" ${cost})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

add_subdirectory(estimators)
add_subdirectory(sim)
add_subdirectory(experiments)
add_subdirectory(scripts)
if(TARGET mpcal_python)
  add_subdirectory(python)
endif()
# The installed tree is the Release build's: the sanitizer tree's libraries want the
# sanitizer runtime in whatever links them, which a lab's program does not have.
if(NOT MPCAL_BUILD_FUZZERS)
  add_subdirectory(package)
endif()

# No include points up the layers (tests/layering_test.cmake); and the check itself
# rejects a fixture tree whose lowest layer includes from the top.
add_test(NAME layering
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.cmake)
add_test(NAME layering_rejects_an_upward_include
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/layering_fixture
          -DMIN_FILES=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.cmake)
set_tests_properties(layering_rejects_an_upward_include PROPERTIES
  PASS_REGULAR_EXPRESSION "reaches_up.h \\(estimators\\) includes")
# ... and a header that includes another folder's internal/ header, while the folder's
# own files may (fine.h).
add_test(NAME layering_rejects_an_internal_header_of_another_folder
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/layering_fixture
          -DMIN_FILES=2 -P ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.cmake)
set_tests_properties(layering_rejects_an_internal_header_of_another_folder PROPERTIES
  PASS_REGULAR_EXPRESSION "peeks_inside.h \\(studies\\) includes \"experiments/config/internal/hidden.h\", internal to experiments/config/"
  FAIL_REGULAR_EXPRESSION "fine.h")

# What each library links, transitively (tests/link_sets.cmake), checked against
# what it may not (tests/link_sets_test.cmake); and the check rejects a fixture in
# which logs/ links the simulator.
include(${CMAKE_CURRENT_SOURCE_DIR}/link_sets.cmake)
set(mpcal_link_sets_file ${CMAKE_CURRENT_BINARY_DIR}/link_sets.cmake)
mpcal_write_link_sets(${mpcal_link_sets_file} mpcal_base mpcal_estimators mpcal_sim
  mpcal_config mpcal_navigation mpcal_engine mpcal_output mpcal_logs mpcal_calibration
  mpcal_studies mpcal_cluster mpcal_commands)
add_test(NAME link_sets
  COMMAND ${CMAKE_COMMAND} -DLINK_SETS=${mpcal_link_sets_file}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/link_sets_test.cmake)
add_test(NAME link_sets_rejects_a_forbidden_link
  COMMAND ${CMAKE_COMMAND}
          -DLINK_SETS=${CMAKE_CURRENT_SOURCE_DIR}/link_sets_fixture/logs_links_sim.cmake
          -P ${CMAKE_CURRENT_SOURCE_DIR}/link_sets_test.cmake)
set_tests_properties(link_sets_rejects_a_forbidden_link PROPERTIES
  PASS_REGULAR_EXPRESSION "mpcal_logs links mpcal_sim")

# Every source file carries the licence's SPDX line (scripts/spdx-check: C++, CMake,
# scripts, Python, the shipped study files), also those added later; and the check
# names a file without it.
add_test(NAME spdx_lines
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/spdx-check ${PROJECT_SOURCE_DIR})
add_test(NAME spdx_check_names_a_file_without_the_line
  COMMAND bash -c [[
    dir=$(mktemp -d) && trap 'rm -rf "$dir"' EXIT && cd "$dir" && git init -q &&
    printf '// SPDX-License-Identifier: BSD-3-Clause\nint a;\n' >good.cc &&
    printf '#!/bin/sh\necho\n' >tool && printf 'int b;\n' >bad.h &&
    printf 'x: 1\n' >other.yaml && git add . && /usr/bin/python3 "$0" "$dir"
  ]] ${PROJECT_SOURCE_DIR}/scripts/spdx-check)
set_tests_properties(spdx_check_names_a_file_without_the_line PROPERTIES
  PASS_REGULAR_EXPRESSION "2 source files lack[^\n]*\n  bad.h\n  tool\n"
  FAIL_REGULAR_EXPRESSION "good.cc|other.yaml")
