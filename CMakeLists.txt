# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.25)
project(mpcal VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MPCAL_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MPCAL_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(MPCAL_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)

# Warnings on; no value-changing math flags (no -ffast-math): results must not
# depend on how the compiler reassociates floating-point sums.
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

# Fuzzing instruments every library, not only the targets: the parsers live in the
# libraries, so that is where the fuzzer needs coverage and the sanitizers need to look.
if(MPCAL_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MPCAL_BUILD_FUZZERS=ON needs clang (libFuzzer), but the "
      "compiler is ${CMAKE_CXX_COMPILER_ID}: use the 'fuzz' preset or "
      "-DCMAKE_CXX_COMPILER=clang++ in a fresh build directory")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
                      -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenSSL 3 REQUIRED)  # SHA-256 of the files a study or calibration reads
# MPI (Open MPI from Debian: libopenmpi-dev, openmpi-bin) for `mpirun -n R mpcal run`;
# on by default when found. Without it a binary launched as several ranks refuses.
if(NOT DEFINED MPCAL_WITH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
  set(mpcal_mpi_default ${MPI_CXX_FOUND})
endif()
option(MPCAL_WITH_MPI "Build mpcal run for MPI jobs (mpirun)" ${mpcal_mpi_default})
if(MPCAL_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()
# The Python module (experiments/python: `import mpcal`), a second door onto the
# libraries the CLI links, when pybind11 is found (Debian: pybind11-dev,
# python3-pybind11); without it the CLI builds alone. Debian's interpreter, whose
# numpy and pandas the module and its tests use, unless another is named. The module
# links the static libraries into a shared object: they are then position-independent
# code, which changes no arithmetic.
option(MPCAL_BUILD_PYTHON "Build the Python module when pybind11 is found" ON)
if(MPCAL_BUILD_PYTHON AND NOT MPCAL_BUILD_FUZZERS)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG)
  endif()
  if(pybind11_FOUND)
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  else()
    message(STATUS "pybind11 or the Python 3 headers not found: the Python module is "
      "not built (install pybind11-dev python3-pybind11 python3-dev)")
  endif()
endif()
# The install's layout (GNUInstallDirs): the binary in bin/, the shipped studies and
# tables in share/mpcal/, found from the binary by the path between the two (the
# build tree mirrors it, experiments/CMakeLists.txt).
include(GNUInstallDirs)
set(MPCAL_INSTALL_SHAREDIR ${CMAKE_INSTALL_DATADIR}/mpcal)
set(MPCAL_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/mpcal)
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME runtime)
file(RELATIVE_PATH MPCAL_SHIPPED_FROM_BINARY ${CMAKE_INSTALL_FULL_BINDIR}
  ${CMAKE_INSTALL_FULL_DATADIR}/mpcal)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)
add_library(Random123 INTERFACE IMPORTED)
target_include_directories(Random123 SYSTEM INTERFACE ${RANDOM123_INCLUDE_DIR})

# mpcal_unity(<library> [EXCLUDE <files>]): the library's sources compiled in batches
# of 16, one translation unit each, so that Eigen, nlohmann-json, yaml-cpp and Boost
# are parsed and their templates instantiated once a batch rather than once a file:
# a fresh build of `mpcal` takes 7.4 min of CPU (4.4 min on 2 cores) instead of 14
# (8). It changes no arithmetic: the build has no FMA and no value-changing math
# flag, so inlining across files cannot round differently (scripts/reproduce's
# results are the same bytes, and a population study's trials run within 0.0002 % of
# the instructions they ran file by file). Two files of one batch must share
# no file-local name (anonymous namespace, static, constant): the second would not
# compile, or silently join the first's overloads. EXCLUDE lists the files that
# compile alone because they share such a name.
function(mpcal_unity library)
  cmake_parse_arguments(ARG "" "" "EXCLUDE" ${ARGN})
  set_target_properties(${library} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 16)
  if(ARG_EXCLUDE)
    set_source_files_properties(${ARG_EXCLUDE} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  endif()
endfunction()

add_subdirectory(estimators)
add_subdirectory(sim)
add_subdirectory(experiments)

if(MPCAL_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MPCAL_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
# The benchmarks live beside what they measure (estimators/bench, sim/bench,
# experiments/engine/bench) and make one program; scripts/bench runs it.
if(MPCAL_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(mpcal_bench
    estimators/bench/estimators_bench.cc
    sim/bench/normal_bench.cc
    experiments/engine/bench/engine_bench.cc
  )
  target_link_libraries(mpcal_bench PRIVATE mpcal::experiments benchmark::benchmark_main)
  target_compile_definitions(mpcal_bench PRIVATE MPCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The Debian packages of what experiments/install installs.
include(experiments/install/package.cmake)
