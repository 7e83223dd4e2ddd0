# SPDX-License-Identifier: BSD-3-Clause
# The Python module's tests (pytest, Debian's interpreter), against the module the
# build made (PYTHONPATH) and the CLI (MPCAL_BINARY) they compare it with. Writes no
# cache and no bytecode into the tree.
add_test(NAME python_module_pytest
  COMMAND ${CMAKE_COMMAND} -E env
    PYTHONPATH=${PROJECT_BINARY_DIR}/python
    MPCAL_BINARY=$<TARGET_FILE:mpcal>
    MPCAL_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    PYTHONDONTWRITEBYTECODE=1
    MPLBACKEND=Agg
    ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
