// Benchmarks (not tests): MSI parser throughput on a 100 MB capture, and the store's insert
// rate for readings under different commit batchings.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <random>

#include "draftlab/msi/parser.hpp"
#include "draftlab/store/store.hpp"

namespace {

// 100 MB of MSI string-1 lines (18 bytes each) with noisy values and, one line in fifty, a
// malformed one: about 5.8 million lines.
const std::string& capture_100MB() {
  static const std::string bytes = [] {
    const auto format = draftlab::msi::make_format("string1");
    std::mt19937_64 rng(1);
    std::string out;
    out.reserve(100u << 20);
    std::size_t n = 0;
    while (out.size() < (100u << 20)) {
      const double v = static_cast<double>(rng() % 200000) / 100.0 - 100.0;
      std::string line = format->print(v, draftlab::msi::Unit::kN, draftlab::msi::Mode::gross, 2);
      if (++n % 50 == 0) line[3] = '-';
      out += line;
    }
    return out;
  }();
  return bytes;
}

void ParserThroughput(benchmark::State& state) {
  const auto& bytes = capture_100MB();
  std::uint64_t readings = 0;
  for (auto _ : state) {
    draftlab::msi::Parser parser("string1");
    parser.feed(bytes, [&](draftlab::msi::Outcome&& o) { readings += std::holds_alternative<draftlab::msi::Reading>(o); });
    benchmark::DoNotOptimize(readings);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
  state.counters["lines_per_s"] = benchmark::Counter(static_cast<double>(readings), benchmark::Counter::kIsRate);
}
BENCHMARK(ParserThroughput)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Readings appended, committing every `batch` readings (WAL, synchronous=FULL). A live
// logger at 10-50 Hz committing every 250 ms batches 3-13 readings.
void StoreInsert(benchmark::State& state) {
  const auto batch = state.range(0);
  const auto path = std::filesystem::temp_directory_path() / "draftlab_bench_store.db";
  for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + s);
  auto store = draftlab::store::Store::open(path.string());
  draftlab::store::RunInfo info;
  info.kind = "rolling";
  const auto run = store.begin_run(store.begin_session("bench", "", 0), info);
  store.commit();
  double t = 0;
  std::int64_t n = 0;
  for (auto _ : state) {
    store.append_reading(run, t += 0.1, 1.07, "gross", "   1.07 kN GROSS\r\n");
    if (++n % batch == 0) store.commit();
  }
  store.commit();
  state.SetItemsProcessed(n);
}
// Wall-clock time: the cost is fsync at each commit, which CPU time does not see.
BENCHMARK(StoreInsert)->Arg(1)->Arg(10)->Arg(1000)->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
