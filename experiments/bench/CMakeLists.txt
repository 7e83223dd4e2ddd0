# Google Benchmark programs; run them with scripts/bench.
add_executable(mpcal_bench
  engine_bench.cc
  estimators_bench.cc
  normal_bench.cc
)
target_link_libraries(mpcal_bench PRIVATE mpcal::experiments benchmark::benchmark_main)
target_compile_definitions(mpcal_bench PRIVATE MPCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
