// Aerodynamics on the MuJoCo plant (plugin/callbacks.cc mjcb_passive) against the same closed
// forms as tests/controller/test_aero.cc (the analytic plant), with the shipped model's
// coefficients (models/quadrotor.xml) and its floor (models/scene.xml, z = 0).
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "plugin/callbacks.h"
#include "tests/plugin/test_plugin_common.h"

namespace quadsim {
namespace {

using testing_util::DataPtr;
using testing_util::ModelPath;
using testing_util::MujocoTest;

struct Fixture {
  std::unique_ptr<QuadModel> quad;
  std::unique_ptr<AirField> air;
  std::unique_ptr<Aerodynamics> aero;
  RunContext ctx;
  DataPtr d;
};

std::unique_ptr<Fixture> Make(const AirConfig& c, bool no_rotor_terms = false) {
  auto f = std::make_unique<Fixture>();
  f->quad = QuadModel::Load(ModelPath("quadrotor.xml"));
  std::string error;
  f->air = c.Make(&error);
  EXPECT_TRUE(f->air) << error;
  AeroParams p = f->quad->aero_params();
  if (no_rotor_terms) {
    p.rotor_drag = 0.0;
    p.rotor_radius = 0.0;
  }
  f->aero = std::make_unique<Aerodynamics>(p, f->air.get());
  f->ctx.quad = f->quad.get();
  f->ctx.aero = f->aero.get();
  f->d.reset(mj_makeData(f->quad->model()));
  AttachContext(f->d.get(), &f->ctx);
  return f;
}

TEST_F(MujocoTest, ShippedModelCarriesAeroCoefficientsAndFloor) {
  auto quad = QuadModel::Load(ModelPath("quadrotor.xml"));
  const AeroParams& p = quad->aero_params();
  EXPECT_EQ(p.body_drag, Eigen::Vector3d(0.03, 0.03, 0.05));
  EXPECT_EQ(p.rotor_drag, 7e-5);
  EXPECT_EQ(p.rotor_radius, 0.12);
  EXPECT_EQ(p.floor_z, 0.0);
  // every shipped model carries coefficients (models/README.md gives their sources)
  for (const char* other : {"quadrotor_x.xml", "quadrotor_payload.xml", "crazyflie.xml", "heavy_lift.xml"}) {
    const auto model = QuadModel::Load(ModelPath(other));  // keep it alive: o refers into it
    const AeroParams& o = model->aero_params();
    EXPECT_GT(o.body_drag.minCoeff(), 0.0) << other;
    EXPECT_GT(o.rotor_drag, 0.0) << other;
    EXPECT_GT(o.rotor_radius, 0.0) << other;
    EXPECT_EQ(o.floor_z, 0.0) << other;
  }
  // without the scene there is no floor: no ground effect
  auto bare = QuadModel::LoadString(testing_util::ShippedXmlWithoutScene("quadrotor.xml"), "bare");
  EXPECT_TRUE(std::isinf(bare->aero_params().floor_z));
}

// Free fall from rest with the rotors stopped: v_z(t) = -v_t tanh(g t / v_t), v_t =
// sqrt(m g / c_z). MuJoCo's RK4 is fourth order for this one-dimensional motion (no rotation),
// so the RK4 goal of test_plugin (1e-6) applies; measured ~1e-12 m/s.
TEST_F(MujocoTest, FreeFallReachesTerminalVelocity) {
  AirConfig still;
  auto f = Make(still);
  const mjModel* m = f->quad->model();
  mjData* d = f->d.get();
  State x0;
  x0.p_W = Eigen::Vector3d(0, 0, 1000);
  SetInitialState(*f->quad, x0, Eigen::Vector4d::Zero(), d);
  const double c_z = f->quad->aero_params().body_drag.z();
  const double mass = f->quad->airframe().mass, g = f->quad->airframe().gravity;
  const double v_t = std::sqrt(mass * g / c_z);
  double worst = 0.0;
  for (int k = 1; k <= 10000; ++k) {
    mj_step(m, d);
    if (k % 1000 == 0) {
      const State x = ReadState(*f->quad, d);
      worst = std::max(worst, std::abs(x.v_W.z() + v_t * std::tanh(g * d->time / v_t)));
    }
  }
  std::printf("[measured] MuJoCo free fall vs tanh: %.3g m/s (v_t %.3f m/s)\n", worst, v_t);
  EXPECT_LT(worst, 1e-6);
  EXPECT_NEAR(ReadState(*f->quad, d).v_W.z(), -v_t, 0.01 * v_t);
}

// Hover at 3 m in a steady crosswind V = 5 m/s along x: a_x = (4 k_h Omega V + c_x V^2) / m, and
// no rotation; a_z = g (ratio - 1) with the ground-effect ratio at 3 m (1.0001).
TEST_F(MujocoTest, HoverInCrosswindFeelsHForceAndBodyDrag) {
  AirConfig wind;
  wind.type = "constant";
  wind.mean = Eigen::Vector3d(5, 0, 0);
  auto f = Make(wind);
  const mjModel* m = f->quad->model();
  mjData* d = f->d.get();
  State x0;
  x0.p_W = Eigen::Vector3d(0, 0, 3);
  const double om = f->quad->airframe().HoverSpeed();
  SetInitialState(*f->quad, x0, Eigen::Vector4d::Constant(om), d);
  mj_forward(m, d);
  const AeroParams& p = f->quad->aero_params();
  const Airframe& a = f->quad->airframe();
  const int v = f->quad->qvel_adr();
  const double expected = (4 * p.rotor_drag * om * 5.0 + p.body_drag.x() * 25.0) / a.mass;
  EXPECT_NEAR(d->qacc[v], expected, 1e-12);
  EXPECT_NEAR(d->qacc[v + 1], 0.0, 1e-12);
  EXPECT_NEAR(d->qacc[v + 2], a.gravity * (GroundEffectRatio(0.12, 3.0) - 1.0), 1e-10);
  for (int i = 3; i < 6; ++i) EXPECT_NEAR(d->qacc[v + i], 0.0, 1e-10) << i;
}

// The quadratic body drag F_B = -|v| C v (test_aero, BodyDragIsTheQuadraticLawInObliqueAir) on the
// MuJoCo side, with the shipped coefficients (0.03, 0.03, 0.05): a tilted vehicle at rest, rotors
// stopped, in an oblique steady wind; MuJoCo's linear acceleration with the aerodynamics minus
// without is R (-|v| C R^T v_W) / m to 1e-12 m/s^2.
TEST_F(MujocoTest, BodyDragIsTheQuadraticLawInObliqueAir) {
  AirConfig c;
  c.type = "constant";
  c.mean = Eigen::Vector3d(3.0, -4.0, 2.0);
  auto f = Make(c, /*no_rotor_terms=*/true);
  const mjModel* m = f->quad->model();
  mjData* d = f->d.get();
  State x0;
  x0.p_W = Eigen::Vector3d(0, 0, 3);
  x0.euler = Eigen::Vector3d(0.3, -0.2, 0.7);
  SetInitialState(*f->quad, x0, Eigen::Vector4d::Zero(), d);
  WriteCommand(*f->quad, testing_util::IdealCommand(Eigen::Vector4d::Zero()), d);
  mj_forward(m, d);
  const int v = f->quad->qvel_adr();
  const Eigen::Vector3d with(d->qacc[v], d->qacc[v + 1], d->qacc[v + 2]);
  f->ctx.aero = nullptr;
  mj_forward(m, d);
  const Eigen::Vector3d without(d->qacc[v], d->qacc[v + 1], d->qacc[v + 2]);
  const Eigen::Vector3d cb = f->quad->aero_params().body_drag;
  const Eigen::Matrix3d r = RotationFromEuler(x0.euler);
  const Eigen::Vector3d v_b = r.transpose() * (-c.mean);
  const Eigen::Vector3d expected = r * (-v_b.norm() * cb.cwiseProduct(v_b)) / f->quad->airframe().mass;
  EXPECT_LT((with - without - expected).norm(), 1e-12);
  EXPECT_GT(expected.norm(), 0.1);
}

// The H-force's yaw moment, tau_z = -4 k_h Omega l^2 r (derived in test_aero,
// HForceYawMomentIsTheClosedForm), on the MuJoCo side: the vehicle at rest in still air, yawing
// at r, every rotor at hover speed; mjcb_passive's generalized force about body z (nothing else
// adds to it: the gyroscopic term acts about x and y) is the closed form to 1e-9 relative (the
// X model's sites are written to 10 digits, 0.3535533906 m: x^2 + y^2 is 0.25 to 4e-11).
TEST_F(MujocoTest, HForceYawMomentIsTheClosedForm) {
  for (const char* model : {"quadrotor.xml", "quadrotor_x.xml"}) {
    AirConfig still;
    auto f = Make(still);
    f->quad = QuadModel::Load(ModelPath(model));
    AeroParams p = f->quad->aero_params();
    p.body_drag = Eigen::Vector3d(0.03, 0.03, 0.05);
    p.rotor_drag = 7e-5;
    p.rotor_radius = 0.0;  // no ground effect
    f->aero = std::make_unique<Aerodynamics>(p, f->air.get());
    f->ctx.quad = f->quad.get();
    f->ctx.aero = f->aero.get();
    f->d.reset(mj_makeData(f->quad->model()));
    AttachContext(f->d.get(), &f->ctx);
    mjData* d = f->d.get();
    const Airframe& a = f->quad->airframe();
    const double r = 2.0, om = a.HoverSpeed();
    State x0;
    x0.p_W = Eigen::Vector3d(0, 0, 3);
    x0.w_B = Eigen::Vector3d(0, 0, r);
    SetInitialState(*f->quad, x0, Eigen::Vector4d::Constant(om), d);
    WriteCommand(*f->quad, testing_util::IdealCommand(Eigen::Vector4d::Constant(om)), d);
    mj_forward(f->quad->model(), d);
    const double l = a.arm_length;
    const double expected = -4.0 * p.rotor_drag * om * l * l * r;
    const int v = f->quad->qvel_adr();
    EXPECT_NEAR(d->qfrc_passive[v + 5], expected, 1e-9 * std::abs(expected)) << model;
    EXPECT_NEAR(d->qfrc_passive[v + 3], 0.0, 1e-12) << model;
    EXPECT_NEAR(d->qfrc_passive[v + 4], 0.0, 1e-12) << model;
  }
}

// Hover speed at COM heights z over the floor: thrust ratio 1/(1 - (R/(4z))^2), by hand.
TEST_F(MujocoTest, GroundEffectThrustRatio) {
  AirConfig still;
  for (const double z : {0.08, 0.2, 0.5, 2.0}) {
    auto f = Make(still);
    mjData* d = f->d.get();
    State x0;
    x0.p_W = Eigen::Vector3d(0, 0, z);
    const Airframe& a = f->quad->airframe();
    SetInitialState(*f->quad, x0, Eigen::Vector4d::Constant(a.HoverSpeed()), d);
    mj_forward(f->quad->model(), d);
    const double q = 0.12 / (4 * z);
    const double ratio = 1.0 / (1.0 - q * q);
    const double measured = (d->qacc[f->quad->qvel_adr() + 2] + a.gravity) / a.gravity;
    std::printf("[measured] MuJoCo ground effect at z = %.2f m: T/T_inf %.6f (closed form %.6f)\n",
                z, measured, ratio);
    EXPECT_NEAR(measured, ratio, 1e-10) << z;
  }
}

// Both plants in the same Dryden crosswind, open loop with unequal rotors (the vehicle tilts,
// turns and drifts through the air): the aerodynamic wrench, in tilted frames with body rates,
// is the same on both. Tolerance: the gap converges at second order (measured 1.1e-6 m at
// h = 1e-3, 2.8e-7 m at 5e-4: ratio 4), the signature of MuJoCo's RK4 on a rotating body
// (test_plugin, GyroscopicTorqueMatchesAnalytic) and of the table wind's kinks, not of a
// modelling difference (which would not shrink with h). So, as there: (a) the ratio is 4 within
// 10 %, (b) the Richardson extrapolation (4 e(h/2) - e(h)) / 3 meets the RK4 goal of
// test_plugin, 1e-6 rad/s (measured 1.1e-7), and 1e-8 m for the position (measured 8e-10).
TEST_F(MujocoTest, DrydenCrosswindFlightMatchesAnalyticPlant) {
  AirConfig c;
  c.type = "dryden";
  c.mean = Eigen::Vector3d(4, 1, 0);
  c.sigma = Eigen::Vector3d(1.0, 1.0, 0.5);
  c.length = Eigen::Vector3d(22.7, 22.7, 3.0);
  c.sample_dt = 0.01;
  c.duration = 3.0;
  const Eigen::Vector4d omega(356, 352, 350, 351);
  State x0;
  x0.p_W = Eigen::Vector3d(0, 0, 0.4);  // in ground effect at first
  x0.w_B = Eigen::Vector3d(0.2, -0.1, 0.3);
  const ActuatorCommand u = testing_util::IdealCommand(omega);
  struct Gap {
    Eigen::Vector3d p, w;
    State y;
  };
  auto run = [&](double h) {
    auto f = Make(c);
    mjModel* m = f->quad->mutable_model();
    m->opt.timestep = h;
    mjData* d = f->d.get();
    SetInitialState(*f->quad, x0, omega, d);
    AnalyticPlant plant(f->quad->airframe(), nullptr, f->aero.get());
    PlantState x;
    x.body = x0;
    x.omega = omega;
    const int n = static_cast<int>(std::lround(2.0 / h));
    for (int k = 0; k < n; ++k) {
      plant.StepRK4(k * h, h, u, &x);
      mj_step(m, d);
    }
    const State y = ReadState(*f->quad, d);
    return Gap{y.p_W - x.body.p_W, y.w_B - x.body.w_B, y};
  };
  const Gap g1 = run(1e-3), g2 = run(5e-4);
  const State& y = g1.y;
  std::printf("[measured] Dryden crosswind flight, 2 s: MuJoCo vs analytic h=1e-3 %.3g m %.3g rad/s,"
              " h=5e-4 %.3g m %.3g rad/s, extrapolated %.3g m %.3g rad/s (moved %.3f m)\n",
              g1.p.norm(), g1.w.norm(), g2.p.norm(), g2.w.norm(),
              ((4 * g2.p - g1.p) / 3).norm(), ((4 * g2.w - g1.w) / 3).norm(),
              (y.p_W - x0.p_W).norm());
  EXPECT_NEAR(g1.p.norm() / g2.p.norm(), 4.0, 0.4);
  EXPECT_NEAR(g1.w.norm() / g2.w.norm(), 4.0, 0.4);
  EXPECT_LT(((4 * g2.p - g1.p) / 3).norm(), 1e-8);
  EXPECT_LT(((4 * g2.w - g1.w) / 3).norm(), 1e-6);
  // it can fail: without the aerodynamics the analytic plant ends elsewhere
  AnalyticPlant bare(QuadModel::Load(ModelPath("quadrotor.xml"))->airframe());
  PlantState z;
  z.body = x0;
  z.omega = omega;
  for (int k = 0; k < 2000; ++k) bare.StepRK4(k * 1e-3, 1e-3, u, &z);
  EXPECT_GT((z.body.p_W - y.p_W).norm(), 1e-2);
}

}  // namespace
}  // namespace quadsim
