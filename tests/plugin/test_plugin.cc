// Differential tests of the MuJoCo plant (plugin/quad_model.cc + models/quadrotor.xml) against
// the independent analytic plant (controller/vehicle/analytic_plant.cc), a native MuJoCo motor and the
// BLDC ODE's own solution.
//
// Tolerances. The analytic plant integrates (3.40) with classic RK4 on (position, ZYX Euler
// angles): fourth order (measured: halving h divides its error by 16). MuJoCo's RK4 is fourth
// order in translation and for rotations about a fixed axis, but only second order when the
// body rate changes direction (it integrates the quaternion once from the step's start with the
// mean stage velocity, dropping the commutator term ~ h^3/12 |w x w_dot| per step; see
// GyroscopicTorqueMatchesAnalytic). For the open-loop 287 rad/s cases the rates stay < 0.3
// rad/s and that term is < 1e-9 rad, so the RK4 goal of 1e-6 m / 1e-6 rad applies directly and
// a larger gap is a modelling difference (measured: <= 4e-13 m and 8e-14 rad, printed as
// [measured]).
// Attitudes are compared by the angle of R_analytic^T R_mujoco (wrap-free). MuJoCo's Euler is
// semi-implicit on (qvel, qpos) and explicit on act: first order, so Euler runs are checked by
// first-order convergence (halving h halves the gap, which a modelling error would not do) or
// against the matching explicit-Euler recurrence.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <regex>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "controller/wind/wind.h"
#include "tests/plugin/test_plugin_common.h"

namespace quadsim {
namespace {

using testing_util::DataPtr;
using testing_util::FlyLockStep;
using testing_util::IdealCommand;
using testing_util::LockStepResult;
using testing_util::ModelPath;
using testing_util::MujocoTest;

constexpr double kRk4PositionTol = 1e-6;  // m, see the file comment
constexpr double kRk4AngleTol = 1e-6;     // rad
constexpr int kSteps5s = 5000;            // 5 s at dt = 1e-3

struct OpenLoopCase {
  const char* name;
  Eigen::Vector4d omega;  // rad/s, rotors 1..4
};

std::vector<OpenLoopCase> OpenLoopCases() {
  return {
      {"hover", Eigen::Vector4d(287, 287, 287, 287)},
      // Omega3 > Omega1: nose-down pitch (theta > 0), thrust tilts towards +X (thesis 3.10).
      {"drift_x", Eigen::Vector4d(286.99, 287, 287.01, 287)},
      // Omega2 > Omega4: roll phi < 0, thrust tilts towards +Y.
      {"drift_y", Eigen::Vector4d(287, 287.01, 287, 286.99)},
      // Omega1 = Omega3 up, Omega2 = Omega4 down: tau_psi > 0, yaw grows.
      {"yaw", Eigen::Vector4d(287.05, 286.95, 287.05, 286.95)},
  };
}

class OpenLoopTest : public MujocoTest,
                     public ::testing::WithParamInterface<std::tuple<int, int>> {};

TEST_P(OpenLoopTest, MatchesAnalyticPlant) {
  const int integrator = std::get<0>(GetParam());
  const OpenLoopCase c = OpenLoopCases()[std::get<1>(GetParam())];
  auto quad = QuadModel::Load(ModelPath("quadrotor.xml"));
  quad->SetMass(1.0);  // the thesis's open-loop checks (3.10) fly 1 kg at 287 rad/s
  quad->mutable_model()->opt.integrator = integrator;
  ASSERT_DOUBLE_EQ(quad->airframe().mass, 1.0);
  const State x0;
  const LockStepResult r = FlyLockStep(*quad, x0, c.omega, IdealCommand(c.omega), kSteps5s);
  SCOPED_TRACE(c.name);
  std::printf("[measured] open loop %s %s: max gap %.3g m %.3g rad\n",
              integrator == mjINT_RK4 ? "RK4" : "Euler", c.name, r.max_position_gap,
              r.max_angle_gap);
  if (integrator == mjINT_RK4) {
    EXPECT_LT(r.max_position_gap, kRk4PositionTol);
    EXPECT_LT(r.max_angle_gap, kRk4AngleTol);
    EXPECT_LT((r.mujoco.v_W - r.analytic.v_W).norm(), 1e-6);  // m/s, same argument
    EXPECT_LT((r.mujoco.w_B - r.analytic.w_B).norm(), 1e-6);  // rad/s
  } else {
    // Semi-implicit Euler: O(dt) gap. Bound: 1e-2 m, about twice the largest measured gap
    // (drift_x, 4.5e-3 m); convergence checked below.
    EXPECT_LT(r.max_position_gap, 1e-2);
    EXPECT_LT(r.max_angle_gap, 1e-3);
    if (r.max_position_gap > 1e-7) {
      auto fine = quad->Clone();
      fine->mutable_model()->opt.timestep = 5e-4;
      const LockStepResult rf = FlyLockStep(*fine, x0, c.omega, IdealCommand(c.omega), 2 * kSteps5s);
      const double gap = (r.mujoco.p_W - r.analytic.p_W).norm();
      const double gap_fine = (rf.mujoco.p_W - rf.analytic.p_W).norm();
      // first order: ratio 2 up to O(dt) corrections; 1.8..2.2 leaves 10 % for them.
      EXPECT_NEAR(gap / gap_fine, 2.0, 0.2) << gap << " vs " << gap_fine;
    }
  }
  // The physics of docs/physics.md itself (both plants could share a sign error otherwise).
  const State& s = r.mujoco;
  if (std::string(c.name) == "hover") {
    // 4 K_T 287^2 = 9.8323 N vs 9.81 N: a slow climb a = 0.0223 m/s^2 -> z(5 s) = 0.279 m.
    EXPECT_NEAR(s.p_W.z(), 0.5 * (4 * 2.9842e-5 * 287.0 * 287.0 - 9.81) * 25.0, 1e-3);
    EXPECT_LT(s.p_W.head<2>().norm(), 1e-9);
  } else if (std::string(c.name) == "drift_x") {
    EXPECT_GT(s.p_W.x(), 1.0);
    EXPECT_GT(s.euler.y(), 0.1);
    EXPECT_LT(std::abs(s.p_W.y()), 1e-3);
  } else if (std::string(c.name) == "drift_y") {
    EXPECT_GT(s.p_W.y(), 1.0);
    EXPECT_LT(s.euler.x(), -0.1);
    EXPECT_LT(std::abs(s.p_W.x()), 1e-3);
  } else {
    EXPECT_GT(s.euler.z(), 0.1);
    EXPECT_LT(s.p_W.head<2>().norm(), 1e-6);
  }
}

INSTANTIATE_TEST_SUITE_P(
    IntegratorsAndCases, OpenLoopTest,
    ::testing::Combine(::testing::Values(static_cast<int>(mjINT_EULER), static_cast<int>(mjINT_RK4)),
                       ::testing::Range(0, 4)),
    [](const ::testing::TestParamInfo<std::tuple<int, int>>& info) {
      return std::string(std::get<0>(info.param) == mjINT_RK4 ? "RK4_" : "Euler_") +
             OpenLoopCases()[std::get<1>(info.param)].name;
    });

// Unequal rotors (Omega_r = 4 * 20 = 80 rad/s) and a nonzero body rate exercise (3.26): the
// gyroscopic term changes P and Q by ~0.2 rad/s over the run.
//
// Tolerance. The yaw reaction of these rotors spins the body up to R = 42 rad/s, and with
// P, Q != 0 the angular velocity precesses. Here MuJoCo's RK4 is only second order: it
// integrates the quaternion once, from the step's start, with the RK4-weighted mean of the
// stages' body rates, which drops the commutator (Magnus) term ~ h^3/12 |w x w_dot| per step.
// Measured at h = 1e-3 / 5e-4: MuJoCo vs a 1e-5 reference 1.26e-5 / 3.14e-6 m (ratio 4), the
// analytic plant vs the same reference 6.6e-8 / 4.1e-9 m (ratio 16, fourth order); with
// Omega_r = 0 the same precession gives the same ratio 4, so it is the engine's integrator, not
// the gyroscopic term. So this test checks (a) second-order convergence of the gap (a modelling
// error would not shrink with h), (b) the Richardson extrapolation (4 e(h/2) - e(h)) / 3, which
// cancels the h^2 term, against the RK4 goal of 1e-6 m / 1e-6 rad, and (c) the attitude gap
// against the Magnus bound summed along the trajectory.
TEST_F(MujocoTest, GyroscopicTorqueMatchesAnalytic) {
  auto quad = QuadModel::Load(ModelPath("quadrotor.xml"));
  quad->SetMass(1.0);
  State x0;
  x0.p_W = Eigen::Vector3d(0, 0, 5);
  x0.w_B = Eigen::Vector3d(0.4, -0.3, 0.2);  // rad/s
  const Eigen::Vector4d omega(307, 267, 307, 267);
  const ActuatorCommand u = IdealCommand(omega);
  const double t_end = 2.0;  // s
  struct Gaps {
    LockStepResult r;
    Eigen::Vector3d e_p, e_v, e_w, e_att;  // MuJoCo minus analytic at t_end
  };
  auto run = [&](double h) {
    auto q = quad->Clone();
    q->mutable_model()->opt.timestep = h;
    Gaps g;
    g.r = FlyLockStep(*q, x0, omega, u, static_cast<int>(std::lround(t_end / h)));
    g.e_p = g.r.mujoco.p_W - g.r.analytic.p_W;
    g.e_v = g.r.mujoco.v_W - g.r.analytic.v_W;
    g.e_w = g.r.mujoco.w_B - g.r.analytic.w_B;
    g.e_att = testing_util::AttitudeError(g.r.analytic.euler, g.r.mujoco.euler);
    return g;
  };
  const Gaps g1 = run(1e-3), g2 = run(5e-4);
  // (a) second order: the ratio is 4 up to O(h) corrections; 3.6..4.4 leaves 10 % for them.
  EXPECT_NEAR(g1.e_p.norm() / g2.e_p.norm(), 4.0, 0.4) << g1.e_p.norm() << " " << g2.e_p.norm();
  EXPECT_NEAR(g1.e_att.norm() / g2.e_att.norm(), 4.0, 0.4);
  std::printf("[measured] gyro: gap h=1e-3 %.3g m %.3g rad, h=5e-4 %.3g m %.3g rad, "
              "extrapolated %.3g m %.3g rad\n",
              g1.e_p.norm(), g1.e_att.norm(), g2.e_p.norm(), g2.e_att.norm(),
              ((4.0 * g2.e_p - g1.e_p) / 3.0).norm(), ((4.0 * g2.e_att - g1.e_att) / 3.0).norm());
  // (b) the extrapolated MuJoCo trajectory meets the analytic plant.
  EXPECT_LT(((4.0 * g2.e_p - g1.e_p) / 3.0).norm(), kRk4PositionTol);
  EXPECT_LT(((4.0 * g2.e_att - g1.e_att) / 3.0).norm(), kRk4AngleTol);
  EXPECT_LT(((4.0 * g2.e_v - g1.e_v) / 3.0).norm(), 1e-6);  // m/s
  EXPECT_LT(((4.0 * g2.e_w - g1.e_w) / 3.0).norm(), 1e-6);  // rad/s
  // (c) Magnus bound at h = 1e-3: sum over steps of h^3/12 |w x w_dot| (errors cannot add up to
  // more than that; measured 7.5e-6 rad against a bound of ~1e-4).
  {
    const double h = 1e-3;
    AnalyticPlant plant(quad->airframe());
    PlantState x;
    x.body = x0;
    x.omega = omega;
    double bound = 0.0;
    for (int k = 0; k < static_cast<int>(std::lround(t_end / h)); ++k) {
      const Vector16d dx = plant.Derivative(k * h, x, u);
      const Eigen::Vector3d w_dot = dx.segment<3>(6);
      bound += h * h * h / 12.0 * x.body.w_B.cross(w_dot).norm();
      plant.StepRK4(k * h, h, u, &x);
    }
    EXPECT_LT(g1.r.max_angle_gap, bound);
  }
  // The test can fail: without the gyroscopic term the analytic plant ends far away.
  Airframe no_gyro = quad->airframe();
  no_gyro.j_r = 0.0;
  AnalyticPlant plant(no_gyro);
  PlantState x;
  x.body = x0;
  for (int k = 0; k < 2000; ++k) plant.StepRK4(k * 1e-3, 1e-3, u, &x);
  EXPECT_GT((x.body.w_B - g1.r.mujoco.w_B).norm(), 1e-2);
}

// The gyroscopic torque on the MuJoCo side alone: one step's angular acceleration against
// (3.26) by hand.
TEST_F(MujocoTest, GyroscopicTermByHand) {
  auto quad = QuadModel::Load(ModelPath("quadrotor.xml"));
  const mjModel* m = quad->model();
  DataPtr d(mj_makeData(m));
  State x0;
  x0.w_B = Eigen::Vector3d(0.5, -0.25, 0.0);
  const Eigen::Vector4d omega(300, 300, 340, 340);  // Omega_r = 300 - 300 + 340 - 340 = 0
  SetInitialState(*quad, x0, Eigen::Vector4d(310, 300, 310, 300), d.get());  // Omega_r = 20
  mj_forward(m, d.get());
  const double j_r = 2.8385e-5, omega_r = 20.0;
  // tau = +J_r Omega_r (Q, -P, 0) (docs/physics.md)
  EXPECT_NEAR(d->qfrc_passive[quad->qvel_adr() + 3], j_r * omega_r * x0.w_B.y(), 1e-15);
  EXPECT_NEAR(d->qfrc_passive[quad->qvel_adr() + 4], -j_r * omega_r * x0.w_B.x(), 1e-15);
  EXPECT_EQ(d->qfrc_passive[quad->qvel_adr() + 5], 0.0);
  (void)omega;
}

// Issue 20 item 8: the zero-speed floor of (3.42) in mjcb_act_dyn, as on the analytic plant
// (test_analytic_plant, BldcZeroSpeedFloor): GIVEN bldc mode, rotors at rest WHEN mj_forward at
// V = 0 and V = a0 / (2 d) THEN act_dot is exactly 0 (the ODE alone: -a0 and -a0/2); at
// V = 2 a0 / d it is +a0.
TEST_F(MujocoTest, BldcZeroSpeedFloor) {
  auto quad = QuadModel::Load(ModelPath("quadrotor.xml"));
  quad->SetMode(ActuationMode::kBldc);
  const mjModel* m = quad->model();
  DataPtr d(mj_makeData(m));
  const MotorParams& p = quad->airframe().motor;
  ASSERT_GT(p.a0, 0.0);
  State x0;
  x0.p_W.z() = 100.0;
  SetInitialState(*quad, x0, Eigen::Vector4d::Zero(), d.get());
  for (const double v : {0.0, p.a0 / (2.0 * p.d), 2.0 * p.a0 / p.d}) {
    ActuatorCommand u;
    u.u.setConstant(v);
    WriteCommand(*quad, u, d.get());
    mj_forward(m, d.get());
    const double expected = v > p.a0 / p.d ? p.OmegaDot(0.0, v) : 0.0;
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(d->act_dot[quad->act_adr()[i]], expected, 1e-12 * p.a0)
          << "V " << v << " rotor " << i + 1;
      if (expected == 0.0) EXPECT_EQ(d->act_dot[quad->act_adr()[i]], 0.0);
    }
  }
}

// Writes the ideal command of `omega` at every stage and records the order of the callbacks.
class IdealCommandHook : public ControlHook {
 public:
  IdealCommandHook(const QuadModel* q, const Eigen::Vector4d& omega) : q_(q), omega_(omega) {}
  void Control(const mjModel*, mjData* d) override {
    WriteCommand(*q_, IdealCommand(omega_), d);
    ++calls;
  }
  int calls = 0;

 private:
  const QuadModel* q_;
  Eigen::Vector4d omega_;
};

// Issue 20 item 1. MuJoCo 2.2.2 calls mjcb_passive before mjcb_control at every stage
// (mj_fwdVelocity, then the control callback ahead of mj_fwdActuation), so an ideal-mode term
// that reads ctrl there would see the command of the stage before. GIVEN ctrl holding an old
// command (Omega_r = 20 rad/s) and a closed loop that writes a new one (Omega_r = -40 rad/s)
// WHEN mj_forward THEN the gyroscopic torque is the new command's, +J_r Omega_r (Q, -P, 0), to
// round-off (1e-15 N m on a 3e-7 N m term), and the law ran once (no extra evaluation).
TEST_F(MujocoTest, IdealPassiveTermsUseTheCurrentStagesCommand) {
  auto quad = QuadModel::Load(ModelPath("quadrotor.xml"));
  const mjModel* m = quad->model();
  DataPtr d(mj_makeData(m));
  const Eigen::Vector4d now(300, 320, 300, 320);  // Omega_r = -40
  IdealCommandHook hook(quad.get(), now);
  RunContext ctx;
  ctx.quad = quad.get();
  ctx.hook = &hook;
  AttachContext(d.get(), &ctx);
  State x0;
  x0.w_B = Eigen::Vector3d(0.5, -0.25, 0.0);
  SetInitialState(*quad, x0, Eigen::Vector4d::Zero(), d.get());
  WriteCommand(*quad, IdealCommand(Eigen::Vector4d(310, 300, 310, 300)), d.get());  // the old
  hook.calls = 0;
  mj_forward(m, d.get());
  EXPECT_EQ(hook.calls, 1);
  const double j_r = quad->airframe().j_r;
  const double omega_r = quad->airframe().RelativeRotorSpeed(now);
  ASSERT_NEAR(omega_r, -40.0, 1e-12);
  EXPECT_NEAR(d->qfrc_passive[quad->qvel_adr() + 3], j_r * omega_r * x0.w_B.y(), 1e-15);
  EXPECT_NEAR(d->qfrc_passive[quad->qvel_adr() + 4], -j_r * omega_r * x0.w_B.x(), 1e-15);
  // a whole RK4 step evaluates the law once per stage, as before
  hook.calls = 0;
  mj_step(m, d.get());
  EXPECT_EQ(hook.calls, 4);
}

// --- The gyroscopic torque against MuJoCo's own multibody dynamics (issue 12).
//
// The reference is a model nobody here wrote the dynamics of: a free frame body carrying four
// child bodies on hinges about the body z axis, each an axisymmetric rotor (axial inertia J_r,
// in-plane J_r/2) at a rotor site of the plus layout. A propeller's reaction torque on the
// airframe is opposite to its spin, so rotor i, whose yaw reaction is sigma_i K_D Omega_i^2
// (sigma = +1 for rotors 1 and 3), spins at hinge velocity -sigma_i Omega_i about +z. MuJoCo's
// recursive Newton-Euler then produces the rotors' gyroscopic couple on the frame. Its part in
// the frame's angular acceleration is the difference between spinning rotors and rotors at rest
// in the same body state; quadsim's is the difference between J_r and J_r = 0 (the plugin,
// through mj_forward) and the same for the analytic plant's derivative.
//
// The frame's own inertia is the quadsim airframe's minus the rotors' share (in-plane J_r/2 and
// the parallel-axis m_r l^2), so the reference's composite inertia equals quadsim's and the
// differences must agree to round-off: the relative rotor speed enters both only through
// J_r Omega_r (w x e_z), no integration is involved, and a rotor whose centre is on its hinge
// axis does not move the COM when it spins. 1e-12 rad/s^2 against differences of ~0.3 rad/s^2:
// the accelerations themselves are ~1e2 rad/s^2 (the rotor torques), so round-off in a
// difference is ~1e2 * 1e-16 * a few steps of the mass-matrix solve ~ 1e-13 (measured 4e-16).
// With the sign of (3.26) the gap is 0.59 rad/s^2. Omega_r = +80 rad/s at w = (0.4, -0.3, 0.2)
// gives dw/dt = (-0.178, -0.237, 0) rad/s^2 in the reference.
std::string HingedRotorModel(const Airframe& a, double rotor_mass) {
  const double l = 0.5;
  const char* pos[4] = {"0.5 0 0", "0 -0.5 0", "-0.5 0 0", "0 0.5 0"};
  // composite about the COM (at the origin by symmetry): each rotor adds J_r/2 in-plane (J_r
  // axial) and m_r l^2 about the two axes it is off (x-axis rotors: y and z; y-axis rotors: x, z)
  const double ixx = a.inertia.x() - 4 * a.j_r / 2 - 2 * rotor_mass * l * l;
  const double iyy = a.inertia.y() - 4 * a.j_r / 2 - 2 * rotor_mass * l * l;
  const double izz = a.inertia.z() - 4 * a.j_r - 4 * rotor_mass * l * l;
  char frame[256], rotor[256];
  std::snprintf(frame, sizeof(frame),
                "<inertial pos=\"0 0 0\" mass=\"%.17g\" diaginertia=\"%.17g %.17g %.17g\"/>",
                a.mass - 4 * rotor_mass, ixx, iyy, izz);
  std::snprintf(rotor, sizeof(rotor),
                "<inertial pos=\"0 0 0\" mass=\"%.17g\" diaginertia=\"%.17g %.17g %.17g\"/>",
                rotor_mass, a.j_r / 2, a.j_r / 2, a.j_r);
  std::string xml =
      "<mujoco><compiler angle=\"radian\" inertiafromgeom=\"false\"/>"
      "<option gravity=\"0 0 0\"/><worldbody><body name=\"frame\"><freejoint/>";
  xml += frame;
  for (int i = 0; i < 4; ++i) {
    xml += std::string("<body pos=\"") + pos[i] + "\"><joint name=\"spin" + std::to_string(i + 1) +
           "\" type=\"hinge\" axis=\"0 0 1\"/>" + rotor + "</body>";
  }
  return xml + "</body></worldbody></mujoco>";
}

// The frame's angular acceleration [rad/s^2] caused by the spinning rotors in the reference.
Eigen::Vector3d HingedRotorGyroAccel(const Airframe& a, const Eigen::Vector3d& w_B,
                                     const Eigen::Vector4d& omega) {
  const std::string xml = HingedRotorModel(a, 1e-5);
  std::unique_ptr<mjVFS, void (*)(mjVFS*)> vfs(new mjVFS, [](mjVFS* v) {
    mj_deleteVFS(v);
    delete v;
  });
  mj_defaultVFS(vfs.get());
  EXPECT_EQ(mj_makeEmptyFileVFS(vfs.get(), "hinged.xml", static_cast<int>(xml.size())), 0);
  std::memcpy(vfs->filedata[vfs->nfile - 1], xml.data(), xml.size());
  char err[1000] = "";
  mjModel* m = mj_loadXML("hinged.xml", vfs.get(), err, sizeof(err));
  EXPECT_NE(m, nullptr) << err;
  if (m == nullptr) return Eigen::Vector3d::Constant(NAN);
  EXPECT_EQ(m->nv, 10);
  mjData* d = mj_makeData(m);
  auto accel = [&](double spin_scale) {
    mj_resetData(m, d);
    for (int k = 0; k < 3; ++k) d->qvel[3 + k] = w_B[k];  // free joint: body-frame rates
    const double sigma[4] = {1, -1, 1, -1};
    for (int i = 0; i < 4; ++i) d->qvel[6 + i] = -sigma[i] * omega[i] * spin_scale;
    mj_forward(m, d);
    return Eigen::Vector3d(d->qacc[3], d->qacc[4], d->qacc[5]);
  };
  const Eigen::Vector3d dw = accel(1.0) - accel(0.0);
  mj_deleteData(d);
  mj_deleteModel(m);
  return dw;
}

TEST_F(MujocoTest, GyroscopicTorqueMatchesHingedRotors) {
  constexpr double kTol = 1e-12;  // rad/s^2, see the comment above HingedRotorModel
  const std::string xml = testing_util::ShippedXmlWithoutScene("quadrotor.xml");
  auto quad = QuadModel::LoadString(xml, "quadrotor.xml");
  auto no_gyro = QuadModel::LoadString(
      std::regex_replace(xml, std::regex("\"quadsim_j_r\" data=\"[^\"]*\""),
                         "\"quadsim_j_r\" data=\"0\""),
      "quadrotor.xml (J_r = 0)");
  ASSERT_GT(quad->airframe().j_r, 0.0);
  ASSERT_EQ(no_gyro->airframe().j_r, 0.0);
  const Eigen::Vector3d w_B(0.4, -0.3, 0.2);  // rad/s
  // both signs of the relative rotor speed: Omega_r = +80 and -80 rad/s
  for (const Eigen::Vector4d& omega :
       {Eigen::Vector4d(307, 267, 307, 267), Eigen::Vector4d(267, 307, 267, 307)}) {
    const double omega_r = omega[0] - omega[1] + omega[2] - omega[3];
    const Eigen::Vector3d ref = HingedRotorGyroAccel(quad->airframe(), w_B, omega);
    // quadsim's MuJoCo plant
    auto plugin_accel = [&](const QuadModel& q) {
      DataPtr d(mj_makeData(q.model()));
      State x0;
      x0.p_W = Eigen::Vector3d(0, 0, 5);
      x0.w_B = w_B;
      SetInitialState(q, x0, omega, d.get());
      mj_forward(q.model(), d.get());
      return Eigen::Vector3d(d->qacc[q.qvel_adr() + 3], d->qacc[q.qvel_adr() + 4],
                             d->qacc[q.qvel_adr() + 5]);
    };
    const Eigen::Vector3d plugin = plugin_accel(*quad) - plugin_accel(*no_gyro);
    // the analytic plant
    auto analytic_accel = [&](const Airframe& a) {
      AnalyticPlant plant(a);
      PlantState x;
      x.body.p_W = Eigen::Vector3d(0, 0, 5);
      x.body.w_B = w_B;
      x.omega = omega;
      const Vector16d dx = plant.Derivative(0.0, x, IdealCommand(omega));
      return Eigen::Vector3d(dx.segment<3>(6));
    };
    const Eigen::Vector3d analytic =
        analytic_accel(quad->airframe()) - analytic_accel(no_gyro->airframe());
    std::printf("[measured] Omega_r %+.0f rad/s: MuJoCo hinged rotors dw/dt = (%.4f, %.4f, %.2g), "
                "plugin (%.4f, %.4f, %.2g), analytic plant (%.4f, %.4f, %.2g) rad/s^2\n",
                omega_r, ref.x(), ref.y(), ref.z(), plugin.x(), plugin.y(), plugin.z(),
                analytic.x(), analytic.y(), analytic.z());
    // the closed form J_r Omega_r (Q, -P, 0) / I, and that the reference is not trivially zero
    const Airframe& a = quad->airframe();
    const Eigen::Vector3d closed(a.j_r * omega_r * w_B.y() / a.inertia.x(),
                                 -a.j_r * omega_r * w_B.x() / a.inertia.y(), 0.0);
    EXPECT_GT(ref.norm(), 0.2);
    EXPECT_LT((ref - closed).norm(), kTol) << ref.transpose() << " vs " << closed.transpose();
    EXPECT_LT((plugin - ref).norm(), kTol) << plugin.transpose() << " vs " << ref.transpose();
    EXPECT_LT((analytic - ref).norm(), kTol) << analytic.transpose() << " vs " << ref.transpose();
  }
}

// A fast gust (2 rad/s) checks that the wind sees each RK4 stage's time; the thesis gust too.
TEST_F(MujocoTest, GustMatchesAnalytic) {
  auto quad = QuadModel::Load(ModelPath("quadrotor.xml"));
  for (double w : {2.0, 0.1}) {
    WindConfig cfg;
    cfg.type = "gust";
    cfg.amplitude = Eigen::Vector3d(2, 3, 5);  // m/s^2, the thesis's largest wind
    cfg.omega = w;
    cfg.phase = Eigen::Vector3d(0.3, -1.0, 0.0);
    std::string err;
    auto wind = cfg.Make(&err);
    ASSERT_TRUE(wind) << err;
    State x0;
    x0.p_W = Eigen::Vector3d(0, 0, 2);
    const Eigen::Vector4d omega = Eigen::Vector4d::Constant(quad->airframe().HoverSpeed());
    const LockStepResult r = FlyLockStep(*quad, x0, omega, IdealCommand(omega), kSteps5s, wind.get());
    SCOPED_TRACE(w);
    std::printf("[measured] gust %g rad/s: max gap %.3g m %.3g rad\n", w, r.max_position_gap,
                r.max_angle_gap);
    EXPECT_LT(r.max_position_gap, kRk4PositionTol);
    EXPECT_LT(r.max_angle_gap, kRk4AngleTol);
    // ... and the wind did something (hover thrust cancels gravity exactly).
    EXPECT_GT((r.mujoco.p_W - x0.p_W).norm(), 0.5);
  }
}

// The other shipped wind models through both plants: steps (a jump inside an RK4 step: both
// plants evaluate the wind at the same stage times, so they agree although neither is fourth
// order across the jump), seeded Dryden-like turbulence and a CSV time series. Same RK4 goal.
TEST_F(MujocoTest, WindModelsMatchAnalytic) {
  auto quad = QuadModel::Load(ModelPath("quadrotor_payload.xml"));
  const std::string csv = ::testing::TempDir() + "quadsim_wind_test.csv";
  {
    std::ofstream out(csv);
    out << "t,dx,dy,dz\n0,0,0,0\n0.5,1.0,-0.5,0.2\n1.2,-0.4,0.8,-0.3\n2.0,0,0,0\n";
  }
  std::vector<WindConfig> configs(3);
  configs[0].type = "steps";
  configs[0].step_times = {0.2505, 1.0};  // 0.2505 s: inside a step, between RK4 stages
  configs[0].step_values = {Eigen::Vector3d(1.0, -0.5, 0.3), Eigen::Vector3d(-0.5, 1.0, -0.2)};
  configs[1].type = "gauss_markov";
  configs[1].amplitude = Eigen::Vector3d(0.2, 0.1, 0.0);
  configs[1].sigma = Eigen::Vector3d(1.0, 1.0, 0.5);
  configs[1].tau = 0.3;
  configs[1].duration = 3.0;
  configs[1].seed = 7;
  configs[2].type = "csv";
  configs[2].csv_path = csv;
  for (const WindConfig& cfg : configs) {
    SCOPED_TRACE(cfg.type);
    std::string err;
    auto wind = cfg.Make(&err);
    ASSERT_TRUE(wind) << err;
    State x0;
    x0.p_W = Eigen::Vector3d(0, 0, 2);
    const Eigen::Vector4d omega = Eigen::Vector4d::Constant(quad->airframe().HoverSpeed());
    const LockStepResult r = FlyLockStep(*quad, x0, omega, IdealCommand(omega), 2500, wind.get());
    std::printf("[measured] wind %s: max gap %.3g m %.3g rad\n", cfg.type.c_str(),
                r.max_position_gap, r.max_angle_gap);
    EXPECT_LT(r.max_position_gap, kRk4PositionTol);
    EXPECT_LT(r.max_angle_gap, kRk4AngleTol);
    EXPECT_GT((r.mujoco.p_W - x0.p_W).norm(), 0.1);  // the wind moved it
  }
  std::remove(csv.c_str());
}

// A constant wind pushes exactly m*D: hover thrust, D = (1, -2, 0.5) -> p = 1/2 D t^2.
TEST_F(MujocoTest, ConstantWindIsAnAcceleration) {
  auto quad = QuadModel::Load(ModelPath("quadrotor_payload.xml"));  // COM below the origin
  WindConfig cfg;
  cfg.type = "constant";
  cfg.amplitude = Eigen::Vector3d(1, -2, 0.5);
  std::string err;
  auto wind = cfg.Make(&err);
  ASSERT_TRUE(wind) << err;
  const Eigen::Vector4d omega = Eigen::Vector4d::Constant(quad->airframe().HoverSpeed());
  const LockStepResult r = FlyLockStep(*quad, State(), omega, IdealCommand(omega), 2000, wind.get());
  // applied at the COM: no torque, so no rotation and an exact parabola (RK4 is exact for it)
  EXPECT_LT(r.mujoco.euler.norm(), 1e-12);
  EXPECT_LT((r.mujoco.p_W - 0.5 * cfg.amplitude * 4.0).norm(), 1e-9);
}

// --- BLDC mode

// Fine RK4 reference of the scalar ODE (3.42), h = 1e-5 s: local error ~ (lambda h)^5 / 120 *
// |Omega - Omega_ss| with lambda <= 15 1/s, i.e. < 1e-20 rad/s per step: the exact solution for
// our purposes.
double MotorReference(const MotorParams& p, double omega0, double v, double t_end) {
  const double h = 1e-5;
  double w = omega0;
  const int n = static_cast<int>(std::lround(t_end / h));
  for (int k = 0; k < n; ++k) {
    const double k1 = p.OmegaDot(w, v), k2 = p.OmegaDot(w + 0.5 * h * k1, v);
    const double k3 = p.OmegaDot(w + 0.5 * h * k2, v), k4 = p.OmegaDot(w + h * k3, v);
    w += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return w;
}

// What MuJoCo's Euler integrator does to an activation: explicit (forward) Euler,
// act += h * act_dot(act) -- only qvel/qpos are semi-implicit. Same h as the model.
double MotorEulerRecurrence(const MotorParams& p, double omega0, double v, double h, int n) {
  double w = omega0;
  for (int k = 0; k < n; ++k) w += h * p.OmegaDot(w, v);
  return w;
}

class BldcTest : public MujocoTest, public ::testing::WithParamInterface<int> {};

TEST_P(BldcTest, VoltageStepFollowsMotorOde) {
  const int integrator = GetParam();
  auto quad = QuadModel::Load(ModelPath("quadrotor.xml"));
  quad->SetMode(ActuationMode::kBldc);
  quad->mutable_model()->opt.integrator = integrator;
  const mjModel* m = quad->model();
  const MotorParams motor = quad->airframe().motor;
  const double h = m->opt.timestep;
  DataPtr d(mj_makeData(m));
  State x0;
  x0.p_W.z() = 100.0;
  const double w0 = 200.0;  // rad/s
  SetInitialState(*quad, x0, Eigen::Vector4d::Constant(w0), d.get());
  const double w_ss = 351.1;  // rad/s, hover at 1.5 kg
  const double v_step = motor.SteadyVoltage(w_ss);
  ActuatorCommand u;
  u.u.setConstant(v_step);
  WriteCommand(*quad, u, d.get());
  // Euler's global error bound for this ODE. f(w) = OmegaDot(w, v) has df/dw = -(a1 + 2 a2 w)
  // < 0 (contracting), so e_{n+1} <= e_n + h^2/2 max|w''| and |e(t)| <= t h/2 max|w''|, with
  // w'' = f_w f: |w''| <= (a1 + 2 a2 w_ss) |f(w0)| since w rises monotonically from w0 to w_ss.
  // At h = 1e-3 that is 14.1 rad/s^2 * t (0.71 rad/s at 50 ms; measured 0.32).
  const double w2_max = (motor.a1 + 2 * motor.a2 * w_ss) * std::abs(motor.OmegaDot(w0, v_step));
  int steps = 0;
  for (double t_check : {0.05, 0.2}) {
    while (d->time < t_check - 1e-9) {
      mj_step(m, d.get());
      ++steps;
    }
    SCOPED_TRACE(t_check);
    const double ref = MotorReference(motor, w0, v_step, t_check);
    const Eigen::Vector4d w = ReadRotorSpeeds(*quad, d.get());
    for (int i = 0; i < 4; ++i) {
      if (integrator == mjINT_RK4) {
        // RK4 at h = 1e-3: local error (lambda h)^5/120 |w - w_ss| < 1e-11 rad/s; measured
        // gap ~1e-10, so 1e-6 rad/s leaves room only for round-off, not for a model error.
        EXPECT_NEAR(w[i], ref, 1e-6);
      } else {
        // The matching reference: the same explicit-Euler recurrence, equal up to round-off
        // (n = 200 steps of ~1e-13 rad/s each).
        EXPECT_NEAR(w[i], MotorEulerRecurrence(motor, w0, v_step, h, steps), 1e-9);
        // ... and the true ODE solution within the step-size bound above.
        EXPECT_LE(std::abs(w[i] - ref), t_check * 0.5 * h * w2_max);
      }
    }
  }
  // Steady state: 1.5 s = 22 time constants after the step (|e| ~ 151 e^-22 = 4e-8 rad/s);
  // Euler's fixed point is the ODE's own (f(w_ss) = 0), so both integrators reach w_ss.
  while (d->time < 1.5 - 1e-9) mj_step(m, d.get());
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(ReadRotorSpeeds(*quad, d.get())[i], w_ss, 1e-6);
}

// Saturation: V above V_max acts as V_max, whose steady speed is Omega_max; the state never
// leaves [0, Omega_max]. Zero voltage spins down to 0 and stays (projection at the bound).
// The body is held at rest after every step: the motor ODE does not depend on it, and free, it
// would spin up to ~600 rad/s of yaw (K_D (2 Omega_max^2) / I_zz = 1400 rad/s^2), where MuJoCo's
// semi-implicit Euler of the w x I w coupling (|(I_xx - I_zz)/I_xx R| h = 0.5 per step) is
// unstable and MuJoCo resets the data -- a property of the integrator, not of the motors.
TEST_P(BldcTest, SpeedStaysInRange) {
  auto quad = QuadModel::Load(ModelPath("quadrotor.xml"));
  quad->SetMode(ActuationMode::kBldc);
  quad->mutable_model()->opt.integrator = GetParam();
  const mjModel* m = quad->model();
  const double omega_max = quad->airframe().omega_max;
  EXPECT_NEAR(quad->airframe().VMax(), 96.6, 0.05);  // docs/physics.md
  DataPtr d(mj_makeData(m));
  State x0;
  x0.p_W.z() = 100.0;
  SetInitialState(*quad, x0, Eigen::Vector4d(0, 100, omega_max - 50, omega_max), d.get());
  const std::vector<mjtNum> qpos0(d->qpos, d->qpos + m->nq);
  ActuatorCommand u;
  u.u << 500.0, 0.0, 96.6, -3.0;  // V: over the limit, zero, ~V_max, negative (acts as 0)
  WriteCommand(*quad, u, d.get());
  double max_seen = 0.0, min_seen = 1e9;
  for (int k = 0; k < 2000; ++k) {
    mj_step(m, d.get());
    std::copy(qpos0.begin(), qpos0.end(), d->qpos);
    mju_zero(d->qvel, m->nv);
    const Eigen::Vector4d w = ReadRotorSpeeds(*quad, d.get());
    max_seen = std::max(max_seen, w.maxCoeff());
    min_seen = std::min(min_seen, w.minCoeff());
  }
  const Eigen::Vector4d w = ReadRotorSpeeds(*quad, d.get());
  EXPECT_LE(max_seen, omega_max + 1e-9);
  EXPECT_GE(min_seen, 0.0);
  // The steady speed at V_max is Omega_max, approached with time constant
  // 1/(a1 + 2 a2 Omega_max) = 27 ms: after 2 s (74 time constants) it is there to round-off.
  EXPECT_NEAR(w[0], omega_max, 1e-6);
  // 96.6 V is just below V_max: the positive root of a2 w^2 + a1 w + a0 = d V.
  const MotorParams& p = quad->airframe().motor;
  const double w_96 =
      (-p.a1 + std::sqrt(p.a1 * p.a1 - 4 * p.a2 * (p.a0 - p.d * 96.6))) / (2 * p.a2);
  EXPECT_NEAR(w[2], w_96, 1e-6);
  EXPECT_LT(w_96, omega_max);
  EXPECT_EQ(w[1], 0.0);
  EXPECT_EQ(w[3], 0.0);
  ExpectNoDataWarnings(d.get());
}

// The whole bldc plant (motor states + rigid body) against the analytic plant in bldc mode: a
// spin-up from 340 rad/s through the motor lag to unequal steady speeds that roll, pitch and yaw
// the vehicle gently (attitude < 0.6 rad, rates < 0.5 rad/s over 3 s, so MuJoCo's RK4 rotation
// error, ~h^2 |w x w_dot| (see GyroscopicTorqueMatchesAnalytic), stays far below 1e-6).
TEST_P(BldcTest, FlightMatchesAnalyticPlant) {
  auto quad = QuadModel::Load(ModelPath("quadrotor.xml"));
  quad->SetMode(ActuationMode::kBldc);
  quad->mutable_model()->opt.integrator = GetParam();
  const MotorParams& motor = quad->airframe().motor;
  State x0;
  x0.p_W.z() = 2.0;
  x0.w_B = Eigen::Vector3d(0.05, 0.0, -0.05);
  const Eigen::Vector4d target(351.12, 350.98, 351.08, 351.02);  // rad/s
  ActuatorCommand u;
  for (int i = 0; i < 4; ++i) u.u[i] = motor.SteadyVoltage(target[i]);
  const Eigen::Vector4d omega0 = Eigen::Vector4d::Constant(340.0);
  const int steps = 3000;
  const LockStepResult r = FlyLockStep(*quad, x0, omega0, u, steps);
  std::printf("[measured] bldc flight %s: max gap %.3g m %.3g rad, rotor %.3g rad/s\n",
              GetParam() == mjINT_RK4 ? "RK4" : "Euler", r.max_position_gap, r.max_angle_gap,
              (r.omega_mujoco - r.omega_analytic).norm());
  // 3 s = 44 motor time constants: the rotors sit at their steady speeds.
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.omega_mujoco[i], target[i], 1e-6);
  EXPECT_GT(r.mujoco.euler.head<2>().cwiseAbs().maxCoeff(), 0.05);  // it did roll/pitch
  if (GetParam() == mjINT_RK4) {
    EXPECT_LT(r.max_position_gap, kRk4PositionTol);
    EXPECT_LT(r.max_angle_gap, kRk4AngleTol);
    EXPECT_LT((r.omega_mujoco - r.omega_analytic).norm(), 1e-6);  // rad/s
  } else {
    // Euler (explicit on the motor states, semi-implicit on the body) against RK4: first order,
    // so halving h halves the final gap (ratio 2 up to O(h): 1.8..2.2).
    auto fine = quad->Clone();
    fine->mutable_model()->opt.timestep = 0.5 * quad->model()->opt.timestep;
    const LockStepResult rf = FlyLockStep(*fine, x0, omega0, u, 2 * steps);
    const double gap = (r.mujoco.p_W - r.analytic.p_W).norm();
    const double gap_fine = (rf.mujoco.p_W - rf.analytic.p_W).norm();
    EXPECT_NEAR(gap / gap_fine, 2.0, 0.2) << gap << " vs " << gap_fine;
  }
  // The test can fail on the motor model: without the lag (ideal mode at the target speeds)
  // the analytic plant ends elsewhere.
  Airframe ideal = quad->airframe();
  ideal.mode = ActuationMode::kIdeal;
  AnalyticPlant plant(ideal);
  PlantState x;
  x.body = x0;
  const ActuatorCommand s = IdealCommand(target);
  for (int k = 0; k < steps; ++k) plant.StepRK4(k * 1e-3, 1e-3, s, &x);
  EXPECT_GT((x.body.p_W - r.mujoco.p_W).norm(), 1e-2);
}

INSTANTIATE_TEST_SUITE_P(Integrators, BldcTest,
                         ::testing::Values(static_cast<int>(mjINT_EULER),
                                           static_cast<int>(mjINT_RK4)),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(info.param == mjINT_RK4 ? "RK4" : "Euler");
                         });

// --- The rotor actuator against a native MuJoCo motor with the same gear.

// Two identical bodies, same pose, no contacts: "quadrotor" with quadsim rotors (J_r = 0 so the
// plugin adds only the actuator forces), "twin" with <motor> actuators fed ctrl = K_T * s_i.
std::string TwinModel() {
  std::string sites, rotors, motors;
  const char* pos[4] = {"0.5 0 0", "0 -0.5 0", "-0.5 0 0", "0 0.5 0"};
  // The plugin rewrites each rotor gear's yaw entry to +-K_D/K_T computed in double precision;
  // the twin's motors get the same double, printed with 17 significant digits (exact round trip),
  // so that both transmissions are bit-identical. (A 10-digit literal differs by 6e-11 relative,
  // which shows as 1e-10 rad of yaw after 2 s.)
  const Airframe thesis = Airframe::Thesis();
  char ratio[64];
  std::snprintf(ratio, sizeof(ratio), "%.17g", thesis.k_d / thesis.k_t);
  const std::string yaw[4] = {ratio, std::string("-") + ratio, ratio, std::string("-") + ratio};
  std::string quad_sites, twin_sites;
  for (int i = 0; i < 4; ++i) {
    const std::string n = std::to_string(i + 1);
    quad_sites += "<site name=\"rotor" + n + "\" pos=\"" + pos[i] + "\"/>";
    twin_sites += "<site name=\"twin" + n + "\" pos=\"" + pos[i] + "\"/>";
    rotors += "<general name=\"rotor" + n + "\" site=\"rotor" + n + "\" gear=\"0 0 1 0 0 " + yaw[i] +
              "\" dyntype=\"user\" gaintype=\"user\" biastype=\"user\"/>";
    motors += "<motor name=\"twin" + n + "\" site=\"twin" + n + "\" gear=\"0 0 1 0 0 " + yaw[i] +
              "\"/>";
  }
  const std::string body_inertial =
      "<inertial pos=\"0 0 0\" mass=\"1.5\" diaginertia=\"3.8278e-3 3.8278e-3 7.1345e-4\"/>";
  return "<mujoco><option timestep=\"0.001\"/><size nuserdata=\"1\"/>"
         "<custom><numeric name=\"quadsim_j_r\" data=\"0\"/></custom><worldbody>"
         "<body name=\"quadrotor\" pos=\"0 0 1\"><freejoint/>" + body_inertial + quad_sites +
         "</body><body name=\"twin\" pos=\"0 0 1\"><freejoint/>" + body_inertial + twin_sites +
         "</body></worldbody><actuator>" + motors + rotors + "</actuator></mujoco>";
}

// Sets the twin's motor forces from the quadrotor's rotor state at every integrator stage.
class TwinHook : public ControlHook {
 public:
  explicit TwinHook(const QuadModel* q) : q_(q) {}
  void Control(const mjModel*, mjData* d) override {
    const Eigen::Vector4d w = ReadRotorSpeeds(*q_, d);
    const double k_t = q_->airframe().k_t;
    for (int i = 0; i < 4; ++i) {
      // the twin's motors are actuators 0..3; evaluated in the plugin's order, (K_T*w)*w and
      // K_T*s, so that the forces are the same doubles
      d->ctrl[i] = q_->airframe().mode == ActuationMode::kBldc
                       ? k_t * w[i] * w[i]
                       : k_t * d->ctrl[q_->actuator_ids()[i]];
    }
  }

 private:
  const QuadModel* q_;
};

class NativeMotorTest : public MujocoTest,
                        public ::testing::WithParamInterface<std::tuple<int, bool>> {};

TEST_P(NativeMotorTest, RotorEqualsMotor) {
  auto quad = QuadModel::LoadString(TwinModel(), "twin model");
  quad->mutable_model()->opt.integrator = std::get<0>(GetParam());
  const bool bldc = std::get<1>(GetParam());
  if (bldc) quad->SetMode(ActuationMode::kBldc);
  const mjModel* m = quad->model();
  ASSERT_EQ(m->nu, 8);
  DataPtr d(mj_makeData(m));
  TwinHook hook(quad.get());
  RunContext ctx;
  ctx.quad = quad.get();
  ctx.hook = &hook;
  AttachContext(d.get(), &ctx);
  State x0;
  x0.p_W = Eigen::Vector3d(0, 0, 1);
  SetInitialState(*quad, x0, Eigen::Vector4d(350, 352, 349, 351), d.get());
  if (!bldc) {
    const ActuatorCommand u = IdealCommand(Eigen::Vector4d(355, 350, 345, 352));
    WriteCommand(*quad, u, d.get());
  } else {
    const MotorParams& p = quad->airframe().motor;
    ActuatorCommand u;
    u.u << p.SteadyVoltage(360), p.SteadyVoltage(340), p.SteadyVoltage(350), p.SteadyVoltage(355);
    WriteCommand(*quad, u, d.get());
  }
  const int q_adr = quad->qpos_adr();
  const int t_adr = m->jnt_qposadr[m->body_jntadr[mj_name2id(m, mjOBJ_BODY, "twin")]];
  for (int k = 0; k < 2000; ++k) mj_step(m, d.get());
  // Identical arithmetic on identical bodies (same gear doubles, same force doubles, and each
  // free body's block of M and of the RK4/Euler update is computed the same way): bit-equal.
  // The run moves the bodies by metres and radians, so any modelling difference would show.
  double moved = 0.0;
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(d->qpos[q_adr + j], d->qpos[t_adr + j]) << "qpos " << j;
    moved += std::abs(d->qpos[q_adr + j] - m->qpos0[q_adr + j]);
  }
  EXPECT_GT(moved, 0.1);
  ExpectNoDataWarnings(d.get());
}

INSTANTIATE_TEST_SUITE_P(
    IntegratorsAndModes, NativeMotorTest,
    ::testing::Combine(::testing::Values(static_cast<int>(mjINT_EULER), static_cast<int>(mjINT_RK4)),
                       ::testing::Bool()),
    [](const ::testing::TestParamInfo<std::tuple<int, bool>>& info) {
      return std::string(std::get<0>(info.param) == mjINT_RK4 ? "RK4_" : "Euler_") +
             (std::get<1>(info.param) ? "bldc" : "ideal");
    });

// --- The control callback and the context.

class CountingHook : public ControlHook {
 public:
  void Control(const mjModel*, mjData* d) override { times.push_back(d->time); }
  std::vector<double> times;
};

TEST_F(MujocoTest, ControlHookRunsAtEveryRk4Stage) {
  auto quad = QuadModel::Load(ModelPath("quadrotor.xml"));
  const mjModel* m = quad->model();
  DataPtr d(mj_makeData(m));
  CountingHook hook;
  RunContext ctx;
  ctx.quad = quad.get();
  ctx.hook = &hook;
  AttachContext(d.get(), &ctx);
  EXPECT_EQ(GetContext(d.get()), &ctx);
  mj_step(m, d.get());
  // RK4 stages at t, t + h/2, t + h/2, t + h.
  ASSERT_EQ(hook.times.size(), 4u);
  EXPECT_DOUBLE_EQ(hook.times[0], 0.0);
  EXPECT_DOUBLE_EQ(hook.times[1], 0.0005);
  EXPECT_DOUBLE_EQ(hook.times[2], 0.0005);
  EXPECT_DOUBLE_EQ(hook.times[3], 0.001);
  // Without a context nothing is called and nothing breaks.
  AttachContext(d.get(), nullptr);
  mj_step(m, d.get());
  EXPECT_EQ(hook.times.size(), 4u);
}

// ReadState and SetInitialState are inverse, including the COM offset of a payload.
TEST_F(MujocoTest, StateRoundTripWithComOffset) {
  auto quad = QuadModel::Load(ModelPath("quadrotor_payload.xml"));
  DataPtr d(mj_makeData(quad->model()));
  State x;
  x.p_W = Eigen::Vector3d(1, -2, 3);
  x.v_W = Eigen::Vector3d(0.1, 0.2, -0.3);
  x.w_B = Eigen::Vector3d(0.4, -0.5, 0.6);
  x.euler = Eigen::Vector3d(0.3, -0.2, 2.5);
  SetInitialState(*quad, x, Eigen::Vector4d::Zero(), d.get());
  const State y = ReadState(*quad, d.get());
  EXPECT_LT((y.p_W - x.p_W).norm(), 1e-14);
  EXPECT_LT((y.v_W - x.v_W).norm(), 1e-14);
  EXPECT_LT((y.w_B - x.w_B).norm(), 1e-14);
  EXPECT_LT((y.euler - x.euler).norm(), 1e-14);
  // p_W is MuJoCo's own subtree COM, v_W its COM velocity.
  mj_forward(quad->model(), d.get());
  const int b = quad->body_id();
  EXPECT_LT((Eigen::Vector3d(d->subtree_com + 3 * b) - x.p_W).norm(), 1e-14);
}

}  // namespace
}  // namespace quadsim
