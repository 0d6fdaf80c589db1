# Parser throughput and store insert rate (README, "Recorded streams and the store").
add_executable(bench_daq daq_bench.cpp)
target_link_libraries(bench_daq PRIVATE draftlab::msi draftlab::store benchmark::benchmark draftlab_warnings)
