# Parser throughput and store insert rate (docs/studies/2026-12-12-daq-parser-and-store-throughput.md).
add_executable(bench_daq daq_bench.cpp)
target_link_libraries(bench_daq PRIVATE draftlab::msi draftlab::store benchmark::benchmark draftlab_warnings)
