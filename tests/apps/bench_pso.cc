// Wall time of the thesis's full PSO (§4.3): swarm 40, 100 iterations (+ the initial swarm:
// 4040 flights of 20 s on the thesis circle), BSMC, analytic plant, on 2 threads.
// Target (issue 5): <= 120 s on 2 cores.
//
//   BM_ThesisPsoFull        the full run, once (about 40-90 s: not a quick benchmark)
//   BM_ThesisPsoFraction    the first 10 iterations (440 flights); the counter
//                           `extrapolated_full_s` scales the time by 4040/440. The early
//                           iterations have more quickly-diverging particles than the late
//                           ones, so this UNDER-estimates the full run; BM_ThesisPsoFull is the
//                           number to quote.
//   BM_Flight20s            one 20 s analytic flight with the thesis gains (the baseline): the
//                           counter `full_over_serial_flights` in the PSO benchmarks is
//                           wall / (flights * this), i.e. < 1 thanks to the 2 threads and
//                           early-stopping flights.
// Run: build/tests/bench_pso [--benchmark_filter=Fraction]
#include <benchmark/benchmark.h>

#include <atomic>

#include "apps/io/scenario.h"
#include "apps/study/studies.h"
#include "apps/study/study_tune.h"

namespace quadsim {
namespace {

std::atomic<double> g_flight_s{0.0};

const char* kTune = "tune_bsmc_ideal.yaml";

TuneSpec ThesisSpec(int iterations) {
  return LoadTuneSpec(std::string(QUADSIM_SOURCE_DIR) + "/apps/studies/" + kTune,
                      {"pso.iterations=" + std::to_string(iterations), "verify=false"});
}

void BM_Flight20s(benchmark::State& state) {
  const Scenario s = LoadScenario(ScenarioDir() + "/circle.yaml", {"duration=20"});
  FlyOptions o;
  o.plant = StudyPlant::kAnalytic;
  o.final_error = false;
  double total = 0;
  int n = 0;
  for (auto _ : state) {
    const Flight f = Fly(s, o);
    benchmark::DoNotOptimize(f.iae);
    total += f.wall_time;
    ++n;
  }
  g_flight_s = total / n;
  state.counters["flight_s"] = total / n;
  state.counters["real_time_factor"] = 20.0 / (total / n);
}

void RunPsoBench(benchmark::State& state, int iterations) {
  const TuneSpec spec = ThesisSpec(iterations);
  for (auto _ : state) {
    const TuneResult r = RunTune(spec, 2);
    benchmark::DoNotOptimize(r.pso.best_cost);
    const double flights = static_cast<double>(r.pso.evaluations);
    state.counters["wall_s"] = r.wall_time;
    state.counters["flights"] = flights;
    state.counters["best_J"] = r.pso.best_cost;
    state.counters["extrapolated_full_s"] = r.wall_time * 4040.0 / flights;
    if (g_flight_s > 0) {
      state.counters["full_over_serial_flights"] = r.wall_time / (flights * g_flight_s);
    }
  }
}

void BM_ThesisPsoFraction(benchmark::State& state) { RunPsoBench(state, 10); }
void BM_ThesisPsoFull(benchmark::State& state) { RunPsoBench(state, 100); }

BENCHMARK(BM_Flight20s)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK(BM_ThesisPsoFraction)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();
BENCHMARK(BM_ThesisPsoFull)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
}  // namespace quadsim

BENCHMARK_MAIN();
