// The thesis's chapter 5 numbers (§5.3, §5.4.1; docs/reproduction.md), flown through the app's own path:
// quadsim::LoadScenario on the shipped apps/scenarios/*.yaml and quadsim::RunScenario on the
// MuJoCo plant, video off. Nothing here is tuned to the numbers: the scenarios are the shipped
// ones, the only overrides are `video.enabled=false` and, for the mass cases, `mass=...` (the
// docs/contracts.md contract).
//
// Tolerances are the (issue 3, "Numbers it must reach"): IAE, rise and settling times
// within 3 % of the thesis, the set point's Z overshoot within 0.005 m.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apps/run/runner.h"
#include "apps/io/scenario.h"

namespace quadsim {
namespace {

std::string ScenarioPath(const std::string& name) {
  return std::string(QUADSIM_SOURCE_DIR) + "/apps/scenarios/" + name + ".yaml";
}

RunResult Fly(const std::string& name, std::vector<std::string> overrides = {}) {
  overrides.push_back("video.enabled=false");
  const Scenario s = LoadScenario(ScenarioPath(name), overrides);
  RunOptions o;
  o.keep_timeseries = false;
  RunResult r = RunScenario(s, o);
  EXPECT_EQ(r.status, FlightStatus::kOk) << name << ": " << r.error;
  return r;
}

// value within `rel` (fraction) of the thesis's `expected`
void ExpectWithin(double value, double expected, double rel, const std::string& what) {
  std::printf("[ thesis ] %-22s ours %.4f  thesis %.4f  (%+.2f %%)\n", what.c_str(), value,
              expected, 100.0 * (value - expected) / expected);
  EXPECT_NEAR(value, expected, rel * std::abs(expected))
      << what << ": got " << value << ", thesis " << expected << " ("
      << 100.0 * (value - expected) / expected << " %)";
}

double Metric(const RunResult& r, const char* set, const char* ch) {
  const auto& j = r.metrics.at(set);
  if (!j.contains(ch)) return std::nan("");
  return j.at(ch).get<double>();
}

constexpr double kRel = 0.03;  // issue 3: within 3 % of the thesis

TEST(Thesis, SetPoint531) {
  // thesis §5.3.1: IAE X, Y, Z 1.1025, 1.7096, 2.9337; rise X, Y, Z 1.0656, 1.428, 1.3767 s;
  // settling 1.9375, 2.226, 1.7643 s; Z overshoot 0.0379 m
  const RunResult r = Fly("setpoint");
  EXPECT_DOUBLE_EQ(r.t_end, 20.0);
  ExpectWithin(r.iae[0], 1.1025, kRel, "IAE X");
  ExpectWithin(r.iae[1], 1.7096, kRel, "IAE Y");
  ExpectWithin(r.iae[2], 2.9337, kRel, "IAE Z");
  ExpectWithin(Metric(r, "rise_time", "x"), 1.0656, kRel, "rise X");
  ExpectWithin(Metric(r, "rise_time", "y"), 1.428, kRel, "rise Y");
  ExpectWithin(Metric(r, "rise_time", "z"), 1.3767, kRel, "rise Z");
  ExpectWithin(Metric(r, "settling_time", "x"), 1.9375, kRel, "settling X");
  ExpectWithin(Metric(r, "settling_time", "y"), 2.226, kRel, "settling Y");
  ExpectWithin(Metric(r, "settling_time", "z"), 1.7643, kRel, "settling Z");
  // issue 3: Z overshoot within 0.005 m of 0.0379 m
  std::printf("[ thesis ] %-22s ours %.4f  thesis %.4f\n", "overshoot Z (m)",
              Metric(r, "overshoot", "z"), 0.0379);
  EXPECT_NEAR(Metric(r, "overshoot", "z"), 0.0379, 0.005);
  // the thesis says X and Y have no overshoot
  EXPECT_LT(Metric(r, "overshoot", "x"), 1e-3);
  EXPECT_LT(Metric(r, "overshoot", "y"), 1e-3);
}

TEST(Thesis, Circle532) {
  // thesis §5.3.2 (50 s, docs/reproduction.md): IAE X, Y, Z 0.2785, 0.3222, 1.9418
  const RunResult r = Fly("circle");
  EXPECT_DOUBLE_EQ(r.t_end, 50.0);
  ExpectWithin(r.iae[0], 0.2785, kRel, "IAE X");
  ExpectWithin(r.iae[1], 0.3222, kRel, "IAE Y");
  ExpectWithin(r.iae[2], 1.9418, kRel, "IAE Z");
  // the height is a step (0 -> 3 m): §5.3.2 gives rise 1.1855 s, settling 1.5034 s (held to the
  // same 3 % as the set point's), overshoot 0.0380 m (0.005 m, as the set point's)
  ExpectWithin(Metric(r, "rise_time", "z"), 1.1855, kRel, "circle rise Z");
  ExpectWithin(Metric(r, "settling_time", "z"), 1.5034, kRel, "circle settling Z");
  EXPECT_NEAR(Metric(r, "overshoot", "z"), 0.0380, 0.005);
}

TEST(Thesis, Eight533) {
  // thesis §5.3.3: IAE X 0.5381, Z 1.0575 (Y 0.1071 is not reproduced by anyone, docs/reproduction.md:
  // the study gets 0.079; not asserted)
  const RunResult r = Fly("eight");
  std::printf("[ thesis ] eight IAE Y ours %.4f thesis 0.1071 (not asserted)\n", r.iae[1]);
  ExpectWithin(r.iae[0], 0.5381, kRel, "IAE X");
  ExpectWithin(r.iae[2], 1.0575, kRel, "IAE Z");
  // §5.3.3: height step 0 -> 2 m, rise 0.9326 s, settling 1.1721 s, overshoot 0.0379 m
  ExpectWithin(Metric(r, "rise_time", "z"), 0.9326, kRel, "eight rise Z");
  ExpectWithin(Metric(r, "settling_time", "z"), 1.1721, kRel, "eight settling Z");
  EXPECT_NEAR(Metric(r, "overshoot", "z"), 0.0379, 0.005);
}

TEST(Thesis, CircleMassSweep541) {
  // thesis §5.4.1: circle with 0.5 / 10 / 15 / 18 kg, Z IAE 1.9333 / 2.3905 / 3.3416 / 6.7203
  const double mass[] = {0.5, 10.0, 15.0, 18.0};
  const double iae_z[] = {1.9333, 2.3905, 3.3416, 6.7203};
  for (int i = 0; i < 4; ++i) {
    const RunResult r = Fly("circle", {"mass=" + std::to_string(mass[i])});
    EXPECT_DOUBLE_EQ(r.metrics.at("mass").get<double>(), mass[i]);
    ExpectWithin(r.iae[2], iae_z[i], kRel, "IAE Z at " + std::to_string(mass[i]) + " kg");
  }
}

}  // namespace
}  // namespace quadsim
