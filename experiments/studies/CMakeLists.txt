# SPDX-License-Identifier: BSD-3-Clause
# mpcal::studies: one runner per study kind, the bound and scores of a study's
# design, and fit-table.
add_library(mpcal_studies
  fit_table.cc
  monte_carlo_study.cc
  order_report.cc
  plan_candidates.cc
  plan_confirm.cc
  plan_report.cc
  plan_turntable_text.cc
  plan_search.cc
  plan_target.cc
  parameter_sweep.cc
  position_sets.cc
  sample_size_sweep.cc
  run_study.cc
  sensor_setup.cc
  study_bound.cc
  study_log.cc
  study_order.cc
  point_runner.cc
  study_shard.cc
  study_tables.cc
)
add_library(mpcal::studies ALIAS mpcal_studies)
mpcal_unity(mpcal_studies EXCLUDE plan_turntable_text.cc position_sets.cc)
target_include_directories(mpcal_studies PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mpcal_studies PUBLIC mpcal::output mpcal::engine mpcal::config
  PRIVATE Boost::headers)
