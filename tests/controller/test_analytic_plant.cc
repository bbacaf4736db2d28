// The analytic plant against closed-form solutions of (3.40)/(3.42).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "controller/vehicle/airframe.h"
#include "controller/vehicle/analytic_plant.h"
#include "controller/wind/wind.h"

namespace quadsim {
namespace {

// GIVEN m = 1 kg and all rotors at 287 rad/s (thesis 3.10.1) WHEN flown 5 s THEN the climb is
// the constant-acceleration parabola z = a t^2 / 2 with a = 4 K_T 287^2 / m - g, and nothing
// else moves. RK4 integrates a quadratic exactly, so only round-off remains: 1e-12 m.
TEST(AnalyticPlantTest, EqualRotorsClimbOnTheClosedFormParabola) {
  Airframe a = Airframe::Thesis();
  a.mass = 1.0;
  AnalyticPlant plant(a);
  PlantState x;
  ActuatorCommand cmd;
  cmd.u.setConstant(287.0 * 287.0);
  const double dt = 1e-3;
  for (int k = 0; k < 5000; ++k) plant.StepRK4(k * dt, dt, cmd, &x);
  const double acc = 4.0 * a.k_t * 287.0 * 287.0 / a.mass - a.gravity;
  EXPECT_NEAR(x.body.p_W.z(), 0.5 * acc * 25.0, 1e-12);
  EXPECT_NEAR(x.body.p_W.x(), 0.0, 1e-15);
  EXPECT_NEAR(x.body.p_W.y(), 0.0, 1e-15);
  EXPECT_NEAR(x.body.euler.norm(), 0.0, 1e-15);
  EXPECT_NEAR(x.omega[0], 287.0, 1e-12);
}

// GIVEN hover speed WHEN flown THEN the vehicle stays put: the hover speed formula (3.50)
// and the mixer agree (docs/physics.md: 351.1 rad/s at 1.5 kg, 286.7 rad/s at 1 kg).
TEST(AnalyticPlantTest, HoverSpeedHolds) {
  Airframe a = Airframe::Thesis();
  EXPECT_NEAR(a.HoverSpeed(), 351.1, 0.05);
  a.mass = 1.0;
  EXPECT_NEAR(a.HoverSpeed(), 286.7, 0.05);
  AnalyticPlant plant(a);
  PlantState x;
  ActuatorCommand cmd;
  cmd.u.setConstant(a.HoverSpeed() * a.HoverSpeed());
  for (int k = 0; k < 1000; ++k) plant.StepRK4(k * 1e-3, 1e-3, cmd, &x);
  EXPECT_NEAR(x.body.p_W.norm(), 0.0, 1e-12);
}

// GIVEN a pitch pair (Omega1 < Omega3) THEN tau_theta = l K_T (Omega3^2 - Omega1^2) > 0 (3.24),
// theta grows as tau t^2 / (2 Iyy) at first, and the vehicle drifts to +X (thesis 3.10.2).
TEST(AnalyticPlantTest, PitchPairDriftsPlusX) {
  Airframe a = Airframe::Thesis();
  a.mass = 1.0;
  AnalyticPlant plant(a);
  PlantState x;
  ActuatorCommand cmd;
  cmd.u << 286.99 * 286.99, 287.0 * 287.0, 287.01 * 287.01, 287.0 * 287.0;
  const Eigen::Vector4d w = plant.Wrench(x, cmd);
  const double tau = a.arm_length * a.k_t * (287.01 * 287.01 - 286.99 * 286.99);
  EXPECT_NEAR(w[2], tau, 1e-12);
  EXPECT_NEAR(w[1], 0.0, 1e-15);
  for (int k = 0; k < 100; ++k) plant.StepRK4(k * 1e-3, 1e-3, cmd, &x);
  // 0.1 s: theta = tau t^2 / (2 Iyy); gyroscopic and Euler-coupling terms are 0 (P = 0).
  EXPECT_NEAR(x.body.euler.y(), tau * 0.01 / (2.0 * a.inertia.y()), 1e-9);
  for (int k = 100; k < 5000; ++k) plant.StepRK4(k * 1e-3, 1e-3, cmd, &x);
  EXPECT_GT(x.body.p_W.x(), 0.01);
  // s1 + s3 exceeds 2*287^2 by 2e-4, a yaw torque of 6.5e-11 N m: it turns the drift by a
  // fraction of a milliradian, so Y stays below 1e-3 of X.
  EXPECT_LT(std::abs(x.body.p_W.y()), 1e-3 * x.body.p_W.x());
}

// GIVEN bldc mode and a constant voltage THEN the rotor speed converges to the root of
// a0 + a1 W + a2 W^2 = d V (3.42), with the linearised time constant 1/(a1 + 2 a2 W).
TEST(AnalyticPlantTest, BldcSpeedReachesSteadyState) {
  Airframe a = Airframe::Thesis();
  a.mode = ActuationMode::kBldc;
  AnalyticPlant plant(a);
  PlantState x;
  x.body.p_W.z() = 100.0;  // far from anything; we only look at the motors
  ActuatorCommand cmd;
  const double v = 40.0;
  cmd.u.setConstant(v);
  const MotorParams& m = a.motor;
  const double w_ss = (-m.a1 + std::sqrt(m.a1 * m.a1 - 4 * m.a2 * (m.a0 - m.d * v))) / (2 * m.a2);
  for (int k = 0; k < 2000; ++k) plant.StepRK4(k * 1e-3, 1e-3, cmd, &x);
  // 2 s is > 25 time constants (about 70 ms here): the residual is far below 1e-6 rad/s.
  EXPECT_NEAR(x.omega[0], w_ss, 1e-6);
  EXPECT_NEAR(m.SteadyVoltage(w_ss), v, 1e-9);
  // The default supply limit of docs/actuation.md: the steady voltage at Omega_max, 96.6 V.
  EXPECT_NEAR(a.VMax(), 96.6, 0.05);
}

// Issue 20 item 8: the zero-speed floor of (3.42). With a0 > 0 the ODE alone gives
// dOmega/dt = -a0 at Omega = 0, V = 0 (and -a0 + d V for V < a0/d), which would drive the rotor
// backwards; the plant holds it at rest instead (docs/actuation.md: Omega stays in
// [0, Omega_max]). GIVEN bldc mode, rotors at rest WHEN the derivative is evaluated at V = 0 and
// at V = a0 / (2 d) THEN every dOmega/dt is exactly 0; at V = 2 a0 / d it is the ODE's +a0.
// (The same on the MuJoCo plant: test_plugin, BldcZeroSpeedFloor.)
TEST(AnalyticPlantTest, BldcZeroSpeedFloor) {
  Airframe a = Airframe::Thesis();
  a.mode = ActuationMode::kBldc;
  ASSERT_GT(a.motor.a0, 0.0);
  AnalyticPlant plant(a);
  PlantState x;
  x.body.p_W.z() = 100.0;
  x.omega.setZero();
  for (const double v : {0.0, a.motor.a0 / (2.0 * a.motor.d)}) {
    ActuatorCommand cmd;
    cmd.u.setConstant(v);
    const Vector16d dx = plant.Derivative(0.0, x, cmd);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(dx[12 + i], 0.0) << "V " << v << " rotor " << i + 1;
  }
  ActuatorCommand up;
  up.u.setConstant(2.0 * a.motor.a0 / a.motor.d);
  EXPECT_NEAR(plant.Derivative(0.0, x, up)[12], a.motor.a0, 1e-12 * a.motor.a0);
}

// GIVEN the plus layout WHEN the mixer is built from the rotor positions THEN it is (3.38):
// T = K_T sum s_i, tau_phi = l K_T (s4 - s2), tau_theta = l K_T (s3 - s1),
// tau_psi = K_D (s1 - s2 + s3 - s4); and the allocation is its inverse (3.39). Exact
// arithmetic on the same doubles up to one rounding: 1e-15 relative.
TEST(AnalyticPlantTest, PlusMixerIs338) {
  const Airframe a = Airframe::Thesis();
  const double kt = a.k_t, kd = a.k_d, l = a.arm_length;
  Eigen::Matrix4d expected;
  expected << kt, kt, kt, kt,
              0, -l * kt, 0, l * kt,
              -l * kt, 0, l * kt, 0,
              kd, -kd, kd, -kd;
  EXPECT_LT((a.Mixer() - expected).norm(), 1e-15 * expected.norm());
  EXPECT_LT((a.Allocation() * a.Mixer() - Eigen::Matrix4d::Identity()).norm(), 1e-12);
}

// GIVEN body rates (P, Q, 0), I_xx = I_yy (so w x I w = 0 for R = 0) and rotors with
// Omega_r = 20 rad/s whose roll and pitch torques cancel WHEN the derivative is evaluated THEN
// P_dot = +(J_r/I_xx) Q Omega_r and Q_dot = -(J_r/I_yy) P Omega_r (docs/physics.md: (3.26) with
// the sign corrected; checked against MuJoCo's hinged rotors in test_plugin) exactly.
TEST(AnalyticPlantTest, GyroscopicTermHasTheSpecSigns) {
  const Airframe a = Airframe::Thesis();
  AnalyticPlant plant(a);
  PlantState x;
  x.body.w_B = Eigen::Vector3d(0.5, -0.25, 0.0);
  ActuatorCommand u;
  const Eigen::Vector4d omega(310, 300, 310, 300);
  u.u = omega.cwiseProduct(omega);
  const Vector16d dx = plant.Derivative(0.0, x, u);
  const double omega_r = 20.0;
  EXPECT_NEAR(dx[6], a.j_r / a.inertia.x() * (-0.25) * omega_r, 1e-15);
  EXPECT_NEAR(dx[7], -a.j_r / a.inertia.y() * 0.5 * omega_r, 1e-15);
  EXPECT_LT(dx[6], 0.0);  // Q < 0, Omega_r > 0: P falls
}

// GIVEN a constant disturbance D WHEN hovering THEN D is an acceleration added to the COM's
// (docs/physics.md: the appendix code adds Fx, Fy, Fz to x_ddot), independent of the mass.
TEST(AnalyticPlantTest, DisturbanceIsAnAcceleration) {
  struct Constant : Disturbance {
    Eigen::Vector3d Accel_W(double, const Eigen::Vector3d&) const override {
      return Eigen::Vector3d(0.3, -0.2, 0.1);
    }
    std::string Describe() const override { return "test"; }
  } wind;
  for (double mass : {0.5, 1.5, 18.0}) {
    Airframe a = Airframe::Thesis();
    a.mass = mass;
    AnalyticPlant plant(a, &wind);
    PlantState x;
    ActuatorCommand u;
    u.u.setConstant(a.HoverSpeed() * a.HoverSpeed());
    const Vector16d dx = plant.Derivative(0.0, x, u);
    EXPECT_LT((dx.segment<3>(3) - Eigen::Vector3d(0.3, -0.2, 0.1)).norm(), 1e-12) << mass;
  }
}

// GIVEN a tumbling, precessing flight (Omega_r = 80 rad/s, body rates up to 40 rad/s) WHEN
// integrated with h and h/2 THEN the error against a fine reference (h = 1e-5) falls by 2^4 = 16
// (fourth order), 14..18 allowing for O(h) corrections to the ratio.
TEST(AnalyticPlantTest, Rk4IsFourthOrder) {
  Airframe a = Airframe::Thesis();
  a.mass = 1.0;
  AnalyticPlant plant(a);
  ActuatorCommand u;
  const Eigen::Vector4d omega(307, 267, 307, 267);
  u.u = omega.cwiseProduct(omega);
  auto fly = [&](double h) {
    PlantState x;
    x.body.w_B = Eigen::Vector3d(0.4, -0.3, 0.2);
    x.omega = omega;
    const int n = static_cast<int>(std::lround(2.0 / h));
    for (int k = 0; k < n; ++k) plant.StepRK4(k * h, h, u, &x);
    return x.body;
  };
  const State ref = fly(1e-5), s1 = fly(2e-3), s2 = fly(1e-3);
  const double e1 = (s1.p_W - ref.p_W).norm(), e2 = (s2.p_W - ref.p_W).norm();
  EXPECT_NEAR(e1 / e2, 16.0, 2.0) << e1 << " " << e2;
  EXPECT_LT(e2, 1e-6);
}

}  // namespace
}  // namespace quadsim
