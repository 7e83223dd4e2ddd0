# libFuzzer targets (MPCAL_BUILD_FUZZERS=ON, clang): the `fuzz` preset builds them and
# scripts/fuzz runs them. The libraries are already instrumented (top-level
# CMakeLists.txt); -fsanitize=fuzzer here adds libFuzzer's main.
function(mpcal_add_fuzzer name)
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE mpcal::experiments)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

mpcal_add_fuzzer(study_config_fuzz)
mpcal_add_fuzzer(published_table_fuzz)
