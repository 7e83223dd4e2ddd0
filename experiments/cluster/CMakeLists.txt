# mpcal::cluster: `mpcal run` as an MPI job (cluster.h). With MPCAL_WITH_MPI the
# ranks talk over MPI (mpi_job.cc); without, a binary launched as several ranks
# refuses to run (no_mpi.cc).
add_library(mpcal_cluster launch.cc)
if(MPCAL_WITH_MPI)
  target_sources(mpcal_cluster PRIVATE mpi_job.cc)
  target_link_libraries(mpcal_cluster PRIVATE MPI::MPI_CXX)
else()
  target_sources(mpcal_cluster PRIVATE no_mpi.cc)
endif()
add_library(mpcal::cluster ALIAS mpcal_cluster)
target_include_directories(mpcal_cluster PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mpcal_cluster PUBLIC mpcal::engine mpcal::config)
