// Guards for the MuJoCo plant (issue 15), written from the behaviour:
//   - the BLDC voltage limit: a 500 V command spins a rotor from rest exactly as V_max does
//     (3.42), about 132 rad/s after 5 ms, never towards the 500 V speed;
//   - the X layout's arm signs: with one rotor commanded, the angular acceleration MuJoCo
//     computes from the rotor's site force is I^-1 (r x F) of that rotor, with r the documented
//     X position (45 degrees between the body axes, rotor 1 front right).
// Tolerances are stated and justified next to each assertion.
#include <cmath>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "tests/plugin/test_plugin_common.h"

namespace quadsim {
namespace {

using testing_util::DataPtr;
using testing_util::ModelPath;
using testing_util::MujocoTest;

double MotorOde(const MotorParams& p, double w0, double v, double t_end) {
  const double h = 1e-6;  // RK4; local error (lambda h)^5 |w| ~ 1e-25 rad/s: exact here
  double w = w0;
  for (long k = 0; k < std::lround(t_end / h); ++k) {
    const double k1 = p.OmegaDot(w, v), k2 = p.OmegaDot(w + 0.5 * h * k1, v);
    const double k3 = p.OmegaDot(w + 0.5 * h * k2, v), k4 = p.OmegaDot(w + h * k3, v);
    w += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return w;
}

TEST_F(MujocoTest, GuardFiveHundredVoltsSpinNoFasterThanVMax) {
  auto quad = QuadModel::Load(ModelPath("quadrotor.xml"));
  quad->SetMode(ActuationMode::kBldc);
  quad->mutable_model()->opt.integrator = mjINT_RK4;
  const mjModel* m = quad->model();
  const MotorParams motor = quad->airframe().motor;
  const double v_max = quad->airframe().VMax();
  DataPtr d(mj_makeData(m));
  State x0;
  x0.p_W.z() = 100.0;
  SetInitialState(*quad, x0, Eigen::Vector4d::Zero(), d.get());
  ActuatorCommand u;
  u.u << 500.0, 500.0, 500.0, 500.0;  // V, five times the supply
  WriteCommand(*quad, u, d.get());
  while (d->time < 5e-3 - 1e-9) mj_step(m, d.get());
  const double want = MotorOde(motor, 0.0, v_max, d->time);
  const double at_500 = MotorOde(motor, 0.0, 500.0, d->time);
  EXPECT_NEAR(want, 132.0, 1.0);     // (3.42) at V_max = 96.6 V from rest, 5 ms
  EXPECT_GT(at_500 - want, 400.0);   // what an unclamped 500 V would give: ~680 rad/s
  const Eigen::Vector4d w = ReadRotorSpeeds(*quad, d.get());
  // RK4 at h = 1 ms on this ODE: global error ~ (lambda h)^4 t |w'| < 1e-6 rad/s (see
  // test_plugin's VoltageStepFollowsMotorOde, whose measured gap is 1e-10).
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(w[i], want, 1e-4) << i;
  ExpectNoDataWarnings(d.get());
}

TEST_F(MujocoTest, GuardXLayoutArmSignsFromMujocoAccelerations) {
  auto quad = QuadModel::Load(ModelPath("quadrotor_x.xml"));
  quad->SetMode(ActuationMode::kIdeal);
  const mjModel* m = quad->model();
  const Airframe& af = quad->airframe();
  const double c = af.arm_length / std::sqrt(2.0);
  // rotor 1 front right, then clockwise seen from above (models/quadrotor_x.xml, ThesisX)
  const Eigen::Vector3d where[4] = {{c, -c, 0}, {-c, -c, 0}, {-c, c, 0}, {c, c, 0}};
  const double s = 4e4;  // rad^2/s^2 on one rotor, 1.2 N
  for (int i = 0; i < 4; ++i) {
    SCOPED_TRACE(i);
    EXPECT_LT((af.rotors[i].p_B - where[i]).norm(), 1e-9);  // the MJCF's 10 digits
    DataPtr d(mj_makeData(m));
    State x0;
    x0.p_W.z() = 100.0;
    SetInitialState(*quad, x0, Eigen::Vector4d::Zero(), d.get());
    ActuatorCommand u;
    u.u[i] = s;
    WriteCommand(*quad, u, d.get());
    mj_forward(m, d.get());
    // free joint: qacc[3..5] is the angular acceleration in the body frame; at rest there is
    // no gyroscopic or Coriolis term, so I w_dot = r x F + yaw reaction.
    const Eigen::Vector3d w_dot(d->qacc[3], d->qacc[4], d->qacc[5]);
    const Eigen::Vector3d f(0, 0, af.k_t * s);
    Eigen::Vector3d tau = where[i].cross(f);
    tau.z() += af.k_d * s * af.rotors[i].yaw_sign;
    const Eigen::Vector3d want = tau.cwiseQuotient(af.inertia);
    // the MJCF positions to 1e-10 m and MuJoCo's composite inertia: 1e-6 relative
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(w_dot[a], want[a], 1e-6 * want.norm()) << a;
    // and the signs: a rotor at +y rolls positive, a rotor at +x pitches negative
    EXPECT_EQ(w_dot.x() > 0, where[i].y() > 0);
    EXPECT_EQ(w_dot.y() > 0, where[i].x() < 0);
  }
}

}  // namespace
}  // namespace quadsim
