// A 20 s headless flight at 1 kHz with RK4 through RunScenario (no time series, no video, no
// figures), against bare mj_step on the same model with the same integrator and step as the
// baseline measured in the same run. Issue 3 target: >= 150x real time (<= 0.13 s per flight).
//
//   build/tests/bench_flight               # prints wall time, real-time factor, and the ratio
//
// Counters: rtf = simulated seconds per wall second; ratio_to_bare = flight wall time / bare
// mj_step wall time for the same 20000 steps on the model as RunScenario flies it
// (BM_BareMjStep/1, measured first, in the same process); ratio_to_loaded the same against
// BM_BareMjStep/2, bare mj_step loaded like a flight (non-zero rotor forces, tilted and turning:
// the work MuJoCo itself does in a real flight); cpu_ratio_* the same ratios of this thread's
// CPU time, the figures to quote on a shared machine. Issue 10 target: ratio <= 1.25.
#include <time.h>

#include <chrono>
#include <cmath>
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

// CPU time of this thread [s]: on a shared machine the ratios of CPU times hold when wall times
// do not (another process taking the core stretches wall time, not this thread's CPU time).
double ThreadCpu() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double g_bare_seconds = 0.0;  // per 20 s flight, from BM_BareMjStep/1 (the model as flown)
double g_loaded_seconds = 0.0;  // the same, loaded like a flight (BM_BareMjStep/2)
double g_bare_cpu = 0.0, g_loaded_cpu = 0.0;  // their CPU times per flight

// Bare MuJoCo: the same model file, RK4, 1 ms, no quadsim callbacks, zero control, starting high
// enough to fall freely for 20 s. state.range(0) == 1: the model as RunScenario flies it headless
// (apps/run/runner.cc: contact and constraint stages disabled when nothing can touch, visual-only
// geoms, cameras and lights hidden); 0: the shipped model untouched.
void BM_BareMjStep(benchmark::State& state) {
  // 2: as flown, and loaded like a flight: each rotor pushing a quarter of the weight (ctrl and
  // act, which without quadsim's callbacks MuJoCo applies with unit gain along the rotor site's
  // z axis) from a tilted, turning start, so the rotor frames are not axis-aligned and the
  // actuator forces are not zero. MuJoCo's own work depends on that: mju_mulMatTVec (the
  // actuator moments and forces) skips zero entries, which makes an unactuated, level free fall
  // (0 and 1) about 15 % cheaper per step than any real flight of the same model.
  const bool loaded = state.range(0) == 2;
  const bool as_flown = state.range(0) >= 1;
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
  double total = 0.0, cpu = 0.0;
  long flights = 0;
  for (auto _ : state) {
    mj_resetData(m, d);
    for (int i = 0; i < m->nu; ++i) d->ctrl[i] = 0.0;
    d->qpos[m->jnt_qposadr[0] + 2] = 1e4;  // free fall, no floor contact
    if (loaded) {
      const double hover = quad->airframe().mass * quad->airframe().gravity / 4.0;
      for (int i = 0; i < m->nu; ++i) d->ctrl[i] = hover;
      for (int i = 0; i < m->na; ++i) d->act[i] = hover;
      const double half = 0.5 * 0.3;  // 0.3 rad about the axis (1, 1, 1)/sqrt(3)
      const int q = m->jnt_qposadr[0] + 3;
      d->qpos[q] = std::cos(half);
      for (int k = 1; k < 4; ++k) d->qpos[q + k] = std::sin(half) / std::sqrt(3.0);
      const int v = m->jnt_dofadr[0] + 3;
      d->qvel[v] = 0.2;
      d->qvel[v + 1] = -0.1;
      d->qvel[v + 2] = 0.3;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = ThreadCpu();
    for (long k = 0; k < n; ++k) mj_step(m, d);
    cpu += ThreadCpu() - c0;
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++flights;
    benchmark::DoNotOptimize(d->qpos[0]);
  }
  int warnings = 0;
  for (int i = 0; i < mjNWARNING; ++i) warnings += d->warning[i].number;
  state.counters["mujoco_warnings"] = warnings;
  state.counters["final_z"] = d->qpos[m->jnt_qposadr[0] + 2];
  mj_deleteData(d);
  InstallCallbacks();
  const double per = total / flights;
  if (as_flown && !loaded) {
    g_bare_seconds = per;
    g_bare_cpu = cpu / flights;
  }
  if (loaded) {
    g_loaded_seconds = per;
    g_loaded_cpu = cpu / flights;
  }
  state.counters["rtf"] = kDuration / per;
  state.counters["us_per_step"] = 1e6 * per / n;
}
BENCHMARK(BM_BareMjStep)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// The full closed loop through RunScenario (MuJoCo plant, flight loop in mjcb_control).
void BM_Flight(benchmark::State& state) {
  const Scenario s = FlightScenario();
  RunOptions o;
  o.keep_timeseries = false;
  double total = 0.0, cpu = 0.0;
  long flights = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = ThreadCpu();
    const RunResult r = RunScenario(s, o);
    cpu += ThreadCpu() - c0;
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++flights;
    if (r.status != FlightStatus::kOk) state.SkipWithError(ToString(r.status));
    benchmark::DoNotOptimize(r.iae[0]);
  }
  const double per = total / flights;
  state.counters["rtf"] = kDuration / per;
  state.counters["us_per_step"] = 1e6 * per / std::lround(kDuration / kDt);
  if (g_bare_seconds > 0) state.counters["ratio_to_bare"] = per / g_bare_seconds;
  if (g_loaded_seconds > 0) state.counters["ratio_to_loaded"] = per / g_loaded_seconds;
  if (g_bare_cpu > 0) state.counters["cpu_ratio_to_bare"] = cpu / flights / g_bare_cpu;
  if (g_loaded_cpu > 0) state.counters["cpu_ratio_to_loaded"] = cpu / flights / g_loaded_cpu;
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
