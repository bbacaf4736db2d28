// The battery of bldc mode (controller/vehicle/battery.h) against closed forms: the open-circuit
// table and its source, the motor current read from (3.42) and its energy balance, the terminal
// voltage V = E - R I solved with the ESC's power balance, coulomb counting at constant current
// and the SoC ODE at constant power, and the analytic plant's depletion time.
//
// Tolerances: the table is the Chen & Rincon-Mora fit rounded to 0.1 mV, so it equals the fit to
// 5e-5 V at its points. The supply is a few products and one square root per piece, so closed
// forms evaluated independently agree to 1e-12 relative. Coulomb counting at constant current is
// exact under the per-step (Euler) update: only round-off over the steps remains (1e-12). The
// constant-power ODE is integrated by the same Euler update: its global error is
// t * dt / 2 * max|SoC''|, SoC'' = -(P / 3600 / C)^2 n b / E^3 (5.5e-7 after 20 s for the
// numbers below, measured 4.9e-7), so 1e-6 on SoC, n b 1e-6 on V and I / E of that on I.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "controller/control/flight_loop.h"
#include "controller/sim/analytic_flight_plant.h"
#include "controller/sim/flight.h"
#include "controller/vehicle/airframe.h"
#include "controller/vehicle/battery.h"

namespace quadsim {
namespace {

Airframe BldcThesis() {
  Airframe a = Airframe::Thesis();
  a.mode = ActuationMode::kBldc;
  return a;
}

double ChenRinconMora(double s) {
  return -1.031 * std::exp(-35.0 * s) + 3.685 + 0.2156 * s - 0.1178 * s * s + 0.3201 * s * s * s;
}

// GIVEN the shipped LiPo table THEN every point is the cited fit (to its 0.1 mV rounding), it
// spans SoC 0..1, and between points the voltage is the straight line; outside it is held.
TEST(BatteryTest, LipoTableIsTheCitedFitAndInterpolatesLinearly) {
  const std::vector<OcvPoint>& t = LipoCellOcv();
  ASSERT_GE(t.size(), 10u);
  EXPECT_EQ(t.front().soc, 0.0);
  EXPECT_EQ(t.back().soc, 1.0);
  for (const OcvPoint& p : t) EXPECT_NEAR(p.volts, ChenRinconMora(p.soc), 5e-5) << p.soc;

  BatteryConfig c;
  c.ocv = {{0.0, 3.0}, {0.5, 3.5}, {1.0, 4.5}};
  const Battery b(c, BldcThesis());
  EXPECT_DOUBLE_EQ(b.CellOcv(0.0), 3.0);
  EXPECT_DOUBLE_EQ(b.CellOcv(0.25), 3.25);
  EXPECT_DOUBLE_EQ(b.CellOcv(0.5), 3.5);
  EXPECT_DOUBLE_EQ(b.CellOcv(0.75), 4.0);
  EXPECT_DOUBLE_EQ(b.CellOcv(1.0), 4.5);
  EXPECT_DOUBLE_EQ(b.CellOcv(-0.2), 3.0);  // held below the table
  EXPECT_DOUBLE_EQ(b.CellOcv(1.5), 4.5);
}

// GIVEN the thesis motor THEN k_e = a1/d, R_m = a1/(J_r d^2), and at a steady speed the
// electrical power V i equals the mechanical losses J_r (a0 + a2 Omega^2) Omega plus the copper
// loss i^2 R_m: (3.42) read as a DC motor conserves energy. At hover (351.1 rad/s) 2.22 A.
TEST(BatteryTest, MotorCurrentFromTheBldcModelConservesEnergy) {
  const Airframe a = BldcThesis();
  const MotorElectrics e = MotorElectrics::From(a.motor, a.j_r);
  EXPECT_NEAR(e.k_e, 6.0612 / 280.19, 1e-15);
  EXPECT_NEAR(e.r, 6.0612 / (2.8385e-5 * 280.19 * 280.19), 1e-12);
  for (double omega : {100.0, a.HoverSpeed(), 1200.0}) {
    const double v = a.motor.SteadyVoltage(omega);
    const double i = e.Current(v, omega);
    const double mech = a.j_r * (a.motor.a0 + a.motor.a2 * omega * omega) * omega;
    EXPECT_NEAR(v * i, mech + i * i * e.r, 1e-12 * v * i) << omega;
  }
  EXPECT_NEAR(e.Current(a.motor.SteadyVoltage(a.HoverSpeed()), a.HoverSpeed()), 2.22, 0.005);
}

// GIVEN a pack and motors below the supply (the ESCs pass P = sum u_i i_i) THEN the terminal
// voltage is the larger root of V^2 - E V + R P = 0 and drops by exactly R I; with every motor
// limited by the pack (u above V) V = (E + R sum k_e Omega_i / R_m) / (1 + 4 R / R_m).
TEST(BatteryTest, TerminalVoltageDropsByRTimesTheCurrent) {
  const Airframe a = BldcThesis();
  BatteryConfig c;
  c.cells = 6;
  c.r_internal = 0.12;
  const Battery b(c, a);
  const MotorElectrics e = b.motor();
  const double soc = 0.63;
  const double emf_v = 6 * b.CellOcv(soc);
  const Eigen::Vector4d omega(340.0, 360.0, 351.0, 300.0);
  const Eigen::Vector4d u(13.0, 14.5, 13.7, 12.1);
  double p = 0.0;
  for (int i = 0; i < 4; ++i) p += u[i] * e.Current(u[i], omega[i]);
  const SupplyPoint s = b.Solve(soc, u, omega);
  const double v_expect = 0.5 * (emf_v + std::sqrt(emf_v * emf_v - 4.0 * c.r_internal * p));
  EXPECT_NEAR(s.voltage, v_expect, 1e-12 * emf_v);
  EXPECT_NEAR(s.current, p / v_expect, 1e-12 * s.current);
  EXPECT_NEAR(emf_v - s.voltage, c.r_internal * s.current, 1e-12 * emf_v);
  EXPECT_GT(s.current, 4.0);  // about 5.6 A at 22.6 V: not a vacuous drop

  const Eigen::Vector4d high = Eigen::Vector4d::Constant(1e3);  // every motor at the pack voltage
  const SupplyPoint l = b.Solve(soc, high, omega);
  const double rr = c.r_internal / e.r;
  const double v_lim = (emf_v + rr * e.k_e * omega.sum()) / (1.0 + 4.0 * rr);
  EXPECT_NEAR(l.voltage, v_lim, 1e-12 * emf_v);
  EXPECT_NEAR(emf_v - l.voltage, c.r_internal * l.current, 1e-12 * emf_v);

  // no resistance: the open-circuit voltage; no command: no current
  c.r_internal = 0.0;
  EXPECT_DOUBLE_EQ(Battery(c, a).Solve(soc, u, omega).voltage, emf_v);
  EXPECT_DOUBLE_EQ(b.Solve(soc, Eigen::Vector4d::Zero(), omega).current, 0.0);
  EXPECT_DOUBLE_EQ(b.Solve(soc, Eigen::Vector4d::Zero(), omega).voltage, emf_v);
}

// GIVEN 2000 random supplies (state of charge, resistance up to 2 ohm, commands from 0 to 40 V
// around and above the pack, speeds 0..600 rad/s) THEN the solution is a root of
// h(V) = V^2 - E V + R P(V) (to 1e-9 E^2: round-off of the quadratics) and the largest one: h
// stays >= 0 on a grid of 200 voltages above it (the physical operating point, reached from no
// load by continuity), and V = E - R I.
TEST(BatteryTest, SupplyIsTheLargestRootForRandomLoads) {
  const Airframe a = BldcThesis();
  BatteryConfig c;
  unsigned state = 12345;
  auto uniform = [&state](double lo, double hi) {
    state = state * 1664525u + 1013904223u;
    return lo + (hi - lo) * (state >> 8) / double(1u << 24);
  };
  for (int n = 0; n < 2000; ++n) {
    c.r_internal = uniform(0.0, 2.0);
    const Battery b(c, a);
    const MotorElectrics e = b.motor();
    const double soc = uniform(0.0, 1.0);
    Eigen::Vector4d u, omega;
    for (int i = 0; i < 4; ++i) {
      u[i] = uniform(0.0, 40.0);
      omega[i] = uniform(0.0, 600.0);
    }
    auto h = [&](double v) {
      double p = 0.0;
      for (int i = 0; i < 4; ++i) {
        const double vi = std::min(u[i], v);
        p += std::max(vi * e.Current(vi, omega[i]), 0.0);
      }
      return v * v - 6 * b.CellOcv(soc) * v + c.r_internal * p;
    };
    const SupplyPoint s = b.Solve(soc, u, omega);
    const double emf_v = 6 * b.CellOcv(soc);
    ASSERT_GT(s.voltage, 0.0) << n;
    ASSERT_LE(s.voltage, emf_v) << n;
    ASSERT_NEAR(h(s.voltage), 0.0, 1e-9 * emf_v * emf_v) << n;
    ASSERT_NEAR(emf_v - s.voltage, c.r_internal * s.current, 1e-9 * emf_v) << n;
    for (int k = 1; k <= 200; ++k) {
      const double v = s.voltage + (emf_v - s.voltage) * k / 200.0;
      ASSERT_GE(h(v), -1e-9 * emf_v * emf_v) << n << " at " << v;
    }
  }
}

// GIVEN a flat open-circuit curve and a constant command at constant rotor speeds (constant
// power at constant voltage: a constant current) WHEN stepped 20000 times THEN the state of
// charge is the coulomb count soc0 - I t / (3600 C).
TEST(BatteryTest, CoulombCountingAtConstantCurrentIsTheClosedForm) {
  BatteryConfig c;
  c.cells = 4;
  c.capacity_ah = 0.05;
  c.r_internal = 0.05;
  c.soc0 = 0.9;
  c.ocv = {{0.0, 3.7}, {1.0, 3.7}};
  Battery b(c, BldcThesis());
  const Eigen::Vector4d omega = Eigen::Vector4d::Constant(351.1);
  const Eigen::Vector4d u = Eigen::Vector4d::Constant(13.64);
  const double dt = 1e-3;
  b.Reset();
  for (int k = 0; k < 20000; ++k) b.Step(u, omega, dt);
  const double i = b.step_start().current;
  EXPECT_GT(i, 5.0);
  EXPECT_NEAR(b.soc(), 0.9 - i * 20.0 / (3600.0 * 0.05), 1e-12);
}

// GIVEN a linear open-circuit curve E(s) = n (a + b s), no resistance and a constant power P
// WHEN stepped THEN the state of charge follows the ODE's closed form
// n (a s + b s^2 / 2) |_{s0}^{s} = -P t / 3600 / C and the voltage is E(s(t)).
TEST(BatteryTest, VoltageFollowsItsOwnOdeAtConstantPower) {
  BatteryConfig c;
  c.cells = 6;
  c.capacity_ah = 0.1;
  c.r_internal = 0.0;
  c.soc0 = 1.0;
  c.ocv = {{0.0, 3.2}, {1.0, 4.2}};
  const double n = 6, a0 = 3.2, b1 = 1.0;
  Battery b(c, BldcThesis());
  const MotorElectrics e = b.motor();
  const Eigen::Vector4d omega = Eigen::Vector4d::Constant(351.1);
  const Eigen::Vector4d u = Eigen::Vector4d::Constant(13.64);
  const double p = 4.0 * 13.64 * e.Current(13.64, 351.1);
  const double dt = 1e-3;
  b.Reset();
  for (int k = 1; k <= 20000; ++k) {
    b.Step(u, omega, dt);
    if (k % 5000 != 0) continue;
    const double t = k * dt;
    // (n b / 2) s^2 + n a s - K = 0, K = n a s0 + n b s0^2 / 2 - P t / 3600 / C
    const double kk = n * a0 + n * b1 / 2.0 - p * t / 3600.0 / c.capacity_ah;
    const double s = (-n * a0 + std::sqrt(n * a0 * n * a0 + 2.0 * n * b1 * kk)) / (n * b1);
    EXPECT_NEAR(b.soc(), s, 1e-6) << t;
    const SupplyPoint now = b.Solve(b.soc(), u, omega);  // a probe: Solve does not move the charge
    EXPECT_NEAR(now.voltage, n * (a0 + b1 * s), n * b1 * 1e-6) << t;
    EXPECT_NEAR(now.current, p / (n * (a0 + b1 * s)), 1e-6 * n * b1 * 6.0 / 20.0) << t;
  }
  EXPECT_LT(b.soc(), 0.75);  // a real draw: 28 % of the pack in 20 s
}

// A command source that holds a constant voltage on every rotor.
class ConstantVoltage : public StageControl {
 public:
  explicit ConstantVoltage(double v) { cmd_.u.setConstant(v); }
  ActuatorCommand AtStage(double, const State&, const Eigen::Vector4d&) override { return cmd_; }

 private:
  ActuatorCommand cmd_;
};

// GIVEN the analytic plant with a small pack, a flat curve (so the current is constant) and a
// SoC cutoff, rotors held at a steady speed by their steady voltage WHEN stepped THEN Depleted
// turns true at the first step whose start has SoC below the cutoff, t* = (soc0 - cut) 3600 C / I
// (within one step, dt = 1 ms); with a voltage cutoff it is the SoC where E - R I crosses it.
TEST(BatteryTest, AnalyticPlantDepletesAtTheClosedFormTime) {
  const Airframe a = BldcThesis();
  const double omega_h = a.HoverSpeed();
  const double v_h = a.motor.SteadyVoltage(omega_h);
  BatteryConfig c;
  c.cells = 4;
  c.capacity_ah = 0.01;
  c.r_internal = 0.08;
  c.soc0 = 0.8;
  c.cutoff_soc = 0.5;
  c.ocv = {{0.0, 3.7}, {1.0, 3.7}};
  AnalyticFlightPlant plant(a, nullptr, nullptr, nullptr, &c);
  ConstantVoltage control(v_h);
  plant.Reset(State(), Eigen::Vector4d::Constant(omega_h));
  const double dt = 1e-3;
  std::string reason;
  double t_depleted = -1.0;
  for (int k = 0; k < 100000; ++k) {
    plant.Step(k * dt, dt, &control);
    if (plant.battery()->Depleted(&reason)) {
      t_depleted = k * dt;
      break;
    }
  }
  const double i = plant.battery()->step_start().current;
  EXPECT_NEAR(plant.rotor_speeds()[0], omega_h, 1e-9);  // the supply never limited the motors
  const double t_star = (0.8 - 0.5) * 3600.0 * 0.01 / i;
  EXPECT_GE(t_depleted, t_star - 1e-9);
  EXPECT_LE(t_depleted, t_star + dt + 1e-9);
  EXPECT_NE(reason.find("SoC"), std::string::npos) << reason;

  // a voltage cutoff on a sloped curve: E(s) - R I = n * cutoff at s* = (cut + R I / n - 3.2)
  c.cutoff_soc = 0.0;
  c.ocv = {{0.0, 3.2}, {1.0, 4.2}};
  c.cutoff_volts = 3.7;
  AnalyticFlightPlant sloped(a, nullptr, nullptr, nullptr, &c);
  sloped.Reset(State(), Eigen::Vector4d::Constant(omega_h));
  double soc_at = -1.0, v_at = 0.0;
  for (int k = 0; k < 100000; ++k) {
    sloped.Step(k * dt, dt, &control);
    if (sloped.battery()->Depleted(&reason)) {
      soc_at = sloped.battery()->step_start().soc;
      v_at = sloped.battery()->step_start().voltage;
      break;
    }
  }
  const SupplyPoint last = sloped.battery()->step_start();
  const double s_star = 3.7 + c.r_internal * last.current / 4.0 - 3.2;
  // one step moves SoC by I dt / 3600 / C = 1.6e-4 and the current by less than 1e-3 relative
  EXPECT_NEAR(soc_at, s_star, 3e-4);
  EXPECT_LT(v_at, 4 * 3.7);
  EXPECT_NE(reason.find("terminal voltage"), std::string::npos) << reason;
}

// GIVEN the closed loop (BSMC, bldc) holding hover at its set point on a 4S pack with a flat
// curve and a SoC cutoff WHEN flown by the engine THEN the flight ends battery_depleted at the
// closed-form time t* = (soc0 - cut) 3600 C / I with I the hover current of the closed form
// V = (E + sqrt(E^2 - 4 R P)) / 2, I = P / V, P = 4 u_h i_h: within one step (the status fires
// at the first step whose start is past t*) plus 1e-6 relative (the loop holds the hover speed
// to round-off: measured below).
TEST(BatteryTest, HoverEndsBatteryDepletedAtTheClosedFormTime) {
  FlightLoopConfig cfg;
  cfg.airframe.mode = ActuationMode::kBldc;
  cfg.actuation.mode = ActuationMode::kBldc;
  cfg.trajectory_params = {{"x", "0"}, {"y", "0"}, {"z", "1"}, {"psi", "0"}};
  std::string error;
  std::unique_ptr<FlightLoop> loop = FlightLoop::Create(cfg, &error);
  ASSERT_TRUE(loop) << error;
  BatteryConfig c;
  c.cells = 4;
  c.capacity_ah = 0.05;
  c.r_internal = 0.1;
  c.soc0 = 0.9;
  c.cutoff_soc = 0.6;
  c.ocv = {{0.0, 3.7}, {1.0, 3.7}};
  AnalyticFlightPlant plant(cfg.airframe, nullptr, nullptr, nullptr, &c);
  FlightSpec spec;
  spec.duration = 20.0;
  spec.x0.p_W = Eigen::Vector3d(0, 0, 1);
  spec.x0.euler.setZero();
  const double omega_h = cfg.airframe.HoverSpeed();
  spec.omega0 = Eigen::Vector4d::Constant(omega_h);
  const FlightOutcome out = Fly(&plant, loop.get(), spec);

  const double u_h = cfg.airframe.motor.SteadyVoltage(omega_h);
  const MotorElectrics e = MotorElectrics::From(cfg.airframe.motor, cfg.airframe.j_r);
  const double p = 4.0 * u_h * (u_h - e.k_e * omega_h) / e.r;
  const double emf_v = 4 * 3.7;
  const double v = 0.5 * (emf_v + std::sqrt(emf_v * emf_v - 4.0 * c.r_internal * p));
  const double t_star = (0.9 - 0.6) * 3600.0 * c.capacity_ah / (p / v);
  EXPECT_EQ(out.metrics.status, FlightStatus::kBatteryDepleted) << out.metrics.status_reason;
  EXPECT_STREQ(ToString(out.metrics.status), "battery_depleted");
  EXPECT_GE(out.metrics.status_time, t_star * (1 - 1e-6));
  EXPECT_LE(out.metrics.status_time, t_star * (1 + 1e-6) + spec.dt);
  EXPECT_NEAR(out.t_end, out.metrics.status_time, 1e-12);
  EXPECT_GT(t_star, 5.0);  // the flight really hovered that long
  EXPECT_NEAR(plant.state().p_W.z(), 1.0, 1e-6);
  FlightStatus parsed = FlightStatus::kOk;
  EXPECT_TRUE(ParseFlightStatus("battery_depleted", &parsed));
  EXPECT_EQ(parsed, FlightStatus::kBatteryDepleted);
}

// Bad configurations name the field; a battery needs bldc actuation.
TEST(BatteryTest, BadConfigurationsAreRefusedNamingTheField) {
  struct Case {
    const char* field;
    void (*edit)(BatteryConfig*);
  } cases[] = {
      {"cells", [](BatteryConfig* c) { c->cells = 0; }},
      {"capacity", [](BatteryConfig* c) { c->capacity_ah = 0.0; }},
      {"r_internal", [](BatteryConfig* c) { c->r_internal = -1.0; }},
      {"soc0", [](BatteryConfig* c) { c->soc0 = 1.5; }},
      {"soc0", [](BatteryConfig* c) { c->soc0 = 0.0; }},
      {"ocv", [](BatteryConfig* c) { c->ocv = {{0.0, 3.7}}; }},
      {"ocv", [](BatteryConfig* c) { c->ocv = {{0.5, 3.7}, {0.5, 3.8}}; }},
      {"ocv", [](BatteryConfig* c) { c->ocv = {{0.0, 3.7}, {1.2, 3.8}}; }},
      {"ocv", [](BatteryConfig* c) { c->ocv = {{0.0, -3.7}, {1.0, 3.8}}; }},
      {"cutoff", [](BatteryConfig* c) { c->cutoff_volts = NAN; }},
      {"cutoff_soc", [](BatteryConfig* c) { c->cutoff_soc = 1.0; }},
  };
  for (const Case& cs : cases) {
    BatteryConfig c;
    cs.edit(&c);
    const std::string error = c.Validate();
    EXPECT_EQ(error.rfind(std::string(cs.field) + ":", 0), 0u) << cs.field << ": " << error;
    EXPECT_THROW(Battery(c, BldcThesis()), std::invalid_argument);
  }
  EXPECT_EQ(BatteryConfig().Validate(), "");
  BatteryConfig c;
  EXPECT_THROW(AnalyticFlightPlant(Airframe::Thesis(), nullptr, nullptr, nullptr, &c),
               std::invalid_argument);  // ideal actuation
  Airframe no_emf = BldcThesis();
  no_emf.motor.a1 = 0.0;
  EXPECT_THROW(Battery(c, no_emf), std::invalid_argument);
}

}  // namespace
}  // namespace quadsim
