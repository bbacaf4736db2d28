// Thesis §5.4.2 (Table 5-4) and §5.4.3: the circle under the thesis's wind gust, flown through
// the full MuJoCo plant (RunScenario on the shipped circle scenario with `--set`-style overrides).
//
// The thesis gives the gust only as a figure (Fig. 5.21): bounded accelerations |D_x| <= A_x,
// |D_y| <= A_y, |D_z| <= A_z. docs/reproduction.md records that D = A·sin(0.05·t) per axis fits the X and Z
// IAE of Table 5-4 within 2 %, and that D = A·sin(0.1·t) (our shipped "thesis gust") reproduces
// the 12 kg load limit under the largest wind. The Y column is not reproduced by any sinusoid we
// tried (the figure's Y profile is not recoverable), so it is reported, not asserted.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apps/run/runner.h"
#include "apps/io/scenario.h"

namespace quadsim {
namespace {

RunResult FlyCircle(const std::vector<std::string>& extra) {
  std::vector<std::string> overrides = {"video.enabled=false"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  const Scenario s = LoadScenario(ScenarioDir() + "/circle.yaml", overrides);
  RunOptions options;
  options.keep_timeseries = false;
  return RunScenario(s, options);
}

struct WindCase {
  const char* amplitude;  // YAML list, m/s^2
  double iae_x, iae_y, iae_z;  // thesis Table 5-4
};

class ThesisWindTest : public ::testing::TestWithParam<WindCase> {};

TEST_P(ThesisWindTest, Table54XAndZWithinThreePercent) {
  // GIVEN the thesis circle at 1.5 kg with the gust A·sin(0.05 t)
  const WindCase& c = GetParam();
  const RunResult r = FlyCircle(
      {std::string("wind={type: gust, amplitude: ") + c.amplitude + ", omega: 0.05}"});
  // THEN it flies the whole 50 s and X and Z IAE are within the 3 % of the thesis
  // (docs/reproduction.md's fit is 2 %; 3 % is the tolerance every thesis number gets in issue 3).
  ASSERT_EQ(r.status, FlightStatus::kOk) << "status time " << r.status_time;
  EXPECT_NEAR(r.iae[0], c.iae_x, 0.03 * c.iae_x);
  EXPECT_NEAR(r.iae[2], c.iae_z, 0.03 * c.iae_z);
  // Y is recorded for the README, not asserted (see the file comment).
  RecordProperty("iae_y", std::to_string(r.iae[1]));
  RecordProperty("thesis_iae_y", std::to_string(c.iae_y));
}

INSTANTIATE_TEST_SUITE_P(Levels, ThesisWindTest,
                         ::testing::Values(WindCase{"[0.5, 1.5, 3.5]", 0.7737, 0.8445, 1.9434},
                                           WindCase{"[1, 2, 4]", 1.2711, 1.0141, 1.9435},
                                           WindCase{"[2, 3, 5]", 2.2655, 1.9306, 1.9443}),
                         [](const ::testing::TestParamInfo<WindCase>& info) {
                           return "level" + std::to_string(info.index + 1);
                         });

TEST(ThesisWindLimit, TwelveKilogramsFlyUnderTheLargestGustThirteenCrash) {
  // Thesis §5.4.3: with the largest gust (|D| <= 2, 3, 5 m/s^2) the BSMC carries up to 12 kg.
  const std::string gust = "wind={type: gust, amplitude: [2, 3, 5], omega: 0.1}";
  const RunResult at12 = FlyCircle({gust, "mass=12"});
  EXPECT_EQ(at12.status, FlightStatus::kOk);
  // 12 kg still tracks: the position error stays within the thesis's Table 5-4 scale (IAE X, Y of
  // a few metre-seconds over 50 s, i.e. a mean error below 0.1 m).
  EXPECT_LT(at12.iae[0] / 50.0, 0.1);
  EXPECT_LT(at12.iae[1] / 50.0, 0.1);
  // 13 kg does not: it falls. Physics, not tuning: the (4.53) thrust limit 4·K_T·Ω_max² = 188.5 N
  // is above m·(g + 5) = 177.7 N at 12 kg but below it (192.5 N) at 13 kg.
  const RunResult at13 = FlyCircle({gust, "mass=13"});
  EXPECT_EQ(at13.status, FlightStatus::kCrashed);
}

}  // namespace
}  // namespace quadsim
