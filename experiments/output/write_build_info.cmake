# SPDX-License-Identifier: BSD-3-Clause
# Writes build_info.cc with the current git revision; run at every build so that the
# revision a manifest records is the one the binary was built from. The file is
# only replaced when its content changes, so an unchanged tree does not relink.
execute_process(
  COMMAND git describe --always --dirty --abbrev=12
  WORKING_DIRECTORY "${SOURCE_DIR}"
  OUTPUT_VARIABLE MPCAL_GIT_REVISION
  OUTPUT_STRIP_TRAILING_WHITESPACE
  ERROR_QUIET)
if(NOT MPCAL_GIT_REVISION)
  set(MPCAL_GIT_REVISION "unknown")
endif()
configure_file("${INPUT}" "${OUTPUT}.tmp" @ONLY)
file(COPY_FILE "${OUTPUT}.tmp" "${OUTPUT}" ONLY_IF_DIFFERENT)
