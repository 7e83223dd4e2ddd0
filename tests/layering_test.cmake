# SPDX-License-Identifier: BSD-3-Clause
# The direction of the dependencies, checked on the sources: every project include
# ("estimators/...", "sim/...", "experiments/<folder>/...") of a file must be in the
# list its folder may use, and a header under <folder>/internal/ is that folder's
# own: only the files under <folder>/ include it. The libraries' CMake targets make the same direction
# (a folder links only the ones below it); this check also catches a header that
# reaches up a layer through an include path the build happens to provide.
# Benchmarks (*/bench/) are programs, not part of a library, and are not checked.
#
#   cmake -DSOURCE_DIR=<repo> [-DMIN_FILES=n] -P tests/layering_test.cmake
cmake_minimum_required(VERSION 3.25)

set(allowed_base "estimators/base")
# estimators/internal/: headers the estimators share among their folders, for no one
# above (the tests excepted, which are not checked here).
set(allowed_estimators "estimators/base;estimators;estimators/internal")
set(allowed_sim "estimators/base;estimators;sim")
set(allowed_config "estimators/base;estimators;sim;experiments/config")
set(allowed_navigation "estimators/base;estimators;sim;experiments/navigation")
set(allowed_engine "estimators/base;estimators;sim;experiments/navigation;experiments/engine")
set(allowed_output
  "estimators/base;estimators;sim;experiments/config;experiments/navigation;experiments/engine;experiments/output")
set(allowed_logs "estimators/base;estimators;experiments/logs")
set(allowed_calibration
  "estimators/base;estimators;experiments/logs;experiments/calibration")
set(allowed_studies
  "estimators/base;estimators;sim;experiments/config;experiments/navigation;experiments/engine;experiments/output;experiments/studies")
set(allowed_cluster
  "estimators/base;estimators;sim;experiments/config;experiments/navigation;experiments/engine;experiments/cluster")
set(allowed_commands
  "estimators/base;estimators;sim;experiments/config;experiments/navigation;experiments/engine;experiments/output;experiments/studies;experiments/cluster;experiments/logs;experiments/calibration;experiments/commands")
set(allowed_main "estimators/base;experiments/commands;experiments/config")
# The Python module: a second door at the top, beside main.cc.
set(allowed_python "${allowed_commands};experiments/python")

# The layer of a file and the prefix of its own folder.
function(layer_of file out)
  file(RELATIVE_PATH rel "${SOURCE_DIR}" "${file}")
  if(rel MATCHES "^estimators/base/")
    set(${out} base PARENT_SCOPE)
  elseif(rel MATCHES "^estimators/")
    set(${out} estimators PARENT_SCOPE)
  elseif(rel MATCHES "^sim/")
    set(${out} sim PARENT_SCOPE)
  elseif(rel STREQUAL "experiments/main.cc")
    set(${out} main PARENT_SCOPE)
  elseif(rel MATCHES "^experiments/([a-z_]+)/")
    set(${out} ${CMAKE_MATCH_1} PARENT_SCOPE)
  else()
    set(${out} "" PARENT_SCOPE)
  endif()
endfunction()

file(GLOB_RECURSE sources "${SOURCE_DIR}/estimators/*.h" "${SOURCE_DIR}/estimators/*.cc"
  "${SOURCE_DIR}/sim/*.h" "${SOURCE_DIR}/sim/*.cc"
  "${SOURCE_DIR}/experiments/*.h" "${SOURCE_DIR}/experiments/*.cc")
set(violations "")
set(checked 0)
foreach(file IN LISTS sources)
  if(file MATCHES "/bench/")
    continue()
  endif()
  layer_of("${file}" layer)
  if(layer STREQUAL "" OR NOT DEFINED allowed_${layer})
    file(RELATIVE_PATH rel "${SOURCE_DIR}" "${file}")
    list(APPEND violations "${rel}: in no known layer (add it to tests/layering_test.cmake)")
    continue()
  endif()
  math(EXPR checked "${checked} + 1")
  file(STRINGS "${file}" includes REGEX "^#include \"")
  foreach(line IN LISTS includes)
    string(REGEX REPLACE "^#include \"([^\"]+)\".*" "\\1" header "${line}")
    if(header MATCHES "^(.+)/internal/")
      set(owner ${CMAKE_MATCH_1})
      file(RELATIVE_PATH rel "${SOURCE_DIR}" "${file}")
      if(NOT rel MATCHES "^${owner}/")
        list(APPEND violations
          "${rel} (${layer}) includes \"${header}\", internal to ${owner}/")
      endif()
    endif()
    if(header MATCHES "^(experiments/[a-z_]+)/")
      set(target ${CMAKE_MATCH_1})
    elseif(header MATCHES "^(estimators/(base|internal))/")
      set(target ${CMAKE_MATCH_1})
    elseif(header MATCHES "^(estimators|sim)/")
      set(target ${CMAKE_MATCH_1})
    else()
      continue()  # a generated or test header
    endif()
    if(NOT target IN_LIST allowed_${layer})
      file(RELATIVE_PATH rel "${SOURCE_DIR}" "${file}")
      list(APPEND violations "${rel} (${layer}) includes \"${header}\"")
    endif()
  endforeach()
endforeach()
if(NOT DEFINED MIN_FILES)
  set(MIN_FILES 50)
endif()
if(checked LESS MIN_FILES)
  message(FATAL_ERROR "layering: only ${checked} files found under ${SOURCE_DIR}")
endif()
if(violations)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "layering: includes that point up the layers:\n  ${text}")
endif()
message(STATUS "layering: ${checked} files, every include within its layer")
