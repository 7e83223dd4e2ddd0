# SPDX-License-Identifier: BSD-3-Clause
# mpcal as a lab installs it: each test installs the build into a temporary prefix
# of its own (cmake --install; experiments/install says what goes where) and uses it
# from outside the checkout. Run after the whole build, as ctest is.
add_test(NAME installed_tree
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/installed_tree_test.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR} ${PROJECT_VERSION})
add_test(NAME package_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_CXX_COMPILER} ${PROJECT_VERSION})
add_test(NAME bash_completion
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bash_completion_test.sh $<TARGET_FILE:mpcal>
          ${PROJECT_SOURCE_DIR}/experiments/install/mpcal.bash ${PROJECT_SOURCE_DIR})
