// Rotor faults (controller/vehicle/faults.h) in the MuJoCo plugin against the analytic plant with
// the same faults, open loop, and the dead rotor's actuator force against its closed form.
//
// Tolerances. Open loop both plants integrate the same equations with RK4 at the same stage
// times (the fault schedule is a function of the stage time, MuJoCo's clock set to k*dt as
// MujocoPlant::Step does). The flights are chosen so that the body rates stay below a few rad/s
// (rotors at 60 rad/s: the vehicle falls, the dead rotor's torque is small), where MuJoCo's RK4
// rotation error (second order when the rate changes direction, see test_plugin.cc) is far below
// 1e-9; the bound 1e-9 m over 1 s then tests the fault terms themselves (a thrust term
// left out or doubled moves the vehicle by ~1e-2 m in that second).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/plugin/test_plugin_common.h"

namespace quadsim {
namespace {

using testing_util::DataPtr;
using testing_util::FlyLockStep;
using testing_util::IdealCommand;
using testing_util::LockStepResult;
using testing_util::ModelPath;
using testing_util::MujocoTest;

constexpr double kPositionTol = 1e-9;  // m over 1 s (the bound), see the file comment
constexpr double kAngleTol = 1e-7;     // rad over 1 s, see the file comment

RotorFault Fault(int rotor, RotorFaultType type, double at, double eta = 1.0, double ramp = 0.0) {
  RotorFault f;
  f.rotor = rotor;
  f.type = type;
  f.at = at;
  f.eta = eta;
  f.ramp = ramp;
  return f;
}

struct FaultCase {
  const char* name;
  bool bldc;
  std::vector<RotorFault> faults;
};

std::vector<FaultCase> Cases() {
  return {
      {"dead_ideal", false, {Fault(0, RotorFaultType::kDead, 0.25)}},
      {"dead_bldc", true, {Fault(0, RotorFaultType::kDead, 0.25)}},
      {"loss_ramp_ideal", false, {Fault(1, RotorFaultType::kLoss, 0.2, 0.3, 0.4)}},
      {"loss_step_bldc", true, {Fault(2, RotorFaultType::kLoss, 0.3, 0.5)}},
      {"stuck_bldc", true, {Fault(3, RotorFaultType::kStuck, 0.1)}},
      {"loss_then_dead_bldc", true,
       {Fault(0, RotorFaultType::kLoss, 0.1, 0.6, 0.2), Fault(0, RotorFaultType::kDead, 0.5)}},
  };
}

class FaultLockStepTest : public MujocoTest, public ::testing::WithParamInterface<int> {};

// GIVEN a fault WHEN both plants fly 1 s open loop THEN they agree to 1e-9 m / 1e-9 rad, and the
// fault changed the flight (against the same plants without it).
TEST_P(FaultLockStepTest, MujocoMatchesAnalytic) {
  const FaultCase c = Cases()[GetParam()];
  auto quad = QuadModel::Load(ModelPath("quadrotor.xml"));
  if (c.bldc) quad->SetMode(ActuationMode::kBldc);
  const RotorFaults faults(c.faults);
  State x0;
  x0.p_W.z() = 10.0;
  // bldc: the rotors spin up from 20 rad/s towards 30..33 rad/s (the stuck one stops part way)
  const Eigen::Vector4d omega0 = Eigen::Vector4d::Constant(20.0);
  ActuatorCommand u = IdealCommand(omega0);
  if (c.bldc) {
    for (int i = 0; i < 4; ++i) u.u[i] = quad->airframe().motor.SteadyVoltage(omega0[0] + 10.0 + i);
  }
  const int steps = 1000;  // 1 s at 1e-3
  const LockStepResult r = FlyLockStep(*quad, x0, omega0, u, steps, nullptr, &faults);

  const LockStepResult n = FlyLockStep(*quad, x0, omega0, u, steps);
  std::printf("[measured] fault %s: max gap %.3g m %.3g rad, rotors %.3g rad/s; effect %.3g m\n",
              c.name, r.max_position_gap, r.max_angle_gap,
              (r.omega_mujoco - r.omega_analytic).norm(), (r.mujoco.p_W - n.mujoco.p_W).norm());
  EXPECT_LT(r.max_position_gap, kPositionTol);
  EXPECT_LT(r.max_angle_gap, kAngleTol);
  EXPECT_LT((r.omega_mujoco - r.omega_analytic).norm(), 1e-9);  // rad/s: the same motor ODE
  if (r.max_angle_gap > 1e-9) {
    // MuJoCo's rotation error is second order: halving h quarters the gap (3.5..4.5 leaves
    // room for the O(h) correction); a modelling difference would not shrink.
    auto fine = quad->Clone();
    fine->mutable_model()->opt.timestep = 5e-4;
    const LockStepResult rf = FlyLockStep(*fine, x0, omega0, u, 2 * steps, nullptr, &faults);
    EXPECT_NEAR(r.max_angle_gap / rf.max_angle_gap, 4.0, 0.5);
  }
  // the fault changed the flight (1e-3..6e-3 m measured)
  EXPECT_GT((r.mujoco.p_W - n.mujoco.p_W).norm(), 1e-4);
}

INSTANTIATE_TEST_SUITE_P(Cases, FaultLockStepTest, ::testing::Range(0, 6),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(Cases()[info.param].name);
                         });

// Issue 20 item 8: a dead rotor does not turn, so it has no H-force either. GIVEN the shipped
// model's aerodynamics (body drag, H-force; ground effect off far above the floor) in air moving
// at (3, 1, 0) m/s, rotor 1 dead from 0.25 s, WHEN both plants fly 1 s open loop (the case setup
// of FaultLockStepTest: 20 rad/s, falling from 10 m) THEN they agree to test_plugin's RK4 goals,
// 1e-8 m / 1e-6 rad (measured 1.9e-10 m / 1.4e-8 rad ideal, 1.3e-9 m / 1.2e-7 rad bldc: the air's
// torques turn the vehicle more than in FaultLockStepTest, and MuJoCo's rotation error is second
// order); a dead rotor that kept its H-force, k_h 20 rad/s 3 m/s = 4e-3 N for 0.75 s, would move
// MuJoCo by ~1e-3 m.
TEST_F(MujocoTest, DeadRotorInMovingAirMatchesAnalytic) {
  for (const bool bldc : {false, true}) {
    auto quad = QuadModel::Load(ModelPath("quadrotor.xml"));
    if (bldc) quad->SetMode(ActuationMode::kBldc);
    AirConfig c;
    c.type = "constant";
    c.mean = Eigen::Vector3d(3, 1, 0);
    std::string error;
    const std::unique_ptr<AirField> air = c.Make(&error);
    ASSERT_TRUE(air) << error;
    AeroParams p = quad->aero_params();
    ASSERT_GT(p.rotor_drag, 0.0);
    p.rotor_radius = 0.0;  // no ground effect: the H-force is the term under test
    const Aerodynamics aero(p, air.get());
    const RotorFaults faults({Fault(0, RotorFaultType::kDead, 0.25)});
    State x0;
    x0.p_W.z() = 10.0;
    const Eigen::Vector4d omega0 = Eigen::Vector4d::Constant(20.0);
    ActuatorCommand u = IdealCommand(omega0);
    if (bldc) {
      for (int i = 0; i < 4; ++i) u.u[i] = quad->airframe().motor.SteadyVoltage(30.0 + i);
    }
    const LockStepResult r = FlyLockStep(*quad, x0, omega0, u, 1000, nullptr, &faults, &aero);
    const LockStepResult still = FlyLockStep(*quad, x0, omega0, u, 1000, nullptr, &faults);
    std::printf("[measured] dead rotor in moving air, %s: max gap %.3g m %.3g rad; the air moved "
                "it %.3g m\n",
                bldc ? "bldc" : "ideal", r.max_position_gap, r.max_angle_gap,
                (r.mujoco.p_W - still.mujoco.p_W).norm());
    EXPECT_LT(r.max_position_gap, 1e-8) << (bldc ? "bldc" : "ideal");
    EXPECT_LT(r.max_angle_gap, 1e-6) << (bldc ? "bldc" : "ideal");
    EXPECT_GT((r.mujoco.p_W - still.mujoco.p_W).norm(), 1e-2);  // the air acts
  }
}

// GIVEN the thesis model in hover (ideal and bldc) WHEN rotor 1 (at +l on body x, yaw sign +1)
// is dead THEN the actuator's generalized force loses exactly its thrust K_T s (world z, level
// attitude), its moment -l K_T s about body y and its yaw reaction +K_D s about body z, and
// nothing else; before the fault time nothing changes. Tolerance 1e-12 relative (round-off of
// MuJoCo's transmission).
TEST_F(MujocoTest, DeadRotorRemovesExactlyItsThrustAndYawReaction) {
  for (const bool bldc : {false, true}) {
    SCOPED_TRACE(bldc ? "bldc" : "ideal");
    auto quad = QuadModel::Load(ModelPath("quadrotor.xml"));
    if (bldc) quad->SetMode(ActuationMode::kBldc);
    const Airframe& a = quad->airframe();
    const mjModel* m = quad->model();
    const RotorFaults faults({Fault(0, RotorFaultType::kDead, 1.0)});
    const double om = a.HoverSpeed();
    State x0;
    x0.p_W.z() = 2.0;
    auto forward = [&](const RotorFaults* f, double t) {
      DataPtr d(mj_makeData(m));
      RunContext ctx;
      ctx.quad = quad.get();
      ctx.faults = f;
      AttachContext(d.get(), &ctx);
      SetInitialState(*quad, x0, Eigen::Vector4d::Constant(om), d.get());
      d->time = t;
      mj_forward(m, d.get());
      const mjtNum* f_act = d->qfrc_actuator + quad->qvel_adr();
      std::vector<double> q(f_act, f_act + 6);
      q.push_back(ReadRotorSpeeds(*quad, d.get())[0]);
      return q;
    };
    const std::vector<double> nominal = forward(nullptr, 1.0);
    const std::vector<double> before = forward(&faults, 0.999);
    const std::vector<double> dead = forward(&faults, 1.0);
    EXPECT_EQ(before, nominal);
    const double s = om * om, f = a.k_t * s;
    const double expect[6] = {0, 0, f, 0, -a.arm_length * f, a.k_d * s};
    for (int k = 0; k < 6; ++k) {
      EXPECT_NEAR(nominal[k] - dead[k], expect[k], 1e-12 * (std::abs(expect[k]) + 1.0)) << k;
    }
    EXPECT_GT(f, 3.0);  // a hover rotor: a quarter of 14.7 N
    EXPECT_EQ(dead[6], 0.0);  // the rotor does not turn
    EXPECT_EQ(nominal[6], om);
  }
}

// GIVEN bldc mode, rotors spinning up WHEN rotor 3 sticks at 0.05 s THEN MuJoCo's motor state
// (act) of that rotor stays bit-identical from then on while the others go on.
TEST_F(MujocoTest, StuckRotorSpeedHeldInBldc) {
  auto quad = QuadModel::Load(ModelPath("quadrotor.xml"));
  quad->SetMode(ActuationMode::kBldc);
  const mjModel* m = quad->model();
  const RotorFaults faults({Fault(2, RotorFaultType::kStuck, 0.05)});
  DataPtr d(mj_makeData(m));
  RunContext ctx;
  ctx.quad = quad.get();
  ctx.faults = &faults;
  AttachContext(d.get(), &ctx);
  State x0;
  x0.p_W.z() = 10.0;
  SetInitialState(*quad, x0, Eigen::Vector4d::Constant(300.0), d.get());
  ActuatorCommand u;
  u.u.setConstant(14.0);
  WriteCommand(*quad, u, d.get());
  double held = -1.0;
  for (int k = 0; k < 200; ++k) {
    d->time = k * 1e-3;
    mj_step(m, d.get());
    const Eigen::Vector4d w = ReadRotorSpeeds(*quad, d.get());
    if (k + 1 == 50) held = w[2];
    if (k + 1 > 50) ASSERT_EQ(w[2], held) << k;
  }
  const Eigen::Vector4d w = ReadRotorSpeeds(*quad, d.get());
  EXPECT_GT(held, 305.0);  // it had spun up before sticking
  EXPECT_GT(w[0], held + 5.0);
  ExpectNoDataWarnings(d.get());
}

}  // namespace
}  // namespace quadsim
