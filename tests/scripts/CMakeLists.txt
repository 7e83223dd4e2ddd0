# SPDX-License-Identifier: BSD-3-Clause
# The report scripts' package (scripts/mpcal_results) and reports under pytest, with
# Debian's interpreter (scripts/find_python); without pytest the test fails, naming
# the packages to install.
add_test(NAME scripts_pytest
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_pytest ${PROJECT_SOURCE_DIR})
