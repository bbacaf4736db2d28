// Validation of a study's grid points before any flies (issue 21 item 2): a 1000-point grid
// (20 masses x 50 seeds of apps/scenarios/circle.yaml) validated point by point on one thread,
// as every sweep did (ValidateScenario: a MuJoCo model copy per point), against
// ValidateScenarios (the model stage once per distinct model, the rest in parallel), measured in
// the same run:
//
//   build/tests/bench_validate     # ms per grid; the ratio is BM_EachPoint / BM_Scenarios
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "apps/io/scenario.h"
#include "apps/run/runner.h"

namespace quadsim {
namespace {

const std::vector<Scenario>& Grid() {
  static const std::vector<Scenario> grid = [] {
    std::vector<Scenario> g;
    const std::string path = std::string(QUADSIM_SOURCE_DIR) + "/apps/scenarios/circle.yaml";
    for (int m = 0; m < 20; ++m) {
      for (int seed = 0; seed < 50; ++seed) {
        g.push_back(LoadScenario(path, {"mass=" + std::to_string(1.0 + 0.5 * m),
                                        "seed=" + std::to_string(seed)}));
      }
    }
    return g;
  }();
  return grid;
}

void BM_EachPoint(benchmark::State& state) {
  const std::vector<Scenario>& grid = Grid();
  for (auto _ : state) {
    for (const Scenario& s : grid) ValidateScenario(s);
  }
  state.counters["points"] = static_cast<double>(grid.size());
}
BENCHMARK(BM_EachPoint)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_Scenarios(benchmark::State& state) {
  const std::vector<Scenario>& grid = Grid();
  std::vector<const Scenario*> points;
  for (const Scenario& s : grid) points.push_back(&s);
  std::size_t models = 0;
  for (auto _ : state) models = ValidateScenarios(points, static_cast<int>(state.range(0)));
  state.counters["points"] = static_cast<double>(grid.size());
  state.counters["models"] = static_cast<double>(models);
}
BENCHMARK(BM_Scenarios)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// For scale: reading the 1000 points (what every sweep also does before validating).
void BM_Read(benchmark::State& state) {
  const std::string path = std::string(QUADSIM_SOURCE_DIR) + "/apps/scenarios/circle.yaml";
  for (auto _ : state) {
    for (int i = 0; i < 1000; ++i) {
      benchmark::DoNotOptimize(LoadScenario(path, {"seed=" + std::to_string(i)}));
    }
  }
}
BENCHMARK(BM_Read)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
}  // namespace quadsim

BENCHMARK_MAIN();
