# SPDX-License-Identifier: BSD-3-Clause
# libFuzzer targets (MPCAL_BUILD_FUZZERS=ON, clang): the `fuzz` preset builds them and
# scripts/fuzz runs them. The libraries are already instrumented (top-level
# CMakeLists.txt); -fsanitize=fuzzer here adds libFuzzer's main.
#
#   mpcal_add_fuzzer(NAME [LIBS <libraries>])   default: all of mpcal::experiments
#
# Every target defined here is built by `mpcal_fuzzers` (the fuzz build preset's
# target) and listed, in order, in targets.txt, which scripts/fuzz runs: a new fuzzer
# is one line below, never a second list to keep in step.
function(mpcal_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  if(NOT ARG_LIBS)
    set(ARG_LIBS mpcal::experiments)
  endif()
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_property(GLOBAL APPEND PROPERTY MPCAL_FUZZERS ${name})
endfunction()

mpcal_add_fuzzer(study_config_fuzz)
mpcal_add_fuzzer(published_table_fuzz)
# The recorded-log reader alone: its library and what that links.
mpcal_add_fuzzer(recorded_log_fuzz LIBS mpcal::logs)
# The calibration-file reader (`mpcal apply`'s input) alone.
mpcal_add_fuzzer(calibration_file_fuzz LIBS mpcal::calibration)
# The checkpoint reader (`mpcal run --resume`'s input) alone.
mpcal_add_fuzzer(checkpoint_file_fuzz LIBS mpcal::output)
# The shard reader (`mpcal merge`'s input, with the block codec it uses) alone.
mpcal_add_fuzzer(shard_file_fuzz LIBS mpcal::output)
# The positions CSV and user-intervals readers, the hand-written CSVs, in one target.
mpcal_add_fuzzer(positions_intervals_csv_fuzz LIBS mpcal::logs mpcal::sim)
# imucal's section list (`calibrate --intervals FILE.json`) alone.
mpcal_add_fuzzer(imucal_sections_fuzz LIBS mpcal::logs)
# imucal's calibration file (what `mpcal apply` also reads) alone.
mpcal_add_fuzzer(imucal_file_fuzz LIBS mpcal::calibration)
# The recorded motion of a study's log.motion alone.
mpcal_add_fuzzer(recorded_motion_fuzz LIBS mpcal::sim)

get_property(fuzzers GLOBAL PROPERTY MPCAL_FUZZERS)
add_custom_target(mpcal_fuzzers)
add_dependencies(mpcal_fuzzers ${fuzzers})
list(JOIN fuzzers "\n" fuzzer_lines)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/targets.txt "${fuzzer_lines}\n")
