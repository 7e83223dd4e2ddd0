# SPDX-License-Identifier: BSD-3-Clause
# mpcal::sim: the synthetic sensor. Writes data in the estimators' vocabulary.
# internal/: what its own files share, for no one above (tests/layering_test.cmake).

add_library(mpcal_sim
  generator.cc
  internal/position_checks.cc
  log_generator.cc
  mean_covariance.cc
  noise_process.cc
  normal.cc
  position_set.cc
  recorded_motion.cc
  rig.cc
  rig_first_order.cc
  strapdown.cc
)
add_library(mpcal::sim ALIAS mpcal_sim)
mpcal_unity(mpcal_sim EXCLUDE log_generator.cc recorded_motion.cc)
# Installed as mpcal::sim (experiments/install), its headers under include/mpcal/.
set_target_properties(mpcal_sim PROPERTIES EXPORT_NAME sim)
target_include_directories(mpcal_sim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${MPCAL_INSTALL_INCLUDEDIR}>)
target_link_libraries(mpcal_sim PUBLIC mpcal::estimators Random123)
# The fast normal transform must round identically at every SIMD level: no FMA
# contraction. -fno-math-errno lets sqrt vectorise and changes no value.
set_source_files_properties(normal.cc PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off;-fno-math-errno")
