# SPDX-License-Identifier: BSD-3-Clause
# The designs both programs below fit, compiled once.
add_library(mpcal_test_designs STATIC test_designs.cc)
target_link_libraries(mpcal_test_designs PUBLIC mpcal::sim)

mpcal_add_test(estimators_tests UNITY
  LIBS mpcal_test_designs
  SOURCES
    model/calibration_conventions_test.cc
    model/calibration_model_test.cc
    model/mounting_rotation_test.cc
    bound/crlb_estimability_test.cc
    bound/crlb_sample_counts_test.cc
    bound/crlb_test.cc
    bound/six_position_covariance_test.cc
    design/design_scores_test.cc
    design/design_search_test.cc
    design/fixture_pose_test.cc
    design/order_search_test.cc
    model/estimate_test.cc
    solvers/full_weight_test.cc
    solvers/fit_diagnostics_test.cc
    solvers/gauss_helmert_test.cc
    gyro/gyro_frame_model_test.cc
    gyro/gyro_integration_test.cc
    gyro/gyro_integration_earth_test.cc
    gyro/stream_offset_test.cc
    gyro/known_angle_test.cc
    gyro/segment_integral_test.cc
    solvers/invariance_test.cc
    solvers/known_orientation_lsq_test.cc
    solvers/method_test.cc
    solvers/mounted_known_orientation_test.cc
    solvers/nonlinear_least_squares_test.cc
    internal/norm_positions_test.cc
    internal/normal_equations_test.cc
    internal/observation_checks_test.cc
    internal/rotation_integration_test.cc
    solvers/six_position_test.cc
    solvers/sphere_fit_test.cc
    test_util.cc
    model/unit_vector_test.cc
  UNITY_EXCLUDE
    bound/crlb_test.cc
    bound/six_position_covariance_test.cc
    solvers/nonlinear_least_squares_test.cc
    design/design_scores_test.cc
    solvers/mounted_known_orientation_test.cc
    solvers/fit_diagnostics_test.cc
    internal/normal_equations_test.cc
    solvers/gauss_helmert_test.cc
    model/calibration_model_test.cc
    gyro/gyro_integration_test.cc
    gyro/gyro_integration_earth_test.cc
    design/order_search_test.cc
    solvers/full_weight_test.cc
    bound/crlb_estimability_test.cc
    gyro/gyro_frame_model_test.cc
    design/design_search_test.cc
)

# Counts the process's heap allocations: a binary of its own.
mpcal_add_test(estimators_allocation_tests
  LIBS mpcal_test_designs
  SOURCES solvers/fit_allocation_test.cc
)

# The base layer's own tests: it links nothing else of mpcal.
mpcal_add_test(base_tests UNITY
  LIBS mpcal::base mpcal_experiments_test_files
  SOURCES
    base/activity_test.cc
    base/atomic_files_test.cc
    base/digest_test.cc
    base/number_format_test.cc
    base/number_text_test.cc
    base/text_file_test.cc
)
