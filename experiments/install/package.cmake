# SPDX-License-Identifier: BSD-3-Clause
# The Debian packages (cpack -G DEB in the build tree; scripts/package-check builds,
# installs and tries them). One package per group of components (CMakeLists.txt
# beside this file says what each holds):
#   mpcal      runtime and python: the CLI, its studies, data and docs, the module
#   mpcal-mpi  mpi: mpcal-mpi, which alone links Open MPI (README, Beyond one machine)
#   mpcal-dev  development: find_package(mpcal)
# The runtime Depends come from dpkg-shlibdeps on the binaries; the static libraries
# of mpcal-dev need the headers of the packages their interfaces name.
include(CPackComponent)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME mpcal)
set(CPACK_PACKAGE_VENDOR "the mpcal authors")
set(CPACK_PACKAGE_CONTACT "the mpcal authors")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "Monte Carlo studies of the laboratory calibration of MEMS IMUs")
set(CPACK_PACKAGE_DESCRIPTION
  "Six-position, multi-position and turntable calibration of MEMS accelerometers and
gyroscopes: Monte Carlo studies set against the Cramer-Rao bound, and the
calibration of a recorded log by the same estimators.")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_OUTPUT_FILE_PREFIX ${PROJECT_BINARY_DIR}/packages)

set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_GROUPING ONE_PER_GROUP)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SECTION science)

cpack_add_component_group(main DISPLAY_NAME mpcal)
cpack_add_component(runtime GROUP main DISPLAY_NAME "mpcal command")
cpack_add_component(python GROUP main DISPLAY_NAME "mpcal Python module")
set(CPACK_DEBIAN_MAIN_PACKAGE_NAME mpcal)
# The Python module is an extension of this interpreter's ABI (dpkg-shlibdeps sees no
# library for it: pybind11 modules link no libpython); pandas is optional.
if(pybind11_FOUND)
  set(CPACK_DEBIAN_MAIN_PACKAGE_DEPENDS
    "python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}), python3 (<< ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}.99), python3-numpy")
  set(CPACK_DEBIAN_MAIN_PACKAGE_RECOMMENDS python3-pandas)
endif()

cpack_add_component_group(cluster DISPLAY_NAME mpcal-mpi)
cpack_add_component(mpi GROUP cluster DISPLAY_NAME "mpcal for MPI jobs")
set(CPACK_DEBIAN_CLUSTER_PACKAGE_NAME mpcal-mpi)
# mpcal-mpi finds the studies and data of mpcal's package (its own libraries come
# from dpkg-shlibdeps, merged with this).
set(CPACK_DEBIAN_CLUSTER_PACKAGE_DEPENDS "mpcal (= ${PROJECT_VERSION})")
set(CPACK_DEBIAN_CLUSTER_DESCRIPTION "mpcal-mpi: mpcal run as an MPI job (Open MPI)")

cpack_add_component_group(dev DISPLAY_NAME mpcal-dev)
cpack_add_component(development GROUP dev DISPLAY_NAME "mpcal C++ libraries")
set(CPACK_DEBIAN_DEV_PACKAGE_NAME mpcal-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
  "libeigen3-dev (>= 3.4), nlohmann-json3-dev, libssl-dev (>= 3), libboost-dev (>= 1.74), librandom123-dev")
set(CPACK_DEBIAN_DEV_DESCRIPTION
  "mpcal-dev: the estimators and the simulator as C++ libraries (find_package(mpcal))")

include(CPack)
