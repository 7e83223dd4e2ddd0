# SPDX-License-Identifier: BSD-3-Clause
# What `cmake --install` puts in place, by component (package.cmake packs them):
#   runtime      bin/mpcal; share/mpcal/configs (the shipped studies) and data (the
#                paper's tables), which the binary finds from its own folder;
#                share/doc/mpcal (README, the study keys, provenance, licence); the
#                man page (help2man, from --help) and bash completion
#   mpi          bin/mpcal-mpi, its man page and completion (MPCAL_WITH_MPI)
#   development  the headers, libraries and CMake package of mpcal::estimators and
#                mpcal::sim: find_package(mpcal)
#   python       the Python module (experiments/python installs it)
set(mpcal_docdir ${CMAKE_INSTALL_DOCDIR})
set(mpcal_completions ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)

install(TARGETS mpcal RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/experiments/configs/
  DESTINATION ${MPCAL_INSTALL_SHAREDIR}/configs COMPONENT runtime
  FILES_MATCHING PATTERN "*.yaml")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/experiments/data/
  DESTINATION ${MPCAL_INSTALL_SHAREDIR}/data COMPONENT runtime
  FILES_MATCHING PATTERN "*.csv")
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/REFERENCES.md
  ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${mpcal_docdir} COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/experiments/configs/README.md
  DESTINATION ${mpcal_docdir}/configs COMPONENT runtime)
install(FILES ${PROJECT_SOURCE_DIR}/experiments/data/README.md
  ${PROJECT_SOURCE_DIR}/experiments/data/PROVENANCE.md
  DESTINATION ${mpcal_docdir}/data COMPONENT runtime)
install(FILES mpcal.bash RENAME mpcal DESTINATION ${mpcal_completions} COMPONENT runtime)

# The man page: help2man on the built binary, with every subcommand's --help
# (man_commands.cmake), compressed as Debian ships man pages (-n: no time stamp).
find_program(HELP2MAN help2man)
# help2man reads `mpcal --help` without its examples (man_commands.cmake writes them
# as they are printed) through a stand-in named mpcal, which prints that text.
if(HELP2MAN)
  set(man_include ${CMAKE_CURRENT_BINARY_DIR}/mpcal.h2m)
  set(man_page ${CMAKE_CURRENT_BINARY_DIR}/mpcal.1)
  set(man_help ${CMAKE_CURRENT_BINARY_DIR}/man_help/help.txt)
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/man_help/mpcal
    CONTENT "#!/bin/sh\nexec cat '${man_help}'\n")
  file(CHMOD ${CMAKE_CURRENT_BINARY_DIR}/man_help/mpcal
    PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                WORLD_READ WORLD_EXECUTE)
  add_custom_command(OUTPUT ${man_page}.gz
    COMMAND ${CMAKE_COMMAND} -DMPCAL=$<TARGET_FILE:mpcal> -DOUTPUT=${man_include}
            -DHELP_TEXT=${man_help} -P ${CMAKE_CURRENT_SOURCE_DIR}/man_commands.cmake
    COMMAND ${HELP2MAN} --no-info --no-discard-stderr --include ${man_include}
            --name "Monte Carlo studies of MEMS IMU calibration"
            --version-string ${PROJECT_VERSION} --output ${man_page}
            ${CMAKE_CURRENT_BINARY_DIR}/man_help/mpcal
    COMMAND gzip -9nf ${man_page}
    DEPENDS mpcal ${CMAKE_CURRENT_SOURCE_DIR}/man_commands.cmake
    COMMENT "Writing the man page mpcal.1 from mpcal --help")
  add_custom_target(mpcal_man ALL DEPENDS ${man_page}.gz)
  install(FILES ${man_page}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT runtime)
else()
  message(WARNING "help2man not found (scripts/setup installs it): no man page")
endif()

if(MPCAL_WITH_MPI)
  install(TARGETS mpcal-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT mpi)
  install(FILES mpcal.bash RENAME mpcal-mpi DESTINATION ${mpcal_completions}
    COMPONENT mpi)
  # Its page is mpcal's, under its name: a link to the compressed page, as Debian
  # links a man page's other names (a .so request in an uncompressed page is not).
  if(HELP2MAN)
    file(CREATE_LINK mpcal.1.gz ${CMAKE_CURRENT_BINARY_DIR}/mpcal-mpi.1.gz SYMBOLIC)
    install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mpcal-mpi.1.gz
      DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT mpi)
  endif()
endif()

# find_package(mpcal): mpcal::estimators and mpcal::sim (and mpcal::base below
# them), static, their public headers under include/mpcal/ (internal/ is not theirs
# to give), and the packages their link interfaces name (mpcalConfig.cmake.in).
include(CMakePackageConfigHelpers)
set(mpcal_cmakedir ${CMAKE_INSTALL_LIBDIR}/cmake/mpcal)
install(TARGETS mpcal_base mpcal_estimators mpcal_sim EXPORT mpcalTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development)
foreach(folder estimators sim)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}
    DESTINATION ${MPCAL_INSTALL_INCLUDEDIR} COMPONENT development
    FILES_MATCHING PATTERN "*.h" PATTERN internal EXCLUDE PATTERN bench EXCLUDE)
endforeach()
install(EXPORT mpcalTargets NAMESPACE mpcal:: DESTINATION ${mpcal_cmakedir}
  COMPONENT development)
configure_package_config_file(mpcalConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/mpcalConfig.cmake INSTALL_DESTINATION ${mpcal_cmakedir})
# 0.x: a minor version may change the interface.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mpcalConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mpcalConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/mpcalConfigVersion.cmake
  DESTINATION ${mpcal_cmakedir} COMPONENT development)
