# SPDX-License-Identifier: BSD-3-Clause
# mpcal::logs: recorded logs and their analysis. Depends on estimators/ (and the base
# layer) only, never on sim/: what it computes from a log must not know a simulated
# truth (tests/link_sets_test.cmake checks what it links).
add_library(mpcal_logs
  allan.cc
  allan_fit.cc
  glitches.cc
  imucal_sections.cc
  log_alignment.cc
  log_text.cc
  recorded_log.cc
  sample_index.cc
  static_intervals.cc
  time_unit.cc
  user_intervals.cc
)
add_library(mpcal::logs ALIAS mpcal_logs)
mpcal_unity(mpcal_logs EXCLUDE user_intervals.cc)
target_include_directories(mpcal_logs PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mpcal_logs PUBLIC mpcal::estimators PRIVATE Boost::headers)
