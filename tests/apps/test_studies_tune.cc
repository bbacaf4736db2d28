// quadsim tune (apps/study/study_tune.h) and the study flights it uses (apps/study/studies.h): the analytic
// study plant against the timing contract and the MuJoCo runner, reproducibility for any thread
// count, the gains file round trip, and bad tune files.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "apps/io/outputs.h"
#include "apps/io/scenario.h"
#include "apps/study/studies.h"
#include "apps/study/study_tune.h"
#include "controller/control/flight_loop.h"
#include "controller/sim/metrics.h"
#include "controller/vehicle/analytic_plant.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;

std::string Circle() { return ScenarioDir() + "/circle.yaml"; }

// A tune file in a temporary folder next to which relative paths resolve.
class TuneFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("quadsim_test_tune_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  std::string TinyTune(const std::string& extra = "") {
    return "controller: bsmc\n"
           "gains: " + ScenarioDir() + "/../gains/thesis.yaml\n"
           "init: start\n"
           "tune: [c_x, k_x, h_x, c_z, k_z]\n"
           "bounds: [0, 100]\n"
           "plant: analytic\n"
           "duration: 1.5\n"
           "verify: false\n"
           "scenarios:\n"
           "  - {file: " + Circle() + ", weight: 1}\n"
           "  - {file: " + Circle() + ", weight: 0.5, set: {mass: 10}}\n"
           "pso: {swarm: 6, iterations: 3, seed: 11}\n" + extra;
  }
  fs::path dir_;
};

// GIVEN the thesis circle at 1.5 kg, 5 s
// THEN the study's analytic flight (the flight engine, controller/sim/flight.h) equals the timing
// contract of controller/control/flight_loop.h written out here by hand on AnalyticPlant::StepRK4
// (commit at the start of each step, Compute at every RK4 stage, the first stage's log recorded,
// ideal rotor speeds as sqrt of the RK4-weighted mean of max(u, 0) of the step's stages) to
// 1e-12 relative: the same arithmetic.
TEST(StudyFly, AnalyticFollowsTheTimingContract) {
  const Scenario s = LoadScenario(Circle(), {"duration=5"});
  FlyOptions o;
  o.plant = StudyPlant::kAnalytic;
  const Flight f = Fly(s, o);
  ASSERT_EQ(f.status, FlightStatus::kOk);

  const Airframe airframe = StudyPlantAirframe(s);  // what the MJCF says, mass 1.5 kg
  const std::unique_ptr<FlightLoop> loop = MakeFlightLoop(s, airframe);  // as the runner does
  const AnalyticPlant plant(airframe);
  PlantState x;
  x.body.euler = s.initial.euler;
  x.omega = Eigen::Vector4d::Constant(airframe.HoverSpeed());
  loop->Reset();
  MetricsConfig mc;
  mc.omega_max = airframe.omega_max;
  MetricsAccumulator metrics(mc);
  const long n = std::lround(5.0 / s.dt);
  Eigen::Vector4d closed = Eigen::Vector4d::Zero();  // the last step's effective squares
  for (long k = 0; k <= n; ++k) {
    const double t = k * s.dt;
    if (k < n) loop->CommitStep(t, x.body, x.omega);
    FlightSample sample;
    sample.t = t;
    sample.x = x.body;
    loop->Compute(t, x.body, x.omega, &sample.log);
    // ideal rotor speeds: sqrt of the RK4-weighted mean of max(u, 0) over the step's stages
    // (the final sample: those of the step it closes)
    Eigen::Vector4d positive = closed;
    if (k < n) {
      const double b[4] = {1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6};
      int stage = 0;
      positive.setZero();
      plant.StepRK4(
          t, s.dt,
          [&](double ts, const PlantState& xs) {
            const ActuatorCommand c = loop->Compute(ts, xs.body, xs.omega, nullptr);
            positive += b[stage++] * c.u.cwiseMax(0.0);
            return c;
          },
          &x);
      closed = positive;
    }
    sample.omega = positive.cwiseSqrt();
    metrics.Add(sample);
    if (k == n) break;
  }
  const MetricsResult ref = metrics.Finish();
  for (int c = 0; c < 6; ++c) {
    EXPECT_NEAR(f.iae[c], ref.channel[c].iae, 1e-12 * (1 + ref.channel[c].iae)) << "channel " << c;
  }
  EXPECT_NEAR(f.peak_rotor_speed, ref.peak_omega.maxCoeff(), 1e-9);
}

// GIVEN the thesis circle, 5 s, on both plants
// THEN the position IAE agree within 0.5 % (the closed-loop agreement the controller issue
// requires of MuJoCo vs the analytic plant), the statuses agree, and the trace has rows every
// 10 ms with the docs/contracts.md columns.
TEST(StudyFly, AnalyticAgreesWithMujoco) {
  const Scenario s = LoadScenario(Circle(), {"duration=5"});
  FlyOptions o;
  o.trace_dt = 0.01;
  o.plant = StudyPlant::kMujoco;
  const Flight m = Fly(s, o);
  o.plant = StudyPlant::kAnalytic;
  const Flight a = Fly(s, o);
  ASSERT_EQ(m.status, FlightStatus::kOk);
  ASSERT_EQ(a.status, FlightStatus::kOk);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.iae[c], m.iae[c], 5e-3 * m.iae[c]) << "channel " << c;
  EXPECT_EQ(a.trace.columns, TraceColumns());
  EXPECT_EQ(m.trace.columns, TraceColumns());
  EXPECT_EQ(a.trace.rows(), 501u);
  EXPECT_EQ(m.trace.rows(), 501u);
  EXPECT_DOUBLE_EQ(a.trace.At(100, 0), 1.0);
  EXPECT_TRUE(std::isfinite(a.final_error));
}

// GIVEN a flight that diverges THEN its cost is P (2 - t_fail / D): above every flying cost,
// smaller for a longer flight.
TEST(TuneCost, FailuresCostMoreTheEarlierTheyFail) {
  TuneSpec spec;
  spec.failure_penalty = 1000;
  Flight ok;
  ok.duration = 20;
  ok.iae << 1, 2, 3, 0.1, 0.2, 0.3;
  EXPECT_DOUBLE_EQ(FlightCost(spec, ok), 6.6);
  Flight early = ok, late = ok;
  early.status = late.status = FlightStatus::kDiverged;
  early.status_time = 2;
  late.status_time = 15;
  EXPECT_DOUBLE_EQ(FlightCost(spec, early), 1900);
  EXPECT_DOUBLE_EQ(FlightCost(spec, late), 1250);
  Flight error = ok;
  error.status = FlightStatus::kError;
  EXPECT_DOUBLE_EQ(FlightCost(spec, error), 2000);
}

// GIVEN a tiny tune (6 particles, 3 iterations, 2 scenarios of 1.5 s)
// WHEN it runs on 1 and on 2 threads
// THEN the histories, the best gains and every flight are bit-identical; the best is no worse
// than the start gains (particle 0); the reported start objective equals the weighted sum of
// its flights.
TEST_F(TuneFileTest, OneAndTwoThreadsIdentical) {
  const TuneSpec spec = ParseTuneSpec(TinyTune(), (dir_ / "tiny.yaml").string(), dir_.string());
  ASSERT_EQ(spec.names.size(), 5u);
  ASSERT_EQ(spec.scenarios.size(), 2u);
  EXPECT_DOUBLE_EQ(spec.scenarios[1].scenario.duration, 1.5);
  const TuneResult one = RunTune(spec, 1);
  const TuneResult two = RunTune(spec, 2);
  EXPECT_EQ(one.pso.history, two.pso.history);
  EXPECT_EQ(one.pso.best, two.pso.best);
  EXPECT_EQ(one.best.ToVector(), two.best.ToVector());
  EXPECT_EQ(one.swarm_median, two.swarm_median);
  EXPECT_EQ(one.flights, two.flights);
  EXPECT_EQ(one.pso.history.size(), 4u);
  EXPECT_LE(one.best_eval.cost, one.start_eval.cost);
  EXPECT_DOUBLE_EQ(one.best_eval.cost, one.pso.best_cost);
  const double j = one.start_eval.costs[0] + 0.5 * one.start_eval.costs[1];
  EXPECT_DOUBLE_EQ(one.start_eval.cost, j);
  // the untuned gains are the start's
  const Eigen::VectorXd vs = spec.start.ToVector(), vb = one.best.ToVector();
  const auto names = spec.start.Names();
  for (int i = 0; i < vs.size(); ++i) {
    if (std::find(spec.names.begin(), spec.names.end(), names[i]) == spec.names.end()) {
      EXPECT_EQ(vs[i], vb[i]) << names[i];
    }
  }
}

// GIVEN a finished tune WHEN its outputs are written THEN gains.yaml loads as a gains file
// with exactly the best gains, a scenario using it flies with the reported objective, and the
// convergence CSV and PNG exist.
TEST_F(TuneFileTest, GainsFileRoundTrip) {
  const TuneSpec spec = ParseTuneSpec(TinyTune(), (dir_ / "tiny.yaml").string(), dir_.string());
  const TuneResult r = RunTune(spec, 2);
  const std::string out = (dir_ / "out").string();
  PrepareOutputDir(out);
  const auto files = WriteTuneOutputs(out, spec, r);
  ASSERT_EQ(files.size(), 4u);
  for (const auto& f : files) EXPECT_GT(fs::file_size(f), 100u) << f;
  Gains loaded;
  std::string error;
  ASSERT_TRUE(LoadGainsFile(out + "/gains.yaml", ControlLaw::kBsmc, &loaded, &error)) << error;
  EXPECT_EQ(loaded.ToVector(), r.best.ToVector());
  EXPECT_EQ(loaded.ToParamMap(), r.best.ToParamMap());
  const Scenario s =
      LoadScenario(Circle(), {"duration=1.5", "gains=" + out + "/gains.yaml", "switching=~"});
  FlyOptions o;
  o.plant = StudyPlant::kAnalytic;
  const Flight f = Fly(s, o);
  EXPECT_DOUBLE_EQ(FlightCost(spec, f), r.best_eval.costs[0]);
  std::ifstream csv(out + "/convergence.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, 1 + 4);  // header + initial swarm + 3 iterations
}

// GIVEN around_start THEN every initial particle lies within the factor of its start gain
// (zero start gains within [0, spread]); the initial swarm is reproducible for the seed.
TEST_F(TuneFileTest, AroundStartInitialSwarm) {
  const TuneSpec spec = ParseTuneSpec(TinyTune("init_spread: 0.5\n"),
                                      (dir_ / "t.yaml").string(), dir_.string(),
                                      {"init=around_start"});
  ASSERT_EQ(spec.pso.initial.size(), 6u);
  const Eigen::VectorXd x0 = spec.pso.initial[0];
  for (std::size_t k = 1; k < spec.pso.initial.size(); ++k) {
    for (int i = 0; i < x0.size(); ++i) {
      const double v = spec.pso.initial[k][i];
      if (x0[i] > 0) {
        EXPECT_GE(v, x0[i] / 1.5 * (1 - 1e-12));
        EXPECT_LE(v, x0[i] * 1.5 * (1 + 1e-12));
      } else {
        EXPECT_GE(v, 0.0);
        EXPECT_LE(v, 0.5);
      }
    }
  }
  const TuneSpec again = ParseTuneSpec(TinyTune("init_spread: 0.5\n"),
                                       (dir_ / "t.yaml").string(), dir_.string(),
                                       {"init=around_start"});
  EXPECT_EQ(again.pso.initial.back(), spec.pso.initial.back());
}

// Bad tune files: the message names the file, the line (or the --set) and the key.
TEST_F(TuneFileTest, BadInputNamesFileLineAndKey) {
  const std::string f = (dir_ / "bad.yaml").string();
  auto expect_error = [&](const std::string& text, const std::vector<std::string>& sets,
                          const std::string& needle) {
    try {
      ParseTuneSpec(text, f, dir_.string(), sets);
      ADD_FAILURE() << "accepted; expected an error containing: " << needle;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(f, 0), 0u) << e.what();
    }
  };
  expect_error(TinyTune("swarm_size: 3\n"), {}, ":13: key 'swarm_size': unknown key");
  expect_error(TinyTune(), {"tune=[c_x, lambda_x]"}, "key 'tune': 'lambda_x' is not a gain of bsmc");
  expect_error(TinyTune(), {"bounds=[-1, 10]"}, "--set bounds=[-1, 10]: key 'bounds': gains must be >= 0");
  expect_error(TinyTune(), {"controller=pid"}, "key 'controller': 'pid' is not one of");
  expect_error(TinyTune(), {"scenarios=[]"}, "key 'scenarios': expected a non-empty list");
  expect_error(TinyTune(), {"scenarios=[{file: nowhere.yaml}]"},
               "key 'scenarios[0].file': file not found");
  expect_error(TinyTune(), {"scenarios=[{file: " + Circle() + ", set: {mass: -1}}]"},
               "key 'mass'");
  expect_error(TinyTune(), {"gains=" + ScenarioDir() + "/../gains/smc.yaml"},
               "the gains file is for controller 'smc'");
  expect_error(TinyTune(), {"pso.swarm=0"}, "key 'pso.swarm': must be in [1, 100000]");
  expect_error(TinyTune(), {"objective.index=mse"}, "key 'objective.index'");
}

}  // namespace
}  // namespace quadsim
