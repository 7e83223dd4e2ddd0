# SPDX-License-Identifier: BSD-3-Clause
# mpcal::estimators: calibration methods. Includes nothing from sim/ or experiments/.
# One library, its sources by concern: model/ (the error model, observations,
# estimates), solvers/ (the methods and their fits), bound/ (Fisher information and
# the Cramer-Rao bound), design/ (scores and optimal position sets), gyro/ (the
# gyroscope by integration) and internal/ (headers shared by those, not for users).
# base/ below it is a library of its own (mpcal::base).
add_subdirectory(base)
add_library(mpcal_estimators
  bound/crlb.cc
  bound/mounted_crlb.cc
  bound/six_position_covariance.cc
  design/design_scores.cc
  design/design_search.cc
  design/design_subset.cc
  design/fixture_pose.cc
  design/order_search.cc
  gyro/gyro_frame_model.cc
  gyro/gyro_integration.cc
  gyro/known_angle.cc
  gyro/motion_rotation.cc
  gyro/known_angle_data.cc
  gyro/segment_integral.cc
  gyro/integration_data.cc
  gyro/stream_offset.cc
  internal/correlated_norm_positions.cc
  internal/design_checks.cc
  internal/design_objective.cc
  internal/norm_positions.cc
  internal/normal_equations.cc
  internal/observation_checks.cc
  internal/rotation_integration.cc
  model/calibration_conventions.cc
  model/calibration_model.cc
  model/mounting_rotation.cc
  model/estimate.cc
  model/position_covariance.cc
  model/so3.cc
  model/unit_vector.cc
  solvers/fit_diagnostics.cc
  solvers/gauss_helmert.cc
  solvers/known_orientation_lsq.cc
  solvers/method.cc
  solvers/nonlinear_least_squares.cc
  solvers/six_position.cc
  solvers/sphere_fit.cc
)
add_library(mpcal::estimators ALIAS mpcal_estimators)
mpcal_unity(mpcal_estimators EXCLUDE solvers/fit_diagnostics.cc design/order_search.cc
  solvers/nonlinear_least_squares.cc)
# Installed as mpcal::estimators (experiments/install), its headers under include/mpcal/.
set_target_properties(mpcal_estimators PROPERTIES EXPORT_NAME estimators)
target_include_directories(mpcal_estimators PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${MPCAL_INSTALL_INCLUDEDIR}>)
# Header-only Boost.Math: the normal and chi-square quantiles of the fit diagnostics.
find_package(Boost 1.74 REQUIRED)
target_link_libraries(mpcal_estimators PUBLIC mpcal::base Eigen3::Eigen PRIVATE Boost::headers)
# The Gauss-Helmert position kernels must round identically in their baseline and
# AVX2 builds: no FMA contraction. Their vector helpers are always inlined, so the
# note that passing an AVX vector changes the ABI does not apply.
set_source_files_properties(internal/norm_positions.cc PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off;-Wno-psabi")
