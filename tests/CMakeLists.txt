include(GoogleTest)

# mpcal_add_test(NAME LIBS <libraries> SOURCES <files>)
function(mpcal_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS;SOURCES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(estimators)
add_subdirectory(sim)
add_subdirectory(experiments)
