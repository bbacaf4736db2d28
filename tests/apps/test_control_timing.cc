// The scenario keys `control_rate` and `control_delay` (apps/scenarios/README.md): read by the
// one reader (bad input: exit 2 naming file, line and key, nothing written), settable with
// --set in run and in the studies, and flown by both plants alike.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/io/scenario.h"
#include "apps/run/runner.h"
#include "apps/study/studies.h"
#include "controller/sim/analytic_flight_plant.h"
#include "test_util.h"

namespace quadsim {
namespace {

using testing_util::Quadsim;
using testing_util::TempDir;

const std::string kSource = QUADSIM_SOURCE_DIR;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string ErrorOf(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    ParseScenario(yaml, "timing.yaml", ".", overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(ControlTiming, TheReaderAcceptsStageAndRatesOfWholeSteps) {
  EXPECT_EQ(ParseScenario("dt: 0.001\n", "t.yaml", ".").control_rate, 0.0);
  EXPECT_EQ(ParseScenario("control_rate: stage\n", "t.yaml", ".").control_rate, 0.0);
  const Scenario s = ParseScenario("control_rate: 250\ncontrol_delay: 0.004\n", "t.yaml", ".");
  EXPECT_EQ(s.control_rate, 250.0);
  EXPECT_EQ(s.control_delay, 0.004);
  EXPECT_EQ(ParseScenario("dt: 0.001\n", "t.yaml", ".", {"control_rate=500"}).control_rate, 500.0);
  EXPECT_EQ(ParseScenario("dt: 0.0005\ncontrol_rate: 2000\n", "t.yaml", ".").control_rate, 2000.0);
}

TEST(ControlTiming, TheReaderRefusesBadTimingNamingLineAndKey) {
  std::string e = ErrorOf("dt: 0.001\ncontrol_rate: 300\n");
  EXPECT_NE(e.find("timing.yaml:2: key 'control_rate'"), std::string::npos) << e;
  EXPECT_NE(e.find("whole number of steps"), std::string::npos) << e;
  e = ErrorOf("control_rate: 2000\n");  // half a step
  EXPECT_NE(e.find("timing.yaml:1: key 'control_rate'"), std::string::npos) << e;
  e = ErrorOf("control_rate: fast\n");
  EXPECT_NE(e.find("key 'control_rate'"), std::string::npos) << e;
  EXPECT_NE(e.find("'stage' or a rate in Hz"), std::string::npos) << e;
  e = ErrorOf("control_rate: -250\n");
  EXPECT_NE(e.find("key 'control_rate'"), std::string::npos) << e;
  e = ErrorOf("control_rate: [250]\n");
  EXPECT_NE(e.find("key 'control_rate'"), std::string::npos) << e;
  e = ErrorOf("control_rate: 250\ncontrol_delay: 0.0015\n");
  EXPECT_NE(e.find("timing.yaml:2: key 'control_delay'"), std::string::npos) << e;
  EXPECT_NE(e.find("whole number of steps"), std::string::npos) << e;
  e = ErrorOf("control_delay: 0.002\n");  // with stage
  EXPECT_NE(e.find("key 'control_delay'"), std::string::npos) << e;
  EXPECT_NE(e.find("needs a control_rate"), std::string::npos) << e;
  e = ErrorOf("control_rate: 250\ncontrol_delay: -0.001\n");
  EXPECT_NE(e.find("key 'control_delay'"), std::string::npos) << e;
  e = ErrorOf("dt: 0.001\n", {"control_rate=300"});
  EXPECT_NE(e.find("--set control_rate=300"), std::string::npos) << e;
}

TEST(ControlTiming, RunRefusesABadRateWithExitTwoAndWritesNothing) {
  TempDir tmp("quadsim_timing");
  const auto r = Quadsim("run '" + kSource + "/apps/scenarios/setpoint.yaml' --out '" +
                         tmp.Path("out") + "' --no-video --quiet --set control_rate=300");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("control_rate"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(tmp.Path("out")));
}

// Both plants fly a sampled controller alike: 250 Hz with a 4 ms delay on the circle with the
// backstepping law (BSMC's high-gain sign() attitude loop diverges at that timing), the
// IAE of X, Y, Z within 0.5 % (the tolerance of the stage-evaluated plants' agreement in
// test_closed_loop: independent integrations of the same equations, differing by how sign()
// switches).
TEST(ControlTiming, BothPlantsFlyASampledControllerAlike) {
  const Scenario s = LoadScenario(kSource + "/apps/scenarios/bsc.yaml",
                                  {"video.enabled=false", "figures.enabled=false", "duration=8",
                                   "control_rate=250", "control_delay=0.004"});
  FlyOptions o;
  o.final_error = false;
  const Flight m = Fly(s, o);
  o.plant = StudyPlant::kAnalytic;
  const Flight a = Fly(s, o);
  ASSERT_EQ(m.status, FlightStatus::kOk) << m.error;
  ASSERT_EQ(a.status, FlightStatus::kOk) << a.error;
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(m.iae[c], a.iae[c], 0.005 * a.iae[c]) << ChannelName(c);
    std::printf("[ timing ] %s IAE: MuJoCo %.6f analytic %.6f (%.4f %%)\n", ChannelName(c),
                m.iae[c], a.iae[c], 100.0 * (m.iae[c] - a.iae[c]) / a.iae[c]);
  }
  // and the timing matters: the same flight at every stage differs (not a silent no-op)
  Scenario stage = s;
  stage.control_rate = 0.0;
  stage.control_delay = 0.0;
  const Flight st = Fly(stage, o);
  EXPECT_NE(st.iae[3], a.iae[3]);
}

// Honest logs (issue 11): in the shipped set point's steady hover (15-20 s: level, phi and
// theta ~1e-5 rad) the airframe receives zero torque and four equal rotors, and the logs must
// say so: the logged tau_phi, tau_theta averaged over 15-20 s below 0.01 N m (a first-stage
// sample logged +0.341 / -0.125 N m there, while a level vehicle's mean torque is ~0: 0.01 N m
// is 3 % of that bias and ~1 % of the sign() switching amplitude), and the four logged rotor
// speeds (their means over the window) within 1 % of each other (first-stage logs: 281 / 400 /
// 266 / 428 rad/s, where the hover speed is 351 rad/s).
TEST(HonestLogs, TheSetPointsSteadyHoverLogsZeroTorqueAndEqualRotors) {
  const Scenario s = LoadScenario(kSource + "/apps/scenarios/setpoint.yaml",
                                  {"video.enabled=false", "figures.enabled=false"});
  const RunResult r = RunScenario(s);
  ASSERT_EQ(r.status, FlightStatus::kOk) << r.error;
  const TimeSeries& ts = r.timeseries;
  const int t = ts.Index("t"), tp = ts.Index("tau_phi"), tt = ts.Index("tau_theta");
  const int w[4] = {ts.Index("w1"), ts.Index("w2"), ts.Index("w3"), ts.Index("w4")};
  double sum_p = 0.0, sum_t = 0.0, sum_w[4] = {0, 0, 0, 0};
  int n = 0;
  for (std::size_t row = 0; row < ts.rows(); ++row) {
    if (ts.At(row, t) < 15.0 - 1e-9) continue;
    sum_p += ts.At(row, tp);
    sum_t += ts.At(row, tt);
    for (int i = 0; i < 4; ++i) sum_w[i] += ts.At(row, w[i]);
    ++n;
  }
  ASSERT_GT(n, 4000);
  const double mean_p = sum_p / n, mean_t = sum_t / n;
  double lo = 1e300, hi = 0.0;
  for (double v : sum_w) {
    lo = std::min(lo, v / n);
    hi = std::max(hi, v / n);
  }
  std::printf("[ honest logs ] 15-20 s: tau_phi %.3g, tau_theta %.3g N m; rotors %.2f .. %.2f rad/s\n",
              mean_p, mean_t, lo, hi);
  EXPECT_LT(std::abs(mean_p), 0.01);
  EXPECT_LT(std::abs(mean_t), 0.01);
  EXPECT_LT((hi - lo) / lo, 0.01);
  // metrics.json reports the infeasible commands (ideal mode)
  const auto& rotor = r.metrics["rotor"];
  ASSERT_TRUE(rotor.contains("infeasible")) << rotor.dump();
  EXPECT_TRUE(rotor["infeasible"].contains("time"));
  EXPECT_TRUE(rotor["infeasible"].contains("fraction"));
  EXPECT_TRUE(rotor["infeasible"].contains("first"));
  EXPECT_EQ(rotor["saturated_fraction"].size(), 4u);
  EXPECT_EQ(rotor["first_saturated"].size(), 4u);
  EXPECT_EQ(rotor["time_saturated"].size(), 4u);  // kept
}

// The last row (t = D, no step follows) follows the row contract (issue 20 item 2): its command
// columns are those of the step it closes (step N - 1, docs/contracts.md), not a fresh law
// evaluation. In the set point's steady hover a fresh first-stage evaluation of the sign() law
// logged tau_phi = 0.341 N m and rotors 281/400/266/428 rad/s at t = 20 s (stage timing),
// against ~1e-4 N m and 351.1 rad/s in the rows before. Given the set point on both plants and
// both timings, when the flight ends, then the last row's T, tau and rotor speeds equal the
// previous row's (the same step: exactly); at stage timing they are a hover's: |tau_phi|, |tau_theta| < 0.01 N m (the bound
// of the test above: ~1 % of the switching amplitude) and the four rotors within 1 % of each
// other. (Sampled at 1000 Hz the sign() loops switch from step to step, +-0.356 N m and rotors
// 280/410 rad/s alternating every row: a row contract cannot make that a hover, and the old
// fresh evaluation there was the next row of the alternation.)
TEST(HonestLogs, TheLastRowHoldsTheCommandOfTheStepItCloses) {
  for (const char* rate : {"stage", "1000"}) {
    for (StudyPlant plant : {StudyPlant::kMujoco, StudyPlant::kAnalytic}) {
      SCOPED_TRACE(std::string("control_rate ") + rate + ", " + ToString(plant));
      const Scenario s = LoadScenario(
          kSource + "/apps/scenarios/setpoint.yaml",
          {"video.enabled=false", "figures.enabled=false", std::string("control_rate=") + rate});
      FlyOptions o;
      o.plant = plant;
      o.final_error = false;
      o.trace_dt = s.dt;  // every step
      const Flight f = Fly(s, o);
      ASSERT_EQ(f.status, FlightStatus::kOk) << f.error;
      const TimeSeries& ts = f.trace;
      ASSERT_GT(ts.rows(), 1002u);
      const std::size_t last = ts.rows() - 1;
      EXPECT_EQ(ts.At(last, ts.Index("t")), 20.0);
      for (const char* c : {"T", "tau_phi", "tau_theta", "tau_psi", "w1", "w2", "w3", "w4"}) {
        const int col = ts.Index(c);
        // the step it closes is the row before's: its command exactly (before: a fresh
        // first-stage evaluation, the spike at the right edge of every figure)
        EXPECT_EQ(ts.At(last, col), ts.At(last - 1, col)) << c;
      }
      if (std::string(rate) != "stage") continue;
      EXPECT_LT(std::abs(ts.At(last, ts.Index("tau_phi"))), 0.01);
      EXPECT_LT(std::abs(ts.At(last, ts.Index("tau_theta"))), 0.01);
      double lo = 1e300, hi = 0.0;
      for (const char* c : {"w1", "w2", "w3", "w4"}) {
        lo = std::min(lo, ts.At(last, ts.Index(c)));
        hi = std::max(hi, ts.At(last, ts.Index(c)));
      }
      EXPECT_LT((hi - lo) / lo, 0.01) << lo << " .. " << hi;
    }
  }
}

// Stage timing with sign() switching biases the logged body rates (issue 20 item 3). In the set
// point's level hover (15-20 s: the attitude is constant to ~1e-12 rad, so the true body rates
// are 0) the law switches between the RK4 stages so that the stage-weighted rate is zero while
// the end-of-step rate, which the log holds, is not. Measured here (the numbers of
// docs/control.md, "Stage timing and sign()"): the mean logged p, q, r over 15-20 s on MuJoCo and
// on the analytic plant at dt = 1 ms, and on the analytic plant at 0.5 and 0.25 ms and at the
// fine-step reference 0.1 ms. Given the attitude still (range < 1e-9 rad), the bias is first
// order in dt: |p| at dt over |p| at dt/2 within [1.8, 2.2] (measured 2.07 and 2.04 on MuJoCo),
// at 0.1 ms at most 0.15x its 1 ms value (measured 0.094x); at dt = 1 ms it is 0.01-0.03 rad/s
// on both plants (measured -0.0156 on both); sampled at 1000 Hz (switching from step to step,
// not within one: the rates alternate and average out) below 1 % of it (measured 1e-5 rad/s).
TEST(StageSwitching, BiasesTheLoggedBodyRatesInProportionToDt) {
  struct Mean {
    Eigen::Vector3d w = Eigen::Vector3d::Zero();  // mean logged p, q, r over 15-20 s
    double attitude_range = 0.0;                  // rad, max - min of phi, theta over 15-20 s
  };
  auto hover = [](bool mujoco, const std::vector<std::string>& sets) {
    std::vector<std::string> all = {"video.enabled=false", "figures.enabled=false"};
    all.insert(all.end(), sets.begin(), sets.end());
    const Scenario s = LoadScenario(kSource + "/apps/scenarios/setpoint.yaml", all);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
    int n = 0;
    auto add = [&](const FlightSample& x) {
      if (x.t < 15.0 - 1e-9) return;
      sum += x.x.w_B;
      lo = lo.cwiseMin(x.x.euler.head<2>());
      hi = hi.cwiseMax(x.x.euler.head<2>());
      ++n;
    };
    struct Observer : FlightObserver {
      std::function<void(const FlightSample&)> fn;
      void OnSample(const FlightSample& x, long long, bool) override { fn(x); }
    } observer;
    observer.fn = add;
    if (mujoco) {
      RunOptions o;
      o.observer = &observer;
      const RunResult r = RunScenario(s, o);
      EXPECT_EQ(r.status, FlightStatus::kOk) << r.error;
    } else {
      const Airframe airframe = StudyPlantAirframe(s);
      std::unique_ptr<FlightLoop> loop = MakeFlightLoop(s, airframe);
      AnalyticFlightPlant plant(airframe);
      FlightSpec spec;
      spec.duration = s.duration;
      spec.dt = s.dt;
      spec.control_rate = s.control_rate;
      spec.x0.p_W = s.initial.position;
      spec.x0.euler = s.initial.euler;
      spec.omega0 = Eigen::Vector4d::Constant(airframe.HoverSpeed());
      const FlightOutcome out = quadsim::Fly(&plant, loop.get(), spec, {&observer});
      EXPECT_EQ(out.metrics.status, FlightStatus::kOk) << out.metrics.status_reason;
    }
    Mean m;
    m.w = sum / std::max(1, n);
    m.attitude_range = (hi - lo).maxCoeff();
    return m;
  };
  const Mean mj = hover(true, {});
  const Mean a1 = hover(false, {});
  const Mean a2 = hover(false, {"dt=0.0005"});
  const Mean a4 = hover(false, {"dt=0.00025"});
  const Mean a10 = hover(false, {"dt=0.0001"});
  const Mean sampled = hover(false, {"control_rate=1000"});
  const Mean sampled_mj = hover(true, {"control_rate=1000"});
  auto print = [](const char* what, const Mean& m) {
    std::printf("[ stage bias ] %-26s p q r %+.4e %+.4e %+.4e rad/s (attitude range %.1e rad)\n",
                what, m.w.x(), m.w.y(), m.w.z(), m.attitude_range);
  };
  print("MuJoCo, dt 1 ms", mj);
  print("analytic, dt 1 ms", a1);
  print("analytic, dt 0.5 ms", a2);
  print("analytic, dt 0.25 ms", a4);
  print("analytic, dt 0.1 ms", a10);
  print("analytic, 1000 Hz", sampled);
  print("MuJoCo, 1000 Hz", sampled_mj);
  for (const Mean* m : {&mj, &a1, &a2, &a4, &a10, &sampled, &sampled_mj}) {
    EXPECT_LT(m->attitude_range, 1e-9);
  }
  for (const Mean* m : {&mj, &a1}) {
    EXPECT_GT(std::abs(m->w.x()), 0.01);
    EXPECT_LT(std::abs(m->w.x()), 0.03);
  }
  EXPECT_GT(std::abs(a1.w.x()) / std::abs(a2.w.x()), 1.8);
  EXPECT_LT(std::abs(a1.w.x()) / std::abs(a2.w.x()), 2.2);
  EXPECT_GT(std::abs(a2.w.x()) / std::abs(a4.w.x()), 1.8);
  EXPECT_LT(std::abs(a2.w.x()) / std::abs(a4.w.x()), 2.2);
  EXPECT_LT(a10.w.norm(), 0.15 * a1.w.norm());
  EXPECT_LT(sampled.w.norm(), 0.01 * a1.w.norm());
  EXPECT_LT(sampled_mj.w.norm(), 0.01 * mj.w.norm());
}

// The warning of stage timing with a switching law (issue 20 item 3): in the run's stderr (a
// pipe here, not a terminal) and in metrics.json `warnings`, for the shipped set point (BSMC,
// sign() in phi, theta, psi, stage, RK4); none with control_rate: 1000, none for BSC (no
// switching term).
TEST(StageSwitching, TheRunWarnsOnStderrAndInMetrics) {
  TempDir tmp("quadsim_stage_warning");
  const std::string path = kSource + "/apps/scenarios/setpoint.yaml";
  auto run = [&](const std::string& out, const std::string& extra) {
    return Quadsim("run '" + path + "' --out '" + tmp.Path(out) +
                   "' --no-video --set duration=0.2 --set figures.enabled=false " + extra);
  };
  const auto r = run("stage", "");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: control_rate: stage with sign() in the phi, theta, psi"),
            std::string::npos)
      << r.output;
  const nlohmann::json m = nlohmann::json::parse(ReadFile(tmp.Path("stage") + "/metrics.json"));
  ASSERT_TRUE(m.contains("warnings")) << m.dump();
  ASSERT_EQ(m["warnings"].size(), 1u);
  EXPECT_EQ(m["warnings"][0].get<std::string>().rfind("control_rate: stage with sign()", 0), 0u);
  EXPECT_FALSE(m.contains("airframe_warnings"));
  const auto quiet = run("quiet", "--quiet");  // a warning is not progress: --quiet keeps it
  EXPECT_NE(quiet.output.find("warning: control_rate: stage"), std::string::npos) << quiet.output;
  const auto sampled = run("sampled", "--set control_rate=1000");
  ASSERT_EQ(sampled.exit_code, 0) << sampled.output;
  EXPECT_EQ(sampled.output.find("sign()"), std::string::npos) << sampled.output;
  EXPECT_FALSE(nlohmann::json::parse(ReadFile(tmp.Path("sampled") + "/metrics.json"))
                   .contains("warnings"));
  EXPECT_EQ(StageSwitchingWarning(LoadScenario(kSource + "/apps/scenarios/bsc.yaml")), "");
  EXPECT_NE(StageSwitchingWarning(LoadScenario(kSource + "/apps/scenarios/smc.yaml")), "");
  EXPECT_EQ(StageSwitchingWarning(LoadScenario(path, {"integrator=euler"})), "");
}

}  // namespace
}  // namespace quadsim
