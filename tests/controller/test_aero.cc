// Aerodynamics (controller/aero/aero.h) on the analytic plant against closed forms, and the
// Dryden air field (controller/wind/air.h) against the MIL-F-8785C / MIL-HDBK-1797 forms.
// The same closed forms are checked on the MuJoCo plant in tests/plugin/test_aero_plugin.cc.
#include <cmath>
#include <complex>
#include <vector>

#include <gtest/gtest.h>
#include <unsupported/Eigen/FFT>

#include "controller/aero/aero.h"
#include "controller/vehicle/airframe.h"
#include "controller/vehicle/analytic_plant.h"
#include "controller/wind/air.h"

namespace quadsim {
namespace {

constexpr double kPi = 3.14159265358979323846;

AeroParams TestParams() {
  AeroParams p;
  p.body_drag = Eigen::Vector3d(0.03, 0.04, 0.05);  // N/(m/s)^2
  p.rotor_drag = 7e-5;                              // N/((rad/s)(m/s))
  p.rotor_radius = 0.12;                            // m
  p.floor_z = 0.0;
  return p;
}

ActuatorCommand Command(const Eigen::Vector4d& omega) {
  ActuatorCommand u;
  u.u = omega.cwiseProduct(omega);
  return u;
}

// GIVEN rotors stopped and body drag c_z WHEN falling from rest (far above the floor) THEN
// v_z(t) = -v_t tanh(g t / v_t), v_t = sqrt(m g / c_z). RK4 at 1 ms: the local error is
// ~h^5 |v^(5)| ~ 1e-15 (derivatives of order g/v_t^k ~ 1), so 1e-9 m/s over 10 s is loose.
TEST(AeroTest, FreeFallReachesTerminalVelocity) {
  const Airframe a = Airframe::Thesis();
  AeroParams p = TestParams();
  p.rotor_radius = 0.0;  // ground effect off (far from the floor anyway)
  const Aerodynamics aero(p, nullptr);
  AnalyticPlant plant(a, nullptr, &aero);
  PlantState x;
  x.body.p_W = Eigen::Vector3d(0, 0, 1000);
  const double v_t = std::sqrt(a.mass * a.gravity / p.body_drag.z());
  const double h = 1e-3;
  for (int k = 1; k <= 10000; ++k) {
    plant.StepRK4((k - 1) * h, h, Command(Eigen::Vector4d::Zero()), &x);
    if (k % 1000 == 0) {
      const double t = k * h;
      EXPECT_NEAR(x.body.v_W.z(), -v_t * std::tanh(a.gravity * t / v_t), 1e-9) << t;
    }
  }
  EXPECT_NEAR(x.body.v_W.z(), -v_t, 0.01 * v_t);  // 10 s ~ 5.6 v_t/g: at terminal velocity
  EXPECT_NEAR(x.body.v_W.x(), 0.0, 1e-15);
}

// Air moving at `mean` everywhere, for ever (null when refused: the test then fails).
std::unique_ptr<AirField> ConstantAir(const Eigen::Vector3d& mean) {
  AirConfig c;
  c.type = "constant";
  c.mean = mean;
  std::string error;
  std::unique_ptr<AirField> air = c.Make(&error);
  EXPECT_TRUE(air) << error;
  return air;
}

// Issue 20 item 5: the body drag is the quadratic law F_B = -|v| C v with C = diag(c) in the body
// frame (RotorPy's form). GIVEN a tilted vehicle (roll 0.3, pitch -0.2, yaw 0.7 rad) at rest,
// rotors stopped, in a steady wind V_W = (3, -4, 2) m/s (oblique in the body frame) and the
// anisotropic c = (0.03, 0.04, 0.05) WHEN the derivative is evaluated with and without the
// aerodynamics THEN the difference in acceleration is R (-|v| C R^T v_W) / m with v_W = -V_W,
// by hand, to 1e-12 m/s^2 (round-off); the per-axis law -c_i |v_i| v_i differs from it by more
// than 10 % here, so it would fail.
TEST(AeroTest, BodyDragIsTheQuadraticLawInObliqueAir) {
  const Airframe a = Airframe::Thesis();
  AeroParams p = TestParams();
  p.rotor_radius = 0.0;
  const Eigen::Vector3d wind(3.0, -4.0, 2.0);  // m/s
  const auto air = ConstantAir(wind);
  ASSERT_TRUE(air);
  const Aerodynamics aero(p, air.get());
  AnalyticPlant plant(a, nullptr, &aero), bare(a);
  PlantState x;
  x.body.p_W = Eigen::Vector3d(0, 0, 3);
  x.body.euler = Eigen::Vector3d(0.3, -0.2, 0.7);
  const ActuatorCommand stopped = Command(Eigen::Vector4d::Zero());
  const Vector16d dx = plant.Derivative(0.0, x, stopped);
  const Vector16d d0 = bare.Derivative(0.0, x, stopped);
  const Eigen::Matrix3d r = RotationFromEuler(x.body.euler);
  const Eigen::Vector3d v_b = r.transpose() * (-wind);
  const Eigen::Vector3d f_b(-v_b.norm() * 0.03 * v_b.x(), -v_b.norm() * 0.04 * v_b.y(),
                            -v_b.norm() * 0.05 * v_b.z());
  const Eigen::Vector3d expected = r * f_b / a.mass;
  EXPECT_LT(((dx - d0).segment<3>(3) - expected).norm(), 1e-12);
  EXPECT_GT(expected.norm(), 0.1);  // m/s^2: a real force (0.19 m/s^2)
  const Eigen::Vector3d per_axis =
      r * (-p.body_drag.cwiseProduct(v_b.cwiseAbs()).cwiseProduct(v_b)) / a.mass;
  EXPECT_GT((per_axis - expected).norm(), 0.1 * expected.norm());
  // no torque: the drag acts through the COM
  EXPECT_LT((dx - d0).segment<3>(6).norm(), 1e-15);
}

// GIVEN a level vehicle at rest at hover speed in a steady crosswind V along x WHEN the
// derivative is evaluated THEN a_x = (4 k_h Omega V + c_x V^2) / m (H-force of four rotors and
// body drag, both downwind), nothing else changes (no torque: the H-forces of opposite rotors
// act in the rotor plane through the COM's height).
TEST(AeroTest, HoverInCrosswindFeelsHForceAndBodyDrag) {
  const Airframe a = Airframe::Thesis();
  AeroParams p = TestParams();
  p.rotor_radius = 0.0;
  const auto air = ConstantAir(Eigen::Vector3d(5.0, 0.0, 0.0));
  ASSERT_TRUE(air);
  const Aerodynamics aero(p, air.get());
  AnalyticPlant plant(a, nullptr, &aero), still(a);
  PlantState x;
  x.body.p_W = Eigen::Vector3d(0, 0, 3);
  const double om = a.HoverSpeed();
  x.omega = Eigen::Vector4d::Constant(om);
  const Vector16d dx = plant.Derivative(0.0, x, Command(x.omega));
  const Vector16d d0 = still.Derivative(0.0, x, Command(x.omega));
  const double expected = (4 * p.rotor_drag * om * 5.0 + p.body_drag.x() * 25.0) / a.mass;
  EXPECT_NEAR(dx[3], expected, 1e-12);
  EXPECT_GT(expected, 0.1);  // m/s^2: a real force (0.155 m/s^2)
  EXPECT_NEAR(dx[4], 0.0, 1e-15);
  EXPECT_NEAR(dx[5], d0[5], 1e-12);
  for (int i = 6; i < 9; ++i) EXPECT_NEAR(dx[i], 0.0, 1e-12) << i;
  // the same vehicle moving at 5 m/s through still air feels the opposite force
  PlantState moving = x;
  moving.body.v_W = Eigen::Vector3d(-5.0, 0.0, 0.0);
  const Aerodynamics still_air(p, nullptr);
  AnalyticPlant plant2(a, nullptr, &still_air);
  EXPECT_NEAR(plant2.Derivative(0.0, moving, Command(x.omega))[3], expected, 1e-12);
}

// Issue 20 item 8: the H-force's yaw moment against its closed form. The hub of rotor i at
// r_i = (x_i, y_i, z_i) from the COM moves with w x r_i = r (-y_i, x_i, 0) when the vehicle
// yaws at r in still air at rest, so F_i = -k_h Omega r (-y_i, x_i, 0) (docs/physics.md: the
// in-plane part of the hub's air-relative velocity) and (r_i x F_i)_z = x_i F_iy - y_i F_ix =
// -k_h Omega r (x_i^2 + y_i^2) = -k_h Omega r l^2: four rotors at one speed give
// tau_z = -4 k_h Omega l^2 r, a yaw damping (opposite to r). Roll and pitch get nothing (the
// hubs are symmetric). GIVEN that state WHEN the derivative is evaluated with and without the
// aerodynamics THEN I_zz times the difference in r_dot is tau_z to 1e-12 relative (round-off).
TEST(AeroTest, HForceYawMomentIsTheClosedForm) {
  for (const Airframe& a : {Airframe::Thesis(), Airframe::ThesisX()}) {
    AeroParams p = TestParams();
    p.rotor_radius = 0.0;
    const Aerodynamics aero(p, nullptr);
    AnalyticPlant plant(a, nullptr, &aero), bare(a);
    PlantState x;
    x.body.p_W = Eigen::Vector3d(0, 0, 3);
    const double r = 2.0, om = a.HoverSpeed();
    x.body.w_B = Eigen::Vector3d(0, 0, r);
    x.omega = Eigen::Vector4d::Constant(om);
    const Vector16d dx = plant.Derivative(0.0, x, Command(x.omega));
    const Vector16d d0 = bare.Derivative(0.0, x, Command(x.omega));
    const double l = a.arm_length;
    const double expected = -4.0 * p.rotor_drag * om * l * l * r;
    EXPECT_LT(expected, -0.01);  // N m: a real moment (-0.049)
    EXPECT_NEAR(a.inertia.z() * (dx[8] - d0[8]), expected, 1e-12 * std::abs(expected));
    EXPECT_NEAR(dx[6] - d0[6], 0.0, 1e-12);
    EXPECT_NEAR(dx[7] - d0[7], 0.0, 1e-12);
  }
}

// GIVEN hover speed at hub height z above the floor WHEN the derivative is evaluated THEN the
// thrust is 4 K_T Omega^2 / (1 - (R/(4z))^2) (Cheeseman-Bennett), computed here by hand.
TEST(AeroTest, GroundEffectThrustRatio) {
  const Airframe a = Airframe::Thesis();
  AeroParams p = TestParams();
  p.body_drag.setZero();
  p.rotor_drag = 0.0;
  const Aerodynamics aero(p, nullptr);
  AnalyticPlant plant(a, nullptr, &aero);
  for (const double z : {0.06, 0.1, 0.3, 1.0, 5.0}) {
    PlantState x;
    x.body.p_W = Eigen::Vector3d(0, 0, z);  // rotor hubs at the COM's height in this model
    x.omega = Eigen::Vector4d::Constant(a.HoverSpeed());
    const Vector16d dx = plant.Derivative(0.0, x, Command(x.omega));
    const double h = std::max(z, 0.06);  // clamped at R/2
    const double ratio = 1.0 / (1.0 - (0.12 / (4 * h)) * (0.12 / (4 * h)));
    EXPECT_NEAR((dx[5] + a.gravity) / a.gravity, ratio, 1e-12) << z;
    EXPECT_NEAR(GroundEffectRatio(0.12, z), ratio, 1e-15);
  }
  EXPECT_NEAR(GroundEffectRatio(0.12, 0.3), 1.0 / 0.99, 1e-15);  // (0.12/1.2)^2 = 0.01
  EXPECT_EQ(GroundEffectRatio(0.0, 0.3), 1.0);
}

// --- Dryden.
// One seeded run of 2^21 samples at dt = 0.02 s (11.6 h), airspeed 20 m/s, L = (22.7, 22.7, 3) m
// (the low-altitude scales at 3 m), sigma = (1.0, 1.0, 0.7) m/s.
//
// Variance. For a stationary Gaussian process the sample variance over a record of length D
// has relative standard deviation sqrt(2 I / D), I = integral of rho(tau)^2 over all tau:
// I = T for the first-order (longitudinal) form, T = L/V, and 0.625 T for the lateral form
// (rho = e^{-x}(1 - x/2), x = |tau|/T). Tolerance: 5 of those standard deviations.
//
// Spectrum. Welch: K = 512 independent (non-overlapping) segments of M = 4096 samples with a
// Hann window, one-sided PSD per Hz. Each periodogram bin is ~ S chi^2_2 / 2 (relative
// std 1 per segment); averaging K segments and the B bins of a band gives a relative std of
// at most sqrt(2 / (K B)) (the factor 2 bounds the correlation of adjacent Hann bins).
// Tolerance 5 of those. The expectation compared with is the MIL form aliased at the sample
// rate (sum over k of G(f + k fs), |k| <= 200: the tail is < 1e-4 relative), converted to per
// Hz: G(f) = 2 pi Phi(2 pi f). The Hann window's smoothing bias is ~ (df/f_c)^2 ~ 1e-2 at the
// break (df = 0.0122 Hz, f_c = V/(2 pi L) >= 0.14 Hz), inside the tolerance's margin.
struct DrydenCase {
  AirConfig c;
  std::vector<Eigen::Vector3d> s;
};

const DrydenCase& Dryden() {
  static const DrydenCase d = [] {
    DrydenCase r;
    r.c.type = "dryden";
    r.c.sigma = Eigen::Vector3d(1.0, 1.0, 0.7);
    r.c.length = Eigen::Vector3d(22.7, 22.7, 3.0);
    r.c.airspeed = 20.0;
    r.c.sample_dt = 0.02;
    r.c.seed = 12;
    r.s = DrydenSamples(r.c, std::size_t{1} << 21);
    return r;
  }();
  return d;
}

TEST(DrydenTest, VariancePerAxisIsSigmaSquared) {
  const DrydenCase& d = Dryden();
  const double n = static_cast<double>(d.s.size()), duration = n * d.c.sample_dt;
  for (int axis = 0; axis < 3; ++axis) {
    double sum = 0, sum2 = 0;
    for (const Eigen::Vector3d& v : d.s) {
      sum += v[axis];
      sum2 += v[axis] * v[axis];
    }
    const double var = sum2 / n - (sum / n) * (sum / n);
    const double T = d.c.length[axis] / d.c.airspeed;
    const double rel_std = std::sqrt(2.0 * (axis == 0 ? 1.0 : 0.625) * T / duration);
    const double s2 = d.c.sigma[axis] * d.c.sigma[axis];
    std::printf("[measured] Dryden axis %d: variance %.5f (MIL %.5f), tolerance %.2f %%\n", axis,
                var, s2, 500 * rel_std);
    EXPECT_NEAR(var / s2, 1.0, 5.0 * rel_std) << axis;
  }
}

TEST(DrydenTest, SpectrumPerAxisIsTheMilForm) {
  const DrydenCase& d = Dryden();
  const int M = 4096;
  const int K = static_cast<int>(d.s.size() / M);
  const double fs = 1.0 / d.c.sample_dt, df = fs / M;
  std::vector<double> w(M);
  double w2 = 0;
  for (int i = 0; i < M; ++i) {
    w[i] = 0.5 - 0.5 * std::cos(2 * kPi * i / M);
    w2 += w[i] * w[i];
  }
  Eigen::FFT<double> fft;
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> psd(M / 2 + 1, 0.0);
    std::vector<double> seg(M);
    std::vector<std::complex<double>> spec;
    for (int k = 0; k < K; ++k) {
      for (int i = 0; i < M; ++i) seg[i] = w[i] * d.s[static_cast<size_t>(k) * M + i][axis];
      fft.fwd(spec, seg);
      for (int j = 1; j < M / 2; ++j) psd[j] += 2.0 * std::norm(spec[j]) / (fs * w2) / K;
    }
    const double L = d.c.length[axis], V = d.c.airspeed, sigma = d.c.sigma[axis];
    auto milf = [&](double f) {  // one-sided per Hz, aliased at fs
      double g = 0;
      for (int a = -200; a <= 200; ++a) {
        const double om = 2 * kPi * std::abs(f + a * fs);
        g += 2 * kPi *
             (axis == 0 ? DrydenPsdLongitudinal(sigma, L, V, om) : DrydenPsdLateral(sigma, L, V, om));
      }
      return g / 2.0 * 2.0;  // one-sided: the two-sided aliased density times 2 (= G/2 * 2)
    };
    const double fc = V / (2 * kPi * L);
    for (const auto& [lo, hi] : std::vector<std::pair<double, double>>{
             {0.3, 1}, {1, 3}, {3, 10}, {10, 30}}) {
      const int j0 = std::max(1, static_cast<int>(std::ceil(lo * fc / df)));
      const int j1 = std::min(M / 2 - 1, static_cast<int>(std::floor(hi * fc / df)));
      if (j1 - j0 < 4) continue;
      double est = 0, mil = 0;
      for (int j = j0; j <= j1; ++j) {
        est += psd[j];
        mil += milf(j * df);
      }
      const int B = j1 - j0 + 1;
      const double tol = 5.0 * std::sqrt(2.0 / (static_cast<double>(K) * B)) + 0.01;
      std::printf("[measured] Dryden axis %d band %.2g-%.2g Hz (%d bins): ratio %.4f, tol %.3f\n",
                  axis, j0 * df, j1 * df, B, est / mil, tol);
      EXPECT_NEAR(est / mil, 1.0, tol) << axis << " band " << lo << "-" << hi << " f_c";
    }
  }
}

// The Dryden air field adds the turbulence to the mean along (u, v, w) = (mean direction,
// its left, up) and is the same function of t for every call (RK4 stages, reruns).
TEST(DrydenTest, FieldAxesAndDeterminism) {
  AirConfig c;
  c.type = "dryden";
  c.mean = Eigen::Vector3d(0.0, 4.0, 0.0);  // from the south: u = +y, v = -x
  c.sigma = Eigen::Vector3d(1.0, 0.5, 0.2);
  c.length = Eigen::Vector3d(20, 20, 3);
  c.sample_dt = 0.01;
  c.duration = 10;
  std::string error;
  auto f = c.Make(&error), g = c.Make(&error);
  ASSERT_TRUE(f) << error;
  const std::vector<Eigen::Vector3d> s = DrydenSamples(c, 1001);
  for (int k : {0, 7, 500, 1000}) {
    const Eigen::Vector3d v = f->Velocity_W(k * 0.01, Eigen::Vector3d::Zero());
    EXPECT_NEAR(v.x(), -s[k].y(), 1e-15);
    EXPECT_NEAR(v.y(), 4.0 + s[k].x(), 1e-15);
    EXPECT_NEAR(v.z(), s[k].z(), 1e-15);
    EXPECT_EQ(v, g->Velocity_W(k * 0.01, Eigen::Vector3d::Zero()));
  }
}

// The 1-cosine gust: mean outside [start, start + duration], mean + A at the middle.
TEST(AirTest, OneMinusCosineGust) {
  AirConfig c;
  c.type = "gust";
  c.mean = Eigen::Vector3d(1, 0, 0);
  c.amplitude = Eigen::Vector3d(0, 3, 0);
  c.start = 2.0;
  c.gust_duration = 4.0;
  std::string error;
  auto f = c.Make(&error);
  ASSERT_TRUE(f) << error;
  EXPECT_EQ(f->Velocity_W(1.9, Eigen::Vector3d::Zero()), Eigen::Vector3d(1, 0, 0));
  EXPECT_NEAR((f->Velocity_W(4.0, Eigen::Vector3d::Zero()) - Eigen::Vector3d(1, 3, 0)).norm(), 0,
              1e-15);
  EXPECT_NEAR(f->Velocity_W(3.0, Eigen::Vector3d::Zero()).y(), 1.5, 1e-12);  // half-way up
  EXPECT_EQ(f->Velocity_W(6.1, Eigen::Vector3d::Zero()), Eigen::Vector3d(1, 0, 0));
}

// The MIL-HDBK-1797 low-altitude scales at 3 m: L_w = 3 m, L_u = L_v ~ 22.7 m (issue 12).
TEST(AirTest, LowAltitudeScales) {
  Eigen::Vector3d sigma, length;
  DrydenLowAltitude(3.0, 10.0, &sigma, &length);
  EXPECT_NEAR(length.z(), 3.0, 1e-12);
  EXPECT_NEAR(length.x(), 22.7, 0.05);
  EXPECT_NEAR(sigma.z(), 1.0, 1e-12);
  EXPECT_NEAR(sigma.x(), 1.0 / std::pow(0.177 + 0.000823 * 3.0 / 0.3048, 0.4), 1e-12);
}

}  // namespace
}  // namespace quadsim
