// Cost of the quadsim plugin: steps per second of the quadrotor with the plugin's callbacks
// against bare mj_step on the same mjModel and integrator (callbacks uninstalled), measured
// alternately in the same benchmark run so that machine load affects both alike.
//
// Counters (per benchmark row):
//   bare_steps_per_s    bare mj_step, callbacks null (the rotors then produce no force)
//   plugin_steps_per_s  mj_step with the plugin (rotors, BLDC, gyro; wind when named)
//   time_ratio          plugin step time / bare step time
//   overhead_pct        100 * (time_ratio - 1); issue 2 target: <= 25 % for RK4
// BM_CallbacksPerStage times the callbacks alone (ns per integrator stage): the plugin's share
// of a step, below the run-to-run noise (+-3 %) of the mj_step comparison.
//
// Run: build with -DQUADSIM_BUILD_BENCH=ON, then
//   ./tests/bench_plugin --benchmark_min_time=2
#include <time.h>

#include <memory>
#include <string>

#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include "controller/wind/wind.h"
#include "plugin/quad_model.h"

namespace quadsim {
namespace {

constexpr int kChunk = 2000;  // steps per timed chunk (2 s of flight at dt = 1e-3)

struct Bench {
  std::unique_ptr<QuadModel> quad;
  std::unique_ptr<Disturbance> wind;
  mjData* d = nullptr;
  RunContext ctx;

  Bench(int integrator, ActuationMode mode, bool with_wind, bool no_contact = false) {
    quad = QuadModel::Load(std::string(QUADSIM_SOURCE_DIR) + "/models/quadrotor.xml");
    quad->SetMode(mode);
    quad->mutable_model()->opt.integrator = integrator;
    // as apps/run/runner.cc does when no geom pair can touch: the bare step gets cheaper, so the
    // plugin's share grows
    if (no_contact) quad->mutable_model()->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_CONSTRAINT;
    if (with_wind) {
      WindConfig cfg;
      cfg.type = "gust";
      cfg.amplitude = Eigen::Vector3d(2, 3, 5);
      std::string err;
      wind = cfg.Make(&err);
    }
    d = mj_makeData(quad->model());
  }
  ~Bench() { mj_deleteData(d); }

  // Hover at 1 m with a small attitude disturbance, so the gyro term and the rotor torques work.
  void Reset() {
    mj_resetData(quad->model(), d);
    ctx.quad = quad.get();
    ctx.disturbance = wind.get();
    AttachContext(d, &ctx);
    State x0;
    x0.p_W.z() = 1.0;
    x0.w_B = Eigen::Vector3d(0.05, -0.05, 0.02);
    const double h = quad->airframe().HoverSpeed();
    const Eigen::Vector4d omega(h + 0.5, h - 0.5, h + 0.3, h - 0.3);
    SetInitialState(*quad, x0, omega, d);
    mj_forward(quad->model(), d);
  }

  static double ThreadCpuSeconds() {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
  }

  // Thread CPU seconds for kChunk steps.
  double TimeChunk() {
    Reset();
    const mjModel* m = quad->model();
    const double t0 = ThreadCpuSeconds();
    for (int k = 0; k < kChunk; ++k) mj_step(m, d);
    const double t1 = ThreadCpuSeconds();
    benchmark::DoNotOptimize(d->qpos[2]);
    return t1 - t0;
  }
};

// range(0): integrator (mjINT_EULER / mjINT_RK4); range(1): 0 ideal, 1 bldc; range(2): wind;
// range(3): contacts and constraints disabled.
void BM_PluginVsBare(benchmark::State& state) {
  Bench b(static_cast<int>(state.range(0)),
          state.range(1) ? ActuationMode::kBldc : ActuationMode::kIdeal, state.range(2) != 0,
          state.range(3) != 0);
  double bare = 0.0, plugin = 0.0;
  long chunks = 0;
  for (auto _ : state) {
    for (int pass = 0; pass < 2; ++pass) {
      if ((pass + chunks) % 2 == 0) {
        UninstallCallbacks();
        bare += b.TimeChunk();
      } else {
        InstallCallbacks();
        plugin += b.TimeChunk();
      }
    }
    ++chunks;
  }
  InstallCallbacks();
  const double steps = static_cast<double>(chunks) * kChunk;
  state.counters["bare_steps_per_s"] = steps / bare;
  state.counters["plugin_steps_per_s"] = steps / plugin;
  state.counters["time_ratio"] = plugin / bare;
  state.counters["overhead_pct"] = 100.0 * (plugin / bare - 1.0);
  state.SetLabel(std::string(state.range(0) == mjINT_RK4 ? "RK4" : "Euler") +
                 (state.range(1) ? " bldc" : " ideal") + (state.range(2) ? " +gust" : "") +
                 (state.range(3) ? " nocontact" : ""));
}

// The callbacks alone, as MuJoCo calls them in one integrator stage (act_dyn, act_gain, act_bias
// per actuator, passive, control), through the installed mjcb_* pointers on a hovering state.
// RK4 has 4 stages per step, Euler 1; compare with 1e9 / bare_steps_per_s ns per step.
void BM_CallbacksPerStage(benchmark::State& state) {
  Bench b(mjINT_RK4, state.range(0) ? ActuationMode::kBldc : ActuationMode::kIdeal,
          state.range(1) != 0);
  InstallCallbacks();
  b.Reset();
  const mjModel* m = b.quad->model();
  mjData* d = b.d;
  for (auto _ : state) {
    mjtNum sum = 0;
    for (int i = 0; i < m->nu; ++i) {
      sum += mjcb_act_dyn(m, d, i) + mjcb_act_gain(m, d, i) + mjcb_act_bias(m, d, i);
    }
    mjcb_passive(m, d);
    mjcb_control(m, d);
    benchmark::DoNotOptimize(sum);
    benchmark::DoNotOptimize(d->qfrc_passive[3]);
  }
  state.SetLabel(std::string(state.range(0) ? "bldc" : "ideal") + (state.range(1) ? " +gust" : ""));
}

BENCHMARK(BM_CallbacksPerStage)
    ->ArgNames({"bldc", "wind"})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Unit(benchmark::kNanosecond);

BENCHMARK(BM_PluginVsBare)
    ->ArgNames({"integrator", "bldc", "wind", "nocontact"})
    ->Args({mjINT_RK4, 0, 0, 0})
    ->Args({mjINT_RK4, 1, 0, 0})
    ->Args({mjINT_RK4, 0, 1, 0})
    ->Args({mjINT_RK4, 0, 0, 1})
    ->Args({mjINT_RK4, 1, 1, 1})
    ->Args({mjINT_EULER, 0, 0, 0})
    ->Args({mjINT_EULER, 1, 0, 0})
    ->Args({mjINT_EULER, 0, 1, 0})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace quadsim

BENCHMARK_MAIN();
