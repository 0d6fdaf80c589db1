add_executable(bench_models models_bench.cpp)
target_link_libraries(bench_models PRIVATE draftlab::models benchmark::benchmark benchmark::benchmark_main draftlab_warnings)
