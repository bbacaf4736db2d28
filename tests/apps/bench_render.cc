// Rendering and video benchmark (issue 4 §6).
//
//   BM_Render/W/H/shadows        frames/s of the off-screen renderer alone (OSMesa, software)
//   BM_RenderEncode/W/H          frames/s rendered and encoded to H.264 MP4 (the video path)
//   BM_Flight20s/video           a 20 s set-point flight through RunScenario: video = 0 headless
//                                (the baseline, measured in the same run), 1 with a 1280x720
//                                30 fps chase video. Counters: wall_s, x_real_time (simulated s
//                                per wall s), cpu_s (CPU s of all threads), and for the video
//                                run x_headless (wall / baseline).
//
// Run: build with -DQUADSIM_BUILD_BENCH=ON, then  <build>/tests/bench_render
// Target (issue 4): the 720p30 video of a 20 s flight in <= 40 s wall on 2 cores.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <time.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "apps/render/renderer.h"
#include "apps/render/video.h"
#include "apps/run/runner.h"
#include "apps/io/scenario.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;

// CPU time of the whole process, all threads (OSMesa's llvmpipe and x264 run their own) [s]:
// less sensitive than wall time to other processes sharing the cores.
double ProcessCpu() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

std::string TmpPath(const std::string& name) {
  return (fs::temp_directory_path() / ("quadsim_bench_" + std::to_string(getpid()) + "_" + name))
      .string();
}

// The shipped model with the vehicle hovering at (0, 0.5, 3) and the circle scenario's paths.
struct Scene {
  Scene() {
    char err[1000] = "";
    m = mj_loadXML(DefaultModelPath().c_str(), nullptr, err, sizeof err);
    if (m == nullptr) {
      std::fprintf(stderr, "cannot load %s: %s\n", DefaultModelPath().c_str(), err);
      std::abort();
    }
    d = mj_makeData(m);
    d->qpos[0] = 0.0;
    d->qpos[1] = 0.5;
    d->qpos[2] = 3.0;
    mj_kinematics(m, d);
    for (int i = 0; i <= 600; ++i) {
      const double a = 2 * M_PI * i / 600.0;
      desired.emplace_back(0.5 * std::sin(a), 0.5 - 0.5 * std::cos(a), 3.0);
      if (i <= 300) flown.emplace_back(0.52 * std::sin(a), 0.5 - 0.52 * std::cos(a), 2.98);
    }
  }
  ~Scene() {
    mj_deleteData(d);
    mj_deleteModel(m);
  }
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::vector<Eigen::Vector3d> desired, flown;
  std::vector<std::string> left = {"time\t12.34 s", "mass\t1.50 kg", "controller\tbsmc (ideal)",
                                   "wind\tnone", "|e_p|\t0.012 m"};
  std::vector<std::string> right = {"w1\t351 rad/s", "w2\t350 rad/s", "w3\t352 rad/s",
                                    "w4\t349 rad/s"};
};

void BM_Render(benchmark::State& state) {
  Scene sc;
  RenderOptions opt;
  opt.shadows = state.range(2) != 0 ? RenderOptions::Shadows::kOn
                                    : RenderOptions::Shadows::kOff;
  Renderer r(sc.m, static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), opt);
  r.SetPaths(sc.desired, sc.flown);
  const double cpu0 = ProcessCpu();
  for (auto _ : state) {
    sc.d->time += 1.0 / 30;
    benchmark::DoNotOptimize(r.Render(sc.d, sc.left, sc.right).data());
  }
  state.counters["cpu_ms_per_frame"] = 1e3 * (ProcessCpu() - cpu0) / state.iterations();
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(r.gl_renderer());
}
BENCHMARK(BM_Render)
    ->Args({640, 480, 1})
    ->Args({640, 480, 0})
    ->Args({1280, 720, 1})
    ->Args({1280, 720, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(3.0);

void BM_RenderEncode(benchmark::State& state) {
  Scene sc;
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  Renderer r(sc.m, w, h);
  r.SetPaths(sc.desired, sc.flown);
  const std::string path = TmpPath("encode.mp4");
  int frames = 0;
  const double cpu0 = ProcessCpu();
  {
    VideoWriter writer(path, w, h);
    for (auto _ : state) {
      sc.d->time += 1.0 / 30;
      // the vehicle moves so that frames differ as in a real flight
      sc.d->qpos[0] = 0.5 * std::sin(sc.d->time);
      mj_kinematics(sc.m, sc.d);
      writer.WriteFrame(r.Render(sc.d, sc.left, sc.right));
      ++frames;
    }
    std::string error;
    if (!writer.Close(&error)) state.SkipWithError(error.c_str());
  }
  std::remove(path.c_str());
  state.counters["cpu_ms_per_frame"] = frames ? 1e3 * (ProcessCpu() - cpu0) / frames : 0.0;
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
}
// What costs what in the software renderer: BM_RenderCost/W/H/shadow_size/path_points/decor
// /skybox (shadow_size 0: no shadows; path_points: points of each of the two paths; decor:
// rotor decorations; skybox 0: plain background).
void BM_RenderCost(benchmark::State& state) {
  Scene sc;
  RenderOptions opt;
  opt.shadows = state.range(2) > 0 ? RenderOptions::Shadows::kOn
                                   : RenderOptions::Shadows::kOff;
  if (state.range(2) > 0) opt.shadow_size = static_cast<int>(state.range(2));
  opt.rotor_decor = state.range(4) != 0;
  opt.skybox = state.range(5) != 0;
  Renderer r(sc.m, static_cast<int>(state.range(0)), static_cast<int>(state.range(1)), opt);
  const size_t n = static_cast<size_t>(state.range(3));
  std::vector<Eigen::Vector3d> desired, flown;
  for (size_t i = 0; i < n; ++i) {
    desired.push_back(sc.desired[i * (sc.desired.size() - 1) / std::max<size_t>(1, n - 1)]);
    flown.push_back(sc.flown[i * (sc.flown.size() - 1) / std::max<size_t>(1, n - 1)]);
  }
  r.SetPaths(desired, flown);
  const double cpu0 = ProcessCpu();
  for (auto _ : state) {
    sc.d->time += 1.0 / 30;
    benchmark::DoNotOptimize(r.Render(sc.d, sc.left, sc.right).data());
  }
  state.counters["cpu_ms_per_frame"] = 1e3 * (ProcessCpu() - cpu0) / state.iterations();
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderCost)
    ->Args({1280, 720, 1024, 600, 1, 1})
    ->Args({1280, 720, 0, 600, 1, 1})
    ->Args({1280, 720, 1024, 0, 1, 1})
    ->Args({1280, 720, 1024, 600, 0, 1})
    ->Args({1280, 720, 0, 600, 1, 0})
    ->Args({1280, 720, 0, 0, 0, 1})
    ->Args({640, 480, 1024, 600, 1, 1})
    ->Args({640, 480, 0, 600, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(2.0);

BENCHMARK(BM_RenderEncode)
    ->Args({640, 480})
    ->Args({1280, 720})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(3.0);

double g_headless_wall = 0.0;  // the baseline of BM_Flight20s/1, measured by BM_Flight20s/0

void BM_Flight20s(benchmark::State& state) {
  const bool video = state.range(0) != 0;
  Scenario s = LoadScenario(ScenarioDir() + "/setpoint.yaml",
                            {"duration=20", "video.width=1280", "video.height=720",
                             "video.fps=30", "video.camera=chase"});
  const std::string mp4 = TmpPath("flight.mp4");
  double wall = 0.0, t_end = 0.0, cpu = 0.0;
  int frames = 0;
  for (auto _ : state) {
    const double cpu0 = ProcessCpu();
    RunOptions o;
    o.keep_timeseries = true;  // as quadsim run does
    if (video) o.video_path = mp4;
    const RunResult r = RunScenario(s, o);
    if (r.status != FlightStatus::kOk) {
      state.SkipWithError(("flight: " + std::string(ToString(r.status)) + " " + r.error).c_str());
      break;
    }
    cpu = ProcessCpu() - cpu0;
    wall = r.wall_time;
    t_end = r.t_end;
    frames = r.frames;
  }
  std::remove(mp4.c_str());
  if (!video) g_headless_wall = wall;
  state.counters["wall_s"] = wall;
  // CPU seconds of all threads: on an otherwise idle 2-core machine the wall time lies between
  // cpu_s / 2 and cpu_s
  state.counters["cpu_s"] = cpu;
  state.counters["x_real_time"] = wall > 0 ? t_end / wall : 0.0;
  if (video) {
    state.counters["frames"] = frames;
    state.counters["frames_per_s"] = wall > 0 ? frames / wall : 0.0;
    if (g_headless_wall > 0) state.counters["x_headless"] = wall / g_headless_wall;
  }
}
// headless first: it is the video run's baseline
BENCHMARK(BM_Flight20s)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
}  // namespace quadsim

BENCHMARK_MAIN();
