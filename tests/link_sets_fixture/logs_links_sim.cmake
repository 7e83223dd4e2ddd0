# SPDX-License-Identifier: BSD-3-Clause
# A link set in which logs/ reaches the simulator: tests/link_sets_test.cmake must
# refuse it (the test link_sets_rejects_a_forbidden_link).
set(links_mpcal_base "")
set(links_mpcal_estimators "mpcal_base")
set(links_mpcal_logs "mpcal_base;mpcal_estimators;mpcal_sim")
set(links_mpcal_calibration "mpcal_base;mpcal_estimators;mpcal_logs")
