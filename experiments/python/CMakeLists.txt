# SPDX-License-Identifier: BSD-3-Clause
# The Python module `mpcal` (README, From Python): the package mpcal/ (its Python
# files and type stubs) around the compiled mpcal/_mpcal, which links the libraries
# the CLI links (mpcal::commands and everything below it) and adds only conversions.
# Built into <build>/python/mpcal, where the tests import it (PYTHONPATH), and
# installed (COMPONENT python) into Debian's path for Python 3 packages.
# NO_EXTRAS: no link-time optimisation of the bindings (slow to link, nothing to
# gain in conversions; the libraries are built as the CLI's are).
pybind11_add_module(mpcal_python MODULE NO_EXTRAS
  module.cc
  py_calibration.cc
  py_common.cc
  py_design.cc
  py_plan.cc
  py_run.cc
  py_study.cc
)
target_link_libraries(mpcal_python PRIVATE mpcal::commands)
set(mpcal_python_dir ${PROJECT_BINARY_DIR}/python/mpcal)
set_target_properties(mpcal_python PROPERTIES
  OUTPUT_NAME _mpcal
  LIBRARY_OUTPUT_DIRECTORY ${mpcal_python_dir})

set(mpcal_python_files __init__.py __init__.pyi _tables.py py.typed)
foreach(file IN LISTS mpcal_python_files)
  configure_file(mpcal/${file} ${mpcal_python_dir}/${file} COPYONLY)
endforeach()

set(MPCAL_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
  "Where the Python module is installed, relative to the prefix (Debian's path)")
install(TARGETS mpcal_python LIBRARY DESTINATION ${MPCAL_PYTHON_INSTALL_DIR}/mpcal
  COMPONENT python)
list(TRANSFORM mpcal_python_files PREPEND mpcal/)
install(FILES ${mpcal_python_files} DESTINATION ${MPCAL_PYTHON_INSTALL_DIR}/mpcal
  COMPONENT python)
