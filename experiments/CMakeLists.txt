# SPDX-License-Identifier: BSD-3-Clause
# mpcal::experiments: studies, the Monte Carlo engine, config and reports; the CLI.
# One library per sub-folder, so that the build enforces the direction of the
# dependencies (tests/layering_test.cmake checks the includes,
# tests/link_sets_test.cmake what each library links):
#
#   commands -> studies -> engine, output -> config
#   commands -> cluster -> engine -> config
#   engine -> navigation -> sim
#   commands -> calibration -> logs -> estimators (no sim/, no engine)
#
# Everything stands on estimators/ and its base layer (estimators/base: units,
# ConfigError, number text, digests, atomic files, the JSON reader).
#
# config   the study file: schema, YAML reading and writing, names
# navigation  the position error the calibration's residuals leave ([Paper, Eq. (1)])
# engine   blocks of trials, the Monte Carlo loop, accumulators, checkpoint state
# output   rows, CSV, Markdown, progress, build info, checkpoint and shard files
# studies  one runner per study kind, the bound of a study, fit-table
# logs     recorded logs and their analysis (the Allan deviation); no sim/
# calibration  a recorded log calibrated by the estimators; no sim/, no engine
# cluster  `mpcal run` as an MPI job: rank 0's remote workers, the other ranks' loop;
#          the single-process and the MPI definition of joining a job, one a binary
# commands one file per subcommand; main.cc only wires CLI11 to them
# python   the Python module `mpcal`: the same libraries, a second door
find_package(Boost 1.74 REQUIRED)  # header-only Boost.Math: t, chi-square, F quantiles

add_subdirectory(config)
add_subdirectory(navigation)
add_subdirectory(engine)
add_subdirectory(output)
add_subdirectory(logs)
add_subdirectory(calibration)
add_subdirectory(studies)
add_subdirectory(cluster)
add_subdirectory(commands)

# Everything the CLI links, for the tests and fuzzers that exercise the whole.
add_library(mpcal_experiments INTERFACE)
add_library(mpcal::experiments ALIAS mpcal_experiments)
target_link_libraries(mpcal_experiments INTERFACE mpcal::commands mpcal::cluster_alone)

# The Python module (python/), when pybind11 was found (the top-level CMakeLists.txt).
if(pybind11_FOUND)
  add_subdirectory(python)
endif()

# The build tree holds the shipped files where the install does, relative to the
# binary's folder, as links into the checkout: a binary that was never installed
# finds them as an installed one does (commands/shipped_files.h).
set(mpcal_shipped_in_build ${CMAKE_CURRENT_BINARY_DIR}/${MPCAL_SHIPPED_FROM_BINARY})
file(MAKE_DIRECTORY ${mpcal_shipped_in_build})
foreach(folder configs data)
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/${folder} ${mpcal_shipped_in_build}/${folder}
    SYMBOLIC)
endforeach()

# Two builds of one CLI: `mpcal` runs as one process and links no MPI, so that a lab
# that never uses a cluster needs no MPI library; `mpcal-mpi` is the same program whose
# `run` shares a study among the ranks of an MPI job (cluster/CMakeLists.txt).
# main.cc compiles once for both (it includes CLI11, ~10 s of CPU): only the cluster
# library each links differs.
add_library(mpcal_main OBJECT main.cc)
target_link_libraries(mpcal_main PRIVATE mpcal::commands CLI11::CLI11)
target_compile_definitions(mpcal_main PRIVATE MPCAL_VERSION="${PROJECT_VERSION}")
add_executable(mpcal $<TARGET_OBJECTS:mpcal_main>)
target_link_libraries(mpcal PRIVATE mpcal::commands mpcal::cluster_alone)
if(MPCAL_WITH_MPI)
  add_executable(mpcal-mpi $<TARGET_OBJECTS:mpcal_main>)
  target_link_libraries(mpcal-mpi PRIVATE mpcal::commands mpcal::cluster_mpi)
endif()
add_subdirectory(install)
