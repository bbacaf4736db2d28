// A 20 s headless flight at 1 kHz with RK4 through RunScenario (no time series, no video, no
// figures), against bare mj_step on the same model with the same integrator and step as the
// baseline measured in the same run. Issue 3 target: >= 150x real time (<= 0.13 s per flight).
//
//   build/tests/bench_flight               # prints wall time, real-time factor, and the ratio
//
// Counters: rtf = simulated seconds per wall second; ratio_to_bare = flight wall time / bare
// mj_step wall time for the same 20000 steps on the model as RunScenario flies it
// (BM_BareMjStep/1, measured first, in the same process). The CPU column is the better figure
// on a shared machine.
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include "apps/run/runner.h"
#include "apps/io/scenario.h"
#include "controller/control/flight_loop.h"
#include "controller/sim/analytic_flight_plant.h"
#include "controller/sim/flight.h"
#include "plugin/quad_model.h"

namespace quadsim {
namespace {

constexpr double kDuration = 20.0;  // s
constexpr double kDt = 1e-3;        // s

std::string ScenarioPath() {
  return std::string(QUADSIM_SOURCE_DIR) + "/apps/scenarios/setpoint.yaml";
}

Scenario FlightScenario() {
  return LoadScenario(ScenarioPath(), {"video.enabled=false", "figures.enabled=false",
                                       "duration=20", "dt=0.001", "integrator=rk4"});
}

double g_bare_seconds = 0.0;  // per 20 s flight, from BM_BareMjStep (the model as flown)

// Bare MuJoCo: the same model file, RK4, 1 ms, no quadsim callbacks, zero control, starting high
// enough to fall freely for 20 s. state.range(0) == 1: the model as RunScenario flies it headless
// (apps/run/runner.cc: contact and constraint stages disabled when nothing can touch, visual-only
// geoms, cameras and lights hidden); 0: the shipped model untouched.
void BM_BareMjStep(benchmark::State& state) {
  const bool as_flown = state.range(0) == 1;
  const Scenario s = FlightScenario();
  InstallCallbacks();  // error handlers; the callbacks are removed below
  std::unique_ptr<QuadModel> quad = QuadModel::Load(s.model);
  mjModel* m = quad->mutable_model();
  m->opt.timestep = kDt;
  m->opt.integrator = mjINT_RK4;
  if (as_flown) {
    m->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_CONSTRAINT;
    m->ngeom = 0;
    m->ncam = 0;
    m->nlight = 0;
  }
  UninstallCallbacks();
  mjData* d = mj_makeData(m);
  const long n = std::lround(kDuration / kDt);
  double total = 0.0;
  long flights = 0;
  for (auto _ : state) {
    mj_resetData(m, d);
    for (int i = 0; i < m->nu; ++i) d->ctrl[i] = 0.0;
    d->qpos[m->jnt_qposadr[0] + 2] = 1e4;  // free fall, no floor contact
    const auto t0 = std::chrono::steady_clock::now();
    for (long k = 0; k < n; ++k) mj_step(m, d);
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++flights;
    benchmark::DoNotOptimize(d->qpos[0]);
  }
  int warnings = 0;
  for (int i = 0; i < mjNWARNING; ++i) warnings += d->warning[i].number;
  state.counters["mujoco_warnings"] = warnings;
  mj_deleteData(d);
  InstallCallbacks();
  const double per = total / flights;
  if (as_flown) g_bare_seconds = per;
  state.counters["rtf"] = kDuration / per;
  state.counters["us_per_step"] = 1e6 * per / n;
}
BENCHMARK(BM_BareMjStep)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// The full closed loop through RunScenario (MuJoCo plant, flight loop in mjcb_control).
void BM_Flight(benchmark::State& state) {
  const Scenario s = FlightScenario();
  RunOptions o;
  o.keep_timeseries = false;
  double total = 0.0;
  long flights = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const RunResult r = RunScenario(s, o);
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++flights;
    if (r.status != FlightStatus::kOk) state.SkipWithError(ToString(r.status));
    benchmark::DoNotOptimize(r.iae[0]);
  }
  const double per = total / flights;
  state.counters["rtf"] = kDuration / per;
  state.counters["us_per_step"] = 1e6 * per / std::lround(kDuration / kDt);
  if (g_bare_seconds > 0) state.counters["ratio_to_bare"] = per / g_bare_seconds;
}
BENCHMARK(BM_Flight)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The same closed loop on the analytic plant (no MuJoCo): the controller's own cost.
void BM_FlightAnalytic(benchmark::State& state) {
  const Scenario s = FlightScenario();
  FlightLoopConfig cfg;
  cfg.gains = s.gains;
  cfg.trajectory = s.trajectory;
  cfg.trajectory_params = s.trajectory_params;
  std::string error;
  std::unique_ptr<FlightLoop> loop = FlightLoop::Create(cfg, &error);
  FlightSpec spec;
  spec.duration = kDuration;
  spec.dt = kDt;
  spec.omega0 = Eigen::Vector4d::Constant(cfg.airframe.HoverSpeed());
  spec.x0.euler = s.initial.euler;
  AnalyticFlightPlant plant(cfg.airframe);
  double total = 0.0;
  long flights = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const FlightOutcome r = Fly(&plant, loop.get(), spec);
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++flights;
    benchmark::DoNotOptimize(r.metrics.channel[0].iae);
  }
  const double per = total / flights;
  state.counters["rtf"] = kDuration / per;
  if (g_bare_seconds > 0) state.counters["ratio_to_bare"] = per / g_bare_seconds;
}
BENCHMARK(BM_FlightAnalytic)->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace
}  // namespace quadsim

BENCHMARK_MAIN();
