# SPDX-License-Identifier: BSD-3-Clause
# What a library links, transitively, may not reach up or sideways: checked on the
# link sets the build resolved (tests/link_sets.cmake writes them), not only on the
# includes (tests/layering_test.cmake). What reads a recorded log (logs/,
# calibration/) must not link the simulator or the Monte Carlo engine: it must not
# know a simulated truth; the base layer links nothing of mpcal.
#
#   cmake -DLINK_SETS=<file> -P tests/link_sets_test.cmake
cmake_minimum_required(VERSION 3.25)

# library  the libraries its link set may not contain
set(forbidden_mpcal_base "mpcal_estimators;mpcal_sim;mpcal_config;mpcal_engine;mpcal_output")
set(forbidden_mpcal_estimators "mpcal_sim;mpcal_config;mpcal_engine;mpcal_output")
set(forbidden_mpcal_logs "mpcal_sim;mpcal_config;mpcal_engine;mpcal_navigation;mpcal_output")
set(forbidden_mpcal_calibration
  "mpcal_sim;mpcal_config;mpcal_engine;mpcal_navigation;mpcal_output;mpcal_studies")

include("${LINK_SETS}")
set(violations "")
set(checked 0)
foreach(library mpcal_base mpcal_estimators mpcal_logs mpcal_calibration)
  if(NOT DEFINED links_${library})
    list(APPEND violations "${library}: no link set recorded")
    continue()
  endif()
  math(EXPR checked "${checked} + 1")
  foreach(bad IN LISTS forbidden_${library})
    if(bad IN_LIST links_${library})
      list(APPEND violations "${library} links ${bad} (through: ${links_${library}})")
    endif()
  endforeach()
endforeach()
if(violations)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "link sets: libraries that link what they may not:\n  ${text}")
endif()
message(STATUS "link sets: ${checked} libraries, none links what it may not")
