# Speed benchmarks (Google Benchmark). Not tests: run them by hand, e.g.
#   build/native/bin/gomes2021_bench [--trial=FILE] [--benchmark_filter=...]
find_package(benchmark REQUIRED)
add_executable(gomes2021_bench gomes2021_bench.cc ${CMAKE_SOURCE_DIR}/tests/support/body_trial.cc)
target_include_directories(gomes2021_bench PRIVATE ${CMAKE_SOURCE_DIR}/core/src ${CMAKE_SOURCE_DIR}/tests/support)
target_link_libraries(gomes2021_bench PRIVATE gapfill_core gapfill_parallel benchmark::benchmark)
