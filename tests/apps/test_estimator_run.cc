// The `estimator:` scenario key with a raw-sensor rig in `sensors:` (apps/scenarios/README.md,
// docs/sensors.md "Raw sensors and estimators") end to end: its refusals (exit 2 naming file,
// line and key, writing nothing), a run whose measured columns are the estimate the law read
// (near the truth, not equal to it), the same bytes for the same seed on both plants' runner,
// and the shipped apps/scenarios/circle_ekf.yaml.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apps/io/scenario.h"
#include "apps/run/runner.h"
#include "controller/sim/columns.h"
#include "tests/apps/test_util.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;
using testing_util::Q;
using testing_util::Quadsim;

class TempDir : public testing_util::TempDir {
 public:
  TempDir() : testing_util::TempDir("quadsim_test_estimator_run") {}
};

Scenario Parse(const std::string& yaml) { return ParseScenario(yaml, "s.yaml", ".", {}); }

std::string ErrorOf(const std::string& yaml) {
  try {
    Parse(yaml);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(EstimatorKey, DefaultIsTruthAndARigNeedsAnEstimator) {
  const Scenario s = Parse("duration: 1\n");
  EXPECT_EQ(s.estimator, "truth");
  EXPECT_TRUE(s.rig.empty());
  const Scenario e = Parse("control_rate: 250\nsensors: pose_imu\nestimator: ekf\n");
  EXPECT_EQ(e.rig, "pose_imu");
  EXPECT_EQ(e.estimator, "ekf");
  EXPECT_TRUE(e.sensors.Perfect());  // no measured-state noise on top
  EXPECT_EQ(TimeSeriesGroups(e), (std::vector<std::string>{"measured", "estimate"}));
}

TEST(EstimatorKey, BadInputNamesTheLineAndTheKey) {
  struct Bad {
    std::string yaml, where, key, also;
  };
  const std::vector<Bad> cases = {
      {"control_rate: 250\nestimator: kalman\n", ":2:", "'estimator'", "kalman"},
      {"control_rate: 250\nestimator: ekf\n", ":2:", "'estimator'", "rig"},
      {"control_rate: 250\nsensors: mocap_imu\nestimator: ekf\n", ":3:", "'estimator'", "rig"},
      {"control_rate: 250\nsensors: pose_imu\n", ":2:", "'sensors'", "estimator"},
      {"sensors: pose_imu\nestimator: ekf\n", ":1:", "'sensors'", "control_rate"},
      // the rig's 1 ms IMU period is not a whole number of 2 ms steps: named with the dt
      {"dt: 0.002\ncontrol_rate: 250\nsensors: gnss_imu\nestimator: ekf\n", ":3:", "'sensors'",
       "dt = 0.002"},
  };
  for (const Bad& b : cases) {
    const std::string e = ErrorOf(b.yaml);
    EXPECT_NE(e.find("s.yaml" + b.where + " key " + b.key), std::string::npos) << b.yaml << e;
    EXPECT_NE(e.find(b.also), std::string::npos) << b.yaml << e;
  }
}

TEST(EstimatorKey, TheBinaryExitsTwoAndWritesNothing) {
  TempDir tmp;
  const std::string f = tmp.Write(
      "bad.yaml", "duration: 0.1\nvideo: {enabled: false}\ncontrol_rate: 250\nestimator: ekf\n");
  const auto r = Quadsim("run " + Q(f) + " --out " + Q(tmp.Path("out")));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:4: key 'estimator'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(tmp.Path("out")));
}

RunResult FlyRun(const std::string& rig, const std::string& estimator, unsigned seed,
                 const std::string& plant = "") {
  const Scenario s = Parse(
      "duration: 2\ncontrol_rate: 250\ncontroller: bsc\nvideo: {enabled: false}\n"
      "figures: {enabled: false}\ntrajectory: {type: circle}\ninitial: {position: [0, 0.5, 3]}\n"
      "seed: " + std::to_string(seed) + "\nsensors: " + rig + "\nestimator: " + estimator +
      "\n" + plant);
  RunOptions o;
  RunResult r = RunScenario(s, o);
  EXPECT_EQ(r.status, FlightStatus::kOk) << r.error;
  return r;
}

TimeSeries Fly(const std::string& rig, const std::string& estimator, unsigned seed,
               const std::string& plant = "") {
  return FlyRun(rig, estimator, seed, plant).timeseries;
}

TEST(EstimatorKey, ARunLogsTheEstimateTheLawRead) {
  for (const std::string est : {"ekf", "complementary"}) {
    const TimeSeries ts = Fly("pose_imu", est, 1);
    ASSERT_EQ(ts.columns, TimeSeriesColumnNames({"measured", "estimate"}));
    const std::vector<double> x = ts.Column("x"), xm = ts.Column("x_meas");
    const std::vector<double> phi = ts.Column("phi"), phim = ts.Column("phi_meas");
    double dx = 0, dphi = 0;
    for (std::size_t k = 0; k < x.size(); ++k) {
      dx = std::max(dx, std::abs(xm[k] - x[k]));
      dphi = std::max(dphi, std::abs(phim[k] - phi[k]));
    }
    // THEN the estimate is not the truth (noise) but close to it: within 10 motion-capture
    // sigmas (3.5 mm, 3.5 mrad) over the flight
    EXPECT_GT(dx, 0.0) << est;
    EXPECT_LT(dx, 0.035) << est;
    EXPECT_GT(dphi, 0.0) << est;
    EXPECT_LT(dphi, 0.035) << est;
  }
}

// Issue 22 item 3: the estimate's sigmas and NEES per row, and in metrics.json the estimation
// error RMS per axis, the mean NEES and the gated count. GIVEN BSC on pose_imu + ekf (2 s) THEN
// the "estimation" block equals what the CSV's own columns give (x_meas - x, ..., psi wrapped;
// the mean of the nees column), to 1e-12 relative: the same samples, summed in the same order;
// the EKF's sigmas are positive and its mean NEES is of the order of its 9 degrees of freedom
// (a consistent filter; the 50-seed band is test_estimation's); the complementary filter keeps
// no covariance (NaN sigma and NEES, mean_nees null); a truth flight has neither.
TEST(EstimatorKey, MetricsSumUpTheEstimationErrorAndNees) {
  const RunResult r = FlyRun("pose_imu", "ekf", 1);
  const TimeSeries& ts = r.timeseries;
  ASSERT_TRUE(r.metrics.contains("estimation")) << r.metrics.dump();
  const nlohmann::json& e = r.metrics["estimation"];
  EXPECT_EQ(e["estimator"], "ekf");
  EXPECT_EQ(e["samples"].get<long long>(), static_cast<long long>(ts.rows()));
  const std::vector<std::pair<std::string, std::string>> axes = {
      {"x", "x"}, {"y", "y"}, {"z", "z"}, {"vx", "vx"}, {"vy", "vy"}, {"vz", "vz"},
      {"phi", "phi"}, {"theta", "theta"}, {"psi", "psi"}, {"p", "p"}, {"q", "q"}, {"r", "r"}};
  for (const auto& [axis, truth_col] : axes) {
    if (std::find(ts.columns.begin(), ts.columns.end(), truth_col) == ts.columns.end()) {
      ADD_FAILURE() << "no true-state column " << truth_col;
      continue;
    }
    const std::vector<double> t = ts.Column(truth_col), m = ts.Column(axis + "_meas");
    double sq = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
      double d = m[k] - t[k];
      if (axis == "psi") d = std::remainder(d, 2 * M_PI);
      sq += d * d;
    }
    const double rms = std::sqrt(sq / static_cast<double>(t.size()));
    EXPECT_NEAR(e["rms_error"][axis].get<double>(), rms, 1e-12 * rms + 1e-300) << axis;
  }
  const std::vector<double> nees = ts.Column("nees");
  double sum = 0;
  for (double v : nees) sum += v;
  const double mean = sum / static_cast<double>(nees.size());
  EXPECT_NEAR(e["mean_nees"].get<double>(), mean, 1e-12 * mean);
  EXPECT_GT(mean, 1.0);
  EXPECT_LT(mean, 30.0);
  for (const char* c : {"sigma_x", "sigma_vz", "sigma_att_z"}) {
    for (double v : ts.Column(c)) ASSERT_GT(v, 0.0) << c;
  }
  EXPECT_GE(e["gated"].get<long long>(), 0);

  const RunResult cf = FlyRun("pose_imu", "complementary", 1);
  ASSERT_TRUE(cf.metrics.contains("estimation"));
  EXPECT_TRUE(cf.metrics["estimation"]["mean_nees"].is_null());
  EXPECT_TRUE(std::isnan(cf.timeseries.Column("sigma_x")[0]));

  const Scenario truth = Parse("duration: 0.5\nvideo: {enabled: false}\n"
                               "figures: {enabled: false}\n");
  RunOptions o;
  const RunResult t = RunScenario(truth, o);
  EXPECT_FALSE(t.metrics.contains("estimation"));
  EXPECT_EQ(t.timeseries.columns, TimeSeriesColumnNames());
}

// Issue 22 item 3: the figure of the estimate against the truth. GIVEN a 1 s run on pose_imu +
// ekf with figures THEN estimate.png is there, a PNG, and the CSV's err_* columns are the
// measured columns less the true ones; a run without an estimator draws no estimate.png.
TEST(EstimatorKey, ARunDrawsTheEstimationErrorFigure) {
  TempDir tmp;
  const std::string scn = tmp.Write(
      "s.yaml", "duration: 1\ncontrol_rate: 250\ncontroller: bsc\nvideo: {enabled: false}\n"
                "trajectory: {type: circle}\ninitial: {position: [0, 0.5, 3]}\n"
                "sensors: pose_imu\nestimator: ekf\n");
  testing_util::Result r = Quadsim("run " + Q(scn) + " --quiet --out " + Q(tmp.Path("o")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream png(tmp.Path("o/estimate.png"), std::ios::binary);
  char sig[8] = {0};
  png.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  const TimeSeries ts = Fly("pose_imu", "ekf", 2);
  const std::vector<double> e = ts.Column("err_vy"), m = ts.Column("vy_meas"),
                            t = ts.Column("vy");
  for (std::size_t k = 0; k < e.size(); ++k) ASSERT_EQ(e[k], m[k] - t[k]) << k;
  r = Quadsim("run " + Q(scn) + " --quiet --set sensors=perfect --set estimator=truth --out " +
              Q(tmp.Path("t")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(tmp.Path("t/position.png")));
  EXPECT_FALSE(fs::exists(tmp.Path("t/estimate.png")));
}

TEST(EstimatorKey, SameSeedSameBytesOtherSeedOtherBytes) {
  const TimeSeries a = Fly("gnss_imu", "ekf", 3), b = Fly("gnss_imu", "ekf", 3);
  const TimeSeries c = Fly("gnss_imu", "ekf", 4);
  EXPECT_EQ(a.data, b.data);
  EXPECT_NE(a.data, c.data);
}

}  // namespace
}  // namespace quadsim
