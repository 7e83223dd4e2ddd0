# SPDX-License-Identifier: BSD-3-Clause
# mpcal::cluster: `mpcal run` as an MPI job (cluster.h). The library declares
# JoinMpiJob and each executable links one definition of it, so that the `mpcal`
# users install never links libmpi: mpcal::cluster_alone (no_mpi.cc) is that of
# `mpcal`, the tests and the fuzzers (a binary launched as several ranks refuses);
# with MPCAL_WITH_MPI, mpcal::cluster_mpi (mpi_job.cc) is that of `mpcal-mpi`, whose
# ranks talk over MPI.
add_library(mpcal_cluster launch.cc)
add_library(mpcal::cluster ALIAS mpcal_cluster)
target_include_directories(mpcal_cluster PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mpcal_cluster PUBLIC mpcal::engine mpcal::config)

add_library(mpcal_cluster_alone no_mpi.cc)
add_library(mpcal::cluster_alone ALIAS mpcal_cluster_alone)
target_link_libraries(mpcal_cluster_alone PUBLIC mpcal::cluster)
if(MPCAL_WITH_MPI)
  add_library(mpcal_cluster_mpi mpi_job.cc)
  add_library(mpcal::cluster_mpi ALIAS mpcal_cluster_mpi)
  target_link_libraries(mpcal_cluster_mpi PUBLIC mpcal::cluster PRIVATE MPI::MPI_CXX)
endif()
