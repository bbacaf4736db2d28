// quadsim compare (apps/study/study_compare.h): the table and figures of thesis §5.5, and the
// chattering index separating the switching laws (SMC, BSMC) from the smooth one (BSC).
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "apps/io/outputs.h"
#include "apps/study/study_compare.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;

// GIVEN the circle for 2 s at 1.5 kg on the analytic plant, with the zero-order-hold flights
// WHEN compare runs
// THEN all seven flights fly; under the hold the SMC's and BSMC's roll-torque chattering index
// is over 100x the BSC's: in sliding mode sign() flips tau_phi by 2 I_xx k_phi = 0.31 N m (SMC,
// k_phi = 40) every step, i.e. ~300 N m/s, while BSC has no switching term (~0.1 N m/s);
// stage-evaluated flights agree with the held ones in IAE within 5 % (a 1 kHz hold barely
// changes the loop); the table and every figure are written.
TEST(Compare, TableFiguresAndChatteringIndex) {
  CompareSpec spec;
  spec.plant = StudyPlant::kAnalytic;
  spec.duration = 2.0;
  spec.heavy_mass = 12.0;
  spec.zoom_t0 = 1.0;
  spec.zoom_t1 = 1.05;
  std::vector<CompareRun> runs = PrepareCompare(spec);
  ASSERT_EQ(runs.size(), 7u);
  RunCompare(&runs, spec, 2);
  for (const auto& r : runs) EXPECT_EQ(r.flight.status, FlightStatus::kOk) << r.name;
  const Flight& bsmc_hold = runs[4].flight;
  const Flight& smc_hold = runs[5].flight;
  const Flight& bsc_hold = runs[6].flight;
  ASSERT_EQ(runs[5].name, "SMC (hold)");
  EXPECT_GT(smc_hold.chattering[1], 100.0 * bsc_hold.chattering[1]);
  EXPECT_GT(bsmc_hold.chattering[1], 100.0 * bsc_hold.chattering[1]);
  EXPECT_GT(smc_hold.chattering[1], 100.0);
  for (int i = 0; i < 3; ++i) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(runs[4 + i].flight.iae[c], runs[i].flight.iae[c], 0.05 * runs[i].flight.iae[c])
          << runs[i].name << " channel " << c;
    }
  }
  const fs::path dir = fs::temp_directory_path() / ("quadsim_test_compare_" + std::to_string(getpid()));
  PrepareOutputDir(dir.string());
  const auto files = WriteCompareOutputs(dir.string(), spec, runs);
  for (const char* f : {"compare.md", "compare.csv", "compare.json", "compare_position.png",
                        "compare_attitude.png", "compare_path3d.png", "compare_controls.png",
                        "compare_controls_zoom.png", "compare_controls_hold_zoom.png",
                        "smc_mass.png", "smc_controls.png"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
    if (fs::exists(dir / f)) EXPECT_GT(fs::file_size(dir / f), 500u) << f;
  }
  std::stringstream md;
  md << std::ifstream(dir / "compare.md").rdbuf();
  EXPECT_NE(md.str().find("| SMC (hold) | 1.5 | ok |"), std::string::npos) << md.str();
  EXPECT_NE(md.str().find("| bsmc | 0.2785 | 0.3222 | 1.9418"), std::string::npos);  // Table 5-5
  std::stringstream csv;
  csv << std::ifstream(dir / "compare.csv").rdbuf();
  EXPECT_EQ(csv.str().rfind("controller,law,mass,plant,controller_timing,gains,status", 0), 0u);
  fs::remove_all(dir);
}

// GIVEN a gains file for the wrong law THEN PrepareCompare refuses it naming the key.
TEST(Compare, RefusesGainsOfAnotherLaw) {
  CompareSpec spec;
  spec.gains_smc = DefaultGainsPath();  // the BSMC thesis gains
  try {
    PrepareCompare(spec);
    ADD_FAILURE() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'gains'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace quadsim
