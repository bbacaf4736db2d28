// The closed loop on two plants: the same scenario flown by RunScenario (MuJoCo plant, the flight
// loop in mjcb_control at every RK4 stage) and by the flight engine on the analytic plant ( (3.40),
// same FlightLoop, same calling contract) must agree; the SMC and BSC baselines fly the circle;
// the thesis gains in bldc mode are measured (docs/actuation.md says they diverge).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apps/run/runner.h"
#include "apps/io/scenario.h"
#include "apps/study/studies.h"
#include "controller/control/flight_loop.h"
#include "controller/sim/analytic_flight_plant.h"
#include "controller/sim/flight.h"
#include "plugin/quad_model.h"

namespace quadsim {
namespace {

std::string SourcePath(const std::string& rel) {
  return std::string(QUADSIM_SOURCE_DIR) + "/" + rel;
}

Scenario Load(const std::string& name, std::vector<std::string> overrides = {}) {
  overrides.push_back("video.enabled=false");
  return LoadScenario(SourcePath("apps/scenarios/" + name + ".yaml"), overrides);
}

RunResult FlyMujoco(const Scenario& s, bool keep = false) {
  RunOptions o;
  o.keep_timeseries = keep;
  return RunScenario(s, o);
}

// The scenario on the analytic plant: the airframe the MJCF gives (mass override applied), the
// same controller, gains, trajectory, initial state and rotor speeds as RunScenario.
FlightOutcome FlyAnalytic(const Scenario& s) {
  InstallCallbacks();
  std::unique_ptr<QuadModel> quad = QuadModel::Load(s.model);
  if (s.mass) quad->SetMass(*s.mass);
  quad->SetMode(s.actuation);
  FlightLoopConfig cfg;
  cfg.gains = s.gains;
  cfg.trajectory = s.trajectory;
  cfg.trajectory_params = s.trajectory_params;
  cfg.airframe = quad->airframe();
  cfg.actuation.mode = s.actuation;
  std::string error;
  std::unique_ptr<FlightLoop> loop = FlightLoop::Create(cfg, &error);
  EXPECT_TRUE(loop) << error;
  FlightSpec spec;
  spec.duration = s.duration;
  spec.dt = s.dt;
  spec.omega0 = s.initial.rotor_speeds ? *s.initial.rotor_speeds
                                       : Eigen::Vector4d::Constant(cfg.airframe.HoverSpeed());
  spec.x0.p_W = s.initial.position;
  spec.x0.euler = s.initial.euler;
  AnalyticFlightPlant plant(cfg.airframe);
  return Fly(&plant, loop.get(), spec);
}

void ExpectPlantsAgree(const std::string& name) {
  SCOPED_TRACE(name);
  const Scenario s = Load(name);
  const RunResult m = FlyMujoco(s);
  const FlightOutcome a = FlyAnalytic(s);
  ASSERT_EQ(m.status, FlightStatus::kOk) << m.error;
  ASSERT_EQ(a.metrics.status, FlightStatus::kOk);
  // issue 3: the IAE of X, Y, Z on the two plants within 0.5 %. (The plants are independent
  // integrations of the same equations; the plugin tests put open-loop trajectories < 1e-6 m
  // apart, so in closed loop the difference comes only from how sign() chatters.)
  for (int c = 0; c < 3; ++c) {
    const double am = m.iae[c], aa = a.metrics.channel[c].iae;
    EXPECT_NEAR(am, aa, 0.005 * aa) << ChannelName(c) << ": MuJoCo " << am << ", analytic " << aa;
    std::printf("[ closed loop ] %s IAE %s: MuJoCo %.6f analytic %.6f (%.4f %%)\n", name.c_str(),
                ChannelName(c), am, aa, 100.0 * (am - aa) / aa);
  }
}

TEST(ClosedLoop, MujocoAndAnalyticPlantsAgreeOnTheSetPoint) { ExpectPlantsAgree("setpoint"); }
TEST(ClosedLoop, MujocoAndAnalyticPlantsAgreeOnTheCircle) { ExpectPlantsAgree("circle"); }

// Issue 20 item 1: in moving air the rotor terms (gyroscopic torque, H-force, ground effect)
// depend on the rotor speed, in ideal mode the command's. GIVEN the Dryden crosswind circle
// (air on, taking off in ground effect, `sign` attitude switching), 5 s, WHEN flown on MuJoCo and
// on the analytic plant in ideal and in bldc mode THEN MuJoCo matches the analytic plant in ideal
// mode about as closely as in bldc, where the rotor speed is a state both integrate alike: IAE
// within 2e-5 m s per channel (IAE 0.2-2 m s). Measured: ideal 5.2e-6 / 7.6e-6 / 1e-9 (x, y, z),
// bldc 1.2e-7 / 7.7e-7 / 3e-9; the same circle without air gives ideal 7.5e-6 in y and bldc 1.4e-6
// (how `sign` chatters amplifies MuJoCo's second-order rotation error: at dt = 5e-4 or with `sat`
// every gap is below 7e-7). Before the fix the passive terms used the previous stage's command and
// MuJoCo's law read another Omega_r than the analytic plant's: 4.3e-4 / 3.5e-4 / 3.8e-5.
TEST(ClosedLoop, IdealModeInMovingAirMatchesTheAnalyticPlantAsBldcDoes) {
  for (const bool bldc : {false, true}) {
    std::vector<std::string> sets = {"duration=5"};
    if (bldc) {
      sets.push_back("actuation=bldc");
      sets.push_back("gains=" + SourcePath("apps/studies/results/bsmc_bldc.gains.yaml"));
    }
    const Scenario s = Load("dryden_crosswind", sets);
    FlyOptions mo, ao;
    mo.final_error = ao.final_error = false;
    ao.plant = StudyPlant::kAnalytic;
    const Flight m = Fly(s, mo), a = Fly(s, ao);
    ASSERT_EQ(m.status, FlightStatus::kOk) << m.error;
    ASSERT_EQ(a.status, FlightStatus::kOk) << a.error;
    for (int c = 0; c < 3; ++c) {
      std::printf("[ moving air ] %s IAE %s: MuJoCo %.9f analytic %.9f (gap %.3g m s)\n",
                  bldc ? "bldc" : "ideal", ChannelName(c), m.iae[c], a.iae[c],
                  std::abs(m.iae[c] - a.iae[c]));
      EXPECT_NEAR(m.iae[c], a.iae[c], 2e-5) << (bldc ? "bldc " : "ideal ") << ChannelName(c);
    }
  }
}

void ExpectBaselineFliesTheCircle(const std::string& law) {
  SCOPED_TRACE(law);
  const Scenario s = Load("circle", {"controller=" + law,
                                     "gains=" + SourcePath("apps/gains/" + law + ".yaml"),
                                     "mass=1.5"});
  const RunResult r = FlyMujoco(s, /*keep=*/true);
  ASSERT_EQ(r.status, FlightStatus::kOk) << r.error;
  EXPECT_DOUBLE_EQ(r.t_end, 50.0);
  // bounded error: after the 10 s take-off transient, the position error stays below 0.1 m
  // (a fifth of the circle's radius) on every axis
  const std::vector<double> t = r.timeseries.Column("t");
  double worst = 0.0;
  for (const char* ax : {"x", "y", "z"}) {
    const std::vector<double> y = r.timeseries.Column(ax);
    const std::vector<double> yd = r.timeseries.Column(std::string(ax) + "_des");
    ASSERT_EQ(y.size(), t.size());
    for (size_t i = 0; i < t.size(); ++i) {
      if (t[i] >= 10.0) worst = std::max(worst, std::abs(y[i] - yd[i]));
    }
  }
  std::printf("[ baseline ] %s circle 1.5 kg: IAE x %.4f y %.4f z %.4f, max |e| after 10 s %.4f m\n",
              law.c_str(), r.iae[0], r.iae[1], r.iae[2], worst);
  EXPECT_LT(worst, 0.1);
}

TEST(ClosedLoop, SmcFliesTheCircle) { ExpectBaselineFliesTheCircle("smc"); }
TEST(ClosedLoop, BscFliesTheCircle) { ExpectBaselineFliesTheCircle("bsc"); }

TEST(ClosedLoop, ThesisGainsInBldcModeAreMeasured) {
  // The thesis gains on the BLDC plant (docs/actuation.md): measured, not asserted to fly. The run must
  // finish with a flight status and time (not an internal error) and the same on both plants.
  const Scenario s = Load("circle", {"actuation=bldc", "duration=10"});
  const RunResult m = FlyMujoco(s, /*keep=*/true);
  ASSERT_NE(m.status, FlightStatus::kError) << m.error;
  const FlightOutcome a = FlyAnalytic(s);
  std::printf("[ bldc ] MuJoCo: status %s at t = %.3f s (%s); analytic: %s at %.3f s (%s)\n",
              ToString(m.status), m.status_time,
              m.metrics.value("status_reason", std::string()).c_str(),
              ToString(a.metrics.status), a.metrics.status_time, a.metrics.status_reason.c_str());
  // how much of the flight the motor voltages sat at a bound (0 or V_max)
  const double v_max = QuadModel::Load(s.model)->airframe().VMax();
  const std::vector<double> t = m.timeseries.Column("t");
  double sat = 0.0, first_sat = -1.0;
  for (size_t i = 0; i < t.size(); ++i) {
    bool any = false;
    for (const char* u : {"u1", "u2", "u3", "u4"}) {
      const double v = m.timeseries.At(i, m.timeseries.Index(u));
      any |= v <= 0.0 || v >= v_max;
    }
    if (any) {
      sat += 1.0;
      if (first_sat < 0) first_sat = t[i];
    }
  }
  std::printf("[ bldc ] a motor voltage at 0 or V_max (%.1f V) in %.1f %% of the samples, first "
              "at t = %.3f s; peak rotor speed %.1f rad/s\n",
              v_max, t.empty() ? 0.0 : 100.0 * sat / t.size(), first_sat, m.peak_rotor_speed);
  EXPECT_EQ(m.status, a.metrics.status);
}

}  // namespace
}  // namespace quadsim
