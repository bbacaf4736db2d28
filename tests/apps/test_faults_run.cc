// The scenario key `faults` end to end: the shipped rotor_fault.yaml reaches both plants (the
// MuJoCo runner and the studies' analytic plant), is echoed in metrics.json, and leaves the
// flight untouched before its time. The physics of the faults: tests/controller/test_faults.cc
// and tests/plugin/test_faults_plugin.cc; bad `faults` input: tests/apps/test_bad_input.cc.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apps/io/scenario.h"
#include "apps/run/runner.h"
#include "apps/study/studies.h"

namespace quadsim {
namespace {

Scenario Load(const std::string& name, std::vector<std::string> overrides = {}) {
  overrides.push_back("video.enabled=false");
  overrides.push_back("figures.enabled=false");
  return LoadScenario(std::string(QUADSIM_SOURCE_DIR) + "/apps/scenarios/" + name + ".yaml",
                      overrides);
}

TEST(FaultsRun, ShippedScenarioCarriesOneLossOnRotorOne) {
  const Scenario s = Load("rotor_fault");
  ASSERT_EQ(s.faults.size(), 1u);
  EXPECT_EQ(s.faults[0].rotor, 0);
  EXPECT_EQ(s.faults[0].type, RotorFaultType::kLoss);
  EXPECT_EQ(s.faults[0].at, 5.0);
  EXPECT_EQ(s.faults[0].eta, 0.7);
  EXPECT_EQ(s.faults[0].ramp, 0.0);
  EXPECT_TRUE(Load("setpoint").faults.empty());
}

// GIVEN the set point with rotor 1 at eta = 0.7 from 5 s (rotor_fault.yaml) and without it
// (setpoint.yaml, otherwise the same file) WHEN both are flown on MuJoCo THEN every row before
// 5 s is bit-identical (no stage before the fault time sees it), the flights part after it, the
// faulted one diverges (measured 5.329 s), metrics.json echoes the fault, and the setpoint's
// metrics.json has no `faults`. The analytic plant (the studies' Fly) diverges with it: measured
// 5.350 s; the two closed loops agree to ~1e-11 m open loop but the runaway amplifies every
// difference (and MuJoCo's second-order rotation error grows with the tumbling rates), so 0.05 s
// (2.4 times the measured gap) bounds it.
TEST(FaultsRun, LossReachesBothPlantsAndTheMetrics) {
  const Scenario faulted = Load("rotor_fault", {"duration=6"});
  const Scenario nominal = Load("setpoint", {"duration=6"});
  RunOptions o;
  o.keep_timeseries = true;
  const RunResult a = RunScenario(faulted, o);
  const RunResult b = RunScenario(nominal, o);
  ASSERT_EQ(a.timeseries.columns, b.timeseries.columns);
  const int t_col = a.timeseries.Index("t"), x_col = a.timeseries.Index("x");
  std::size_t before = 0;
  for (std::size_t row = 0; row < a.timeseries.rows() && a.timeseries.At(row, t_col) < 5.0;
       ++row) {
    for (std::size_t c = 0; c < a.timeseries.columns.size(); ++c) {
      ASSERT_EQ(a.timeseries.At(row, c), b.timeseries.At(row, c)) << row << " " << c;
    }
    ++before;
  }
  EXPECT_EQ(before, 5000u);  // t = 0 .. 4.999 at 1 kHz
  ASSERT_GT(a.timeseries.rows(), 5010u);
  EXPECT_NE(a.timeseries.At(5010, x_col), b.timeseries.At(5010, x_col));

  EXPECT_EQ(b.status, FlightStatus::kOk);
  EXPECT_EQ(a.status, FlightStatus::kDiverged);
  EXPECT_GT(a.status_time, 5.0);
  EXPECT_LT(a.status_time, 5.5);
  ASSERT_TRUE(a.metrics.contains("faults"));
  const nlohmann::json expect = nlohmann::json::parse(
      R"([{"rotor": 1, "type": "loss", "at": 5.0, "eta": 0.7, "ramp": 0.0, "full_at": 5.0,
           "applied": true}])");
  EXPECT_EQ(a.metrics["faults"], expect) << a.metrics["faults"].dump();
  EXPECT_FALSE(b.metrics.contains("faults"));

  FlyOptions fo;
  fo.plant = StudyPlant::kAnalytic;
  const Flight an = Fly(faulted, fo);
  EXPECT_EQ(an.status, FlightStatus::kDiverged);
  EXPECT_NEAR(an.status_time, a.status_time, 0.05);
  fo.plant = StudyPlant::kAnalytic;
  EXPECT_EQ(Fly(nominal, fo).status, FlightStatus::kOk);
}

// GIVEN a second fault (rotor 3 dead at 5.9 s) after the time the flight diverges (5.329 s)
// THEN metrics.json echoes it with applied: false, the first with applied: true.
TEST(FaultsRun, UnreachedFaultIsEchoedNotApplied) {
  const Scenario s =
      Load("rotor_fault", {"duration=6", "faults=[{rotor: 1, type: loss, at: 5, eta: 0.7}, "
                                         "{rotor: 3, type: dead, at: 5.9}]"});
  ASSERT_EQ(s.faults.size(), 2u);
  const RunResult r = RunScenario(s, {});
  ASSERT_EQ(r.status, FlightStatus::kDiverged);
  ASSERT_LT(r.t_end, 5.9);
  ASSERT_EQ(r.metrics["faults"].size(), 2u);
  EXPECT_EQ(r.metrics["faults"][0]["applied"], true);
  EXPECT_EQ(r.metrics["faults"][1]["applied"], false);
  EXPECT_EQ(r.metrics["faults"][1]["type"], "dead");
  EXPECT_EQ(r.metrics["faults"][1]["rotor"], 3);
  EXPECT_FALSE(r.metrics["faults"][1].contains("eta"));
}

// GIVEN the fault scenario shortened to 3 s (before its fault time: allowed, so that
// `--set duration=...` and duration sweeps keep the file valid) THEN it flies the plain set point
// (ok) and echoes the fault with applied: false.
TEST(FaultsRun, FaultAfterTheEndIsAcceptedAndNotApplied) {
  const Scenario s = Load("rotor_fault", {"duration=3"});
  const RunResult r = RunScenario(s, {});
  EXPECT_EQ(r.status, FlightStatus::kOk);
  ASSERT_EQ(r.metrics["faults"].size(), 1u);
  EXPECT_EQ(r.metrics["faults"][0]["applied"], false);
}

}  // namespace
}  // namespace quadsim
