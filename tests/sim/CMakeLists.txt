# SPDX-License-Identifier: BSD-3-Clause
mpcal_add_test(sim_tests UNITY
  LIBS mpcal::sim
  SOURCES
    generator_test.cc
    log_generator_test.cc
    mean_covariance_test.cc
    noise_process_test.cc
    normal_test.cc
    position_set_test.cc
    recorded_motion_test.cc
    raw_sampler_test.cc
    rig_first_order_test.cc
    rig_test.cc
    strapdown_test.cc
    test_util.cc
  UNITY_EXCLUDE
    noise_process_test.cc
    rig_test.cc
    raw_sampler_test.cc
    generator_test.cc
    log_generator_test.cc
)
# normal_test recomputes the fast transform from its scalar pieces and compares
# bits: like sim/normal.cc it must not contract float operations into FMAs.
set_source_files_properties(normal_test.cc PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")

# The portable path of sim/normal.cc (MPCAL_PORTABLE_NORMALS: no x86 SIMD, as on
# other architectures) gives the library's bits. The file is compiled again here,
# with the options sim/CMakeLists.txt gives it, into a program of its own (its
# symbols would clash with the library's), and the two programs' outputs compared.
add_executable(normal_bits_dump normal_bits_dump.cc)
target_link_libraries(normal_bits_dump PRIVATE mpcal::sim)
add_executable(normal_bits_dump_portable normal_bits_dump.cc
               ${PROJECT_SOURCE_DIR}/sim/normal.cc)
target_include_directories(normal_bits_dump_portable PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(normal_bits_dump_portable PRIVATE Random123)
target_compile_definitions(normal_bits_dump_portable PRIVATE MPCAL_PORTABLE_NORMALS)
get_source_file_property(normal_options ${PROJECT_SOURCE_DIR}/sim/normal.cc
                         DIRECTORY ${PROJECT_SOURCE_DIR}/sim COMPILE_OPTIONS)
set_source_files_properties(${PROJECT_SOURCE_DIR}/sim/normal.cc PROPERTIES
                            COMPILE_OPTIONS "${normal_options}")
add_test(NAME NormalPortableTest.SameBitsAsTheLibrary
         COMMAND ${CMAKE_COMMAND}
                 -DLIBRARY_DUMP=$<TARGET_FILE:normal_bits_dump>
                 -DPORTABLE_DUMP=$<TARGET_FILE:normal_bits_dump_portable>
                 -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_normal_bits.cmake)
