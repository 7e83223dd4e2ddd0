# mpcal::estimators: calibration methods. Includes nothing from sim/ or experiments/.
add_library(mpcal_estimators
  calibration_conventions.cc
  calibration_model.cc
  correlated_norm_positions.cc
  crlb.cc
  design_objective.cc
  design_scores.cc
  design_search.cc
  design_subset.cc
  estimate.cc
  fit_diagnostics.cc
  gauss_helmert.cc
  gyro_frame_model.cc
  gyro_integration.cc
  integration_data.cc
  known_orientation_lsq.cc
  method.cc
  nonlinear_least_squares.cc
  norm_positions.cc
  order_search.cc
  position_covariance.cc
  rotation_integration.cc
  normal_equations.cc
  number_text.cc
  observation_checks.cc
  six_position.cc
  so3.cc
  sphere_fit.cc
  unit_vector.cc
)
add_library(mpcal::estimators ALIAS mpcal_estimators)
target_include_directories(mpcal_estimators PUBLIC ${PROJECT_SOURCE_DIR})
# Header-only Boost.Math: the normal and chi-square quantiles of the fit diagnostics.
find_package(Boost 1.74 REQUIRED)
target_link_libraries(mpcal_estimators PUBLIC Eigen3::Eigen PRIVATE Boost::headers)
# The Gauss-Helmert position kernels must round identically in their baseline and
# AVX2 builds: no FMA contraction. Their vector helpers are always inlined, so the
# note that passing an AVX vector changes the ABI does not apply.
set_source_files_properties(norm_positions.cc PROPERTIES
  COMPILE_OPTIONS "-ffp-contract=off;-Wno-psabi")
