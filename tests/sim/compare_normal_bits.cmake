# SPDX-License-Identifier: BSD-3-Clause
# cmake -DLIBRARY_DUMP=... -DPORTABLE_DUMP=... -DOUT_DIR=... -P compare_normal_bits.cmake
#
# Runs normal_bits_dump built against the library and built from sim/normal.cc with
# MPCAL_PORTABLE_NORMALS, and fails unless the portable one ran at SIMD level 0
# (kBaseline) and both wrote the same bytes.

function(run_dump program output level_var)
  execute_process(COMMAND ${program} ${output}
                  RESULT_VARIABLE status OUTPUT_VARIABLE stdout)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${program} failed (${status})")
  endif()
  string(REGEX MATCH "simd level ([0-9]+)" matched "${stdout}")
  set(${level_var} "${CMAKE_MATCH_1}" PARENT_SCOPE)
endfunction()

run_dump(${LIBRARY_DUMP} ${OUT_DIR}/normal_bits_library.txt library_level)
run_dump(${PORTABLE_DUMP} ${OUT_DIR}/normal_bits_portable.txt portable_level)
message(STATUS "library SIMD level ${library_level}, portable ${portable_level}")
if(NOT portable_level STREQUAL "0")
  message(FATAL_ERROR "the portable build ran at SIMD level '${portable_level}', not 0")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files
                        ${OUT_DIR}/normal_bits_library.txt
                        ${OUT_DIR}/normal_bits_portable.txt
                RESULT_VARIABLE differ)
if(NOT differ EQUAL 0)
  message(FATAL_ERROR "the portable build's variates differ from the library's: "
                      "diff ${OUT_DIR}/normal_bits_library.txt "
                      "${OUT_DIR}/normal_bits_portable.txt")
endif()
