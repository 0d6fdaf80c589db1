// Time per prediction of each analytical model on the thesis's grid (the closed loop calls
// them thousands of times in cross-validation). Run:
//   DRAFTLAB_CMAKE_ARGS=-DDRAFTLAB_BENCH=ON scripts/setup.sh --no-install && build/bench/models/bench_models
#include <benchmark/benchmark.h>

#include <vector>

#include "draftlab/models/registry.hpp"

namespace {

std::vector<draftlab::Treatment> thesis_grid() {
  std::vector<draftlab::Treatment> out;
  for (double speed : {3.0, 5.0})
    for (double rake : {30.0, 45.0, 60.0, 75.0})
      for (double depth : {15.0, 25.0, 40.0}) {
        draftlab::Treatment t;
        t.speed_kph = speed;
        t.rake_deg = rake;
        t.depth_cm = depth;
        out.push_back(t);
      }
  return out;
}

void BM_Predict(benchmark::State& state, const char* name) {
  const auto model = draftlab::models::make_model(name);
  const auto grid = thesis_grid();
  const draftlab::Soil soil;
  std::size_t i = 0;
  for (auto _ : state) {
    auto p = model->predict(grid[i++ % grid.size()], soil);
    benchmark::DoNotOptimize(p.draft_kN);
  }
  state.SetItemsProcessed(state.iterations());
}

BENCHMARK_CAPTURE(BM_Predict, mckyes, "mckyes");
BENCHMARK_CAPTURE(BM_Predict, mckyes_perumpral, "mckyes-perumpral");
BENCHMARK_CAPTURE(BM_Predict, godwin, "godwin");
BENCHMARK_CAPTURE(BM_Predict, asabe, "asabe");

}  // namespace
