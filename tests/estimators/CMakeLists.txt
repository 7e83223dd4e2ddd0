mpcal_add_test(estimators_tests
  LIBS mpcal::estimators mpcal::sim
  SOURCES
    calibration_conventions_test.cc
    calibration_model_test.cc
    crlb_estimability_test.cc
    crlb_sample_counts_test.cc
    crlb_test.cc
    design_scores_test.cc
    design_search_test.cc
    estimate_test.cc
    full_weight_test.cc
    fit_diagnostics_test.cc
    gauss_helmert_test.cc
    gyro_frame_model_test.cc
    gyro_integration_test.cc
    invariance_test.cc
    known_orientation_lsq_test.cc
    method_test.cc
    nonlinear_least_squares_test.cc
    norm_positions_test.cc
    normal_equations_test.cc
    number_text_test.cc
    observation_checks_test.cc
    order_search_test.cc
    rotation_integration_test.cc
    six_position_test.cc
    sphere_fit_test.cc
    test_designs.cc
    test_util.cc
    unit_vector_test.cc
)

# Counts the process's heap allocations: a binary of its own.
mpcal_add_test(estimators_allocation_tests
  LIBS mpcal::estimators mpcal::sim
  SOURCES
    fit_allocation_test.cc
    test_designs.cc
)
