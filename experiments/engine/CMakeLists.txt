# SPDX-License-Identifier: BSD-3-Clause
# mpcal::engine: blocks of trials, the Monte Carlo loop, accumulators, the state a
# checkpoint holds. No file formats.
add_library(mpcal_engine
  accumulator.cc
  block_batch.cc
  block_codec.cc
  integration_trial.cc
  known_angle_trial.cc
  checkpoint.cc
  monte_carlo.cc
  navigation_trial.cc
  population.cc
  quantile_sketch.cc
  internal/bit_runs.cc
  internal/sketch_codec.cc
)
add_library(mpcal::engine ALIAS mpcal_engine)
mpcal_unity(mpcal_engine EXCLUDE internal/sketch_codec.cc)
target_include_directories(mpcal_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mpcal_engine PUBLIC mpcal::navigation mpcal::sim mpcal::estimators
  OpenMP::OpenMP_CXX)
