// Guards for behaviours users rely on (issue 15), written from the behaviour, each able to fail:
//   - Dryden turbulence strength: sample variance, mean and lag-tau autocorrelation of a long
//     series against the stated Gauss-Markov law (std sigma, autocorrelation exp(-|dt|/tau));
//   - yaw wrap: a flight from psi = -3.1 to psi_des = 3.1 turns the short way (through +-pi);
//   - BSMC, SMC and BSC against their control laws' closed-form outputs at a given state;
//   - desired angles follow psi_des: the tilt is the commanded acceleration resolved in the
//     reference heading's frame;
//   - the X layout's arm signs: every mixer column is the torque r x F of its rotor;
//   - the trapezoid rule of IAE/ISE/ITAE/ITSE on an irregular grid; the yaw error wrap in IAE;
//   - the BLDC voltage clamp of the analytic plant: 500 V spins no faster than V_max;
//   - the circle's phase and direction (thesis 5.3.2: X = r cos(w t), Y = r sin(w t) + cy).
// Tolerances are stated and justified next to each assertion.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "controller/control/cascade_controller.h"
#include "controller/control/desired_angles.h"
#include "controller/control/gains.h"
#include "controller/sim/metrics.h"
#include "controller/trajectory/trajectories.h"
#include "controller/vehicle/allocation.h"
#include "controller/vehicle/analytic_plant.h"
#include "controller/wind/wind.h"

namespace quadsim {
namespace {

constexpr double kPi = 3.14159265358979323846;

double Wrap(double a) { return std::remainder(a, 2.0 * kPi); }

// ------------------------------------------------------------------------------------------
// Dryden turbulence strength

TEST(GuardWind, DrydenVarianceMeanAndCorrelationTimeMatchTheLaw) {
  WindConfig cfg;
  cfg.type = "gauss_markov";
  cfg.sigma = Eigen::Vector3d(1.0, 2.0, 0.5);       // m/s^2
  cfg.amplitude = Eigen::Vector3d(0.3, -0.2, 0.1);  // m/s^2, the mean
  cfg.tau = 0.5;                                    // s
  cfg.sample_dt = 0.05;                             // s
  cfg.duration = 4000.0;                            // s: 8000 correlation times
  cfg.seed = 7;
  std::string error;
  const auto wind = cfg.Make(&error);
  ASSERT_TRUE(wind) << error;
  const int n = static_cast<int>(std::lround(cfg.duration / cfg.sample_dt));
  const int lag = static_cast<int>(std::lround(cfg.tau / cfg.sample_dt));  // one tau
  std::vector<Eigen::Vector3d> v(n);
  for (int k = 0; k < n; ++k) v[k] = wind->Accel_W(k * cfg.sample_dt, Eigen::Vector3d::Zero());
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& x : v) mean += x;
  mean /= n;
  Eigen::Vector3d var = Eigen::Vector3d::Zero(), cov = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    var += (v[k] - mean).cwiseAbs2();
    if (k + lag < n) cov += (v[k] - mean).cwiseProduct(v[k + lag] - mean);
  }
  var /= n - 1;
  cov /= n - lag;
  // Statistics of an AR(1) series with a = exp(-dt/tau) = 0.905 and N = 80000 samples:
  //   sd(sample variance)/sigma^2 ~ sqrt(2/N (1 + a^2)/(1 - a^2)) = 1.6 %  -> tolerance 10 %
  //   sd(sample mean)/sigma      ~ sqrt((1 + a)/((1 - a) N))       = 1.6 %  -> tolerance 10 %
  //   sd(lag-tau autocorrelation) ~ sqrt(1/N_eff), N_eff = N (1 - a)/(1 + a) = 4000: 0.016
  //                                                                          -> tolerance 0.08
  // (6 standard deviations or more: the fixed seed cannot fail by chance; a wrong strength,
  // e.g. 20x too weak (variance /400) or the innovation scaled by 1 - a^2 instead of its root
  // (variance x 0.18), or a wrong correlation time is far outside.)
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    const double s2 = cfg.sigma[i] * cfg.sigma[i];
    EXPECT_NEAR(var[i] / s2, 1.0, 0.10);
    EXPECT_NEAR(mean[i], cfg.amplitude[i], 0.10 * cfg.sigma[i]);
    EXPECT_NEAR(cov[i] / var[i], std::exp(-1.0), 0.08);
  }
  // Between the samples the wind is interpolated linearly (the documented table law).
  const double t = 123.4 * cfg.sample_dt + 0.3 * cfg.sample_dt;
  const Eigen::Vector3d a = wind->Accel_W(123 * cfg.sample_dt, Eigen::Vector3d::Zero());
  const Eigen::Vector3d b = wind->Accel_W(124 * cfg.sample_dt, Eigen::Vector3d::Zero());
  const double s = (t - 123 * cfg.sample_dt) / cfg.sample_dt;
  EXPECT_LT((wind->Accel_W(t, Eigen::Vector3d::Zero()) - ((1 - s) * a + s * b)).norm(), 1e-12);
}

// ------------------------------------------------------------------------------------------
// A small closed loop on the analytic plant from controller, allocation and plant alone:
// controller at every RK4 stage, CommitStep at the start of each step, ideal actuation.
struct Flight {
  std::vector<double> t;
  std::vector<PlantState> x;
};

Flight Fly(const Airframe& af, CascadeController* c, const Reference& ref, const State& x0,
           double duration, double dt) {
  AnalyticPlant plant(af);
  PlantState x;
  x.body = x0;
  x.omega.setConstant(af.HoverSpeed());
  c->Reset();
  Flight f;
  const int n = static_cast<int>(std::lround(duration / dt));
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    f.t.push_back(t);
    f.x.push_back(x);
    c->CommitStep(t, x.body, ref, x.omega);
    plant.StepRK4(t, dt,
                  [&](double, const PlantState& s) {
                    const ControlOutput o = c->Compute(t, s.body, ref, s.omega);
                    ActuatorCommand u;
                    u.u = AllocateSquares(af, o.thrust, o.torque);
                    return u;
                  },
                  &x);
  }
  f.t.push_back(n * dt);
  f.x.push_back(x);
  return f;
}

TEST(GuardYaw, FlightAcrossPlusMinusPiTurnsTheShortWay) {
  // GIVEN hover at (0, 0, 1) with psi = -3.1 and psi_des = 3.1: the short way is 2 pi - 6.2 =
  // 0.0832 rad through -pi (psi decreasing); the long way is 6.2 rad through 0.
  const Airframe af = Airframe::Thesis();
  CascadeController c(af, Gains::BsmcThesis());
  Reference ref;
  ref.p << 0, 0, 1;
  ref.psi = 3.1;
  State x0;
  x0.p_W << 0, 0, 1;
  x0.euler << 0, 0, -3.1;
  const double dt = 1e-3;
  const Flight f = Fly(af, &c, ref, x0, 4.0, dt);
  const double e0 = std::abs(Wrap(-3.1 - 3.1));  // 0.0832 rad
  double worst = 0.0, worst_rate = 0.0;
  for (const PlantState& x : f.x) {
    worst = std::max(worst, std::abs(Wrap(x.body.euler.z() - ref.psi)));
    worst_rate = std::max(worst_rate, std::abs(x.body.w_B.z()));
  }
  // THEN the wrapped yaw error never exceeds its start plus 0.1 rad (the sign-switching yaw
  // loop chatters by ~1e-4 rad per step; turning the long way passes 3 rad of error).
  EXPECT_LE(worst, e0 + 0.1);
  // ... the plant's (unwrapped) yaw ends at -3.1 - 0.0832 = 2 pi - ... i.e. at -2 pi + 3.1,
  // reached through -pi; the reaching law settles the 0.08 rad within 4 s (yaw h = 2.5 1/s,
  // plus the switching term): 0.01 rad allows the chattering band, not a different end.
  EXPECT_NEAR(f.x.back().body.euler.z(), -2.0 * kPi + 3.1, 0.01);
  // ... and the unwrapped yaw only ever decreased past its start by the turn (never rose
  // towards 0 by more than the chattering: 0.02 rad).
  for (const PlantState& x : f.x) EXPECT_LE(x.body.euler.z(), -3.1 + 0.02);
  EXPECT_LT(worst_rate, 2.0);  // rad/s, a 0.08 rad turn; the long way needs far more
}

// ------------------------------------------------------------------------------------------
// The laws' closed-form outputs at one state. At body rates w = 0 the attitude dynamics terms
// A and d(T_M^-1)/dt w vanish and eta_dot = 0, and on a fresh controller (no differentiator
// history) eta_dot_des = eta_ddot_des = 0 for phi and theta. Then, per docs/control.md and
// controller/control/cascade_controller.h:
//   a_i = law(e_i, e_dot_i, r_ddot_i),  T = m (g + a_z) / (cos phi cos theta),
//   U_x = m a_x / T, U_y = m a_y / T,  phi_des = asin(U_x s_psi_des - U_y c_psi_des),
//   theta_des = atan((U_x c_psi_des + U_y s_psi_des) / (cos phi cos theta)),
//   tau = I .* (T_M(eta) a_eta)   with a_eta = law of (phi, theta, psi) errors.
struct LawCase {
  ControlLaw law;
  const char* name;
};

double ExpectedAccel(ControlLaw law, const Gains& g, int ch, double e, double ed, double rdd) {
  const double g0 = g.Get(0, ch), g1 = g.Get(1, ch);
  const double sw_phi = g.switching[ch].boundary;
  switch (law) {
    case ControlLaw::kSmc: {  // s = e_dot + lambda e; a = r_ddot - lambda e_dot - k tanh(s/Phi)
      const double s = ed + g0 * e;
      return rdd - g0 * ed - g1 * std::tanh(s / sw_phi);
    }
    case ControlLaw::kBsc:  // e2 = e_dot + c1 e; a = r_ddot - c1 e_dot - e - c2 e2
      return rdd - g0 * ed - e - g1 * (ed + g0 * e);
    case ControlLaw::kBsmc:
    default: {  // delta = (k + c) e + e_dot; a = r_ddot - (k + c) e_dot - h delta - mu tanh
      const double h = g.Get(2, ch), mu = g.Get(3, ch);
      const double delta = (g0 + g1) * e + ed;
      return rdd - (g0 + g1) * ed - h * delta - mu * std::tanh(delta / sw_phi);
    }
  }
}

class GuardLaw : public ::testing::TestWithParam<LawCase> {};

TEST_P(GuardLaw, OutputEqualsTheClosedFormOfTheLaw) {
  const ControlLaw law = GetParam().law;
  Gains g(law);
  // Distinct gains per family and channel (so a swap of two gains or channels shows), tanh
  // switching with distinct boundaries (smooth, so the switching term is not saturated).
  for (int f = 0; f < static_cast<int>(g.Families().size()); ++f) {
    for (int ch = 0; ch < 6; ++ch) g.Set(f, ch, 0.7 + 0.9 * f + 0.37 * ch + 0.11 * f * ch);
  }
  for (int ch = 0; ch < 6; ++ch) g.switching[ch] = {SwitchingType::kTanh, 0.5 + 0.2 * ch};
  const Airframe af = Airframe::Thesis();
  CascadeController c(af, g);
  c.Reset();
  State x;
  x.p_W << 0.12, -0.08, 2.95;
  x.v_W << 0.05, 0.11, -0.07;
  x.euler << 0.04, -0.03, 0.6;  // rad
  Reference r;
  r.p << 0.2, -0.1, 3.0;
  r.v << -0.03, 0.02, 0.04;
  r.a << 0.06, -0.05, 0.08;
  r.psi = 0.5;
  r.psi_dot = 0.07;
  r.psi_ddot = -0.02;
  const Eigen::Vector4d omega = Eigen::Vector4d::Constant(af.HoverSpeed());
  const ControlOutput out = c.Compute(0.0, x, r, omega);

  // Expected, from the closed form above.
  const double m = af.mass, grav = af.gravity;
  Eigen::Vector3d a;
  for (int i = 0; i < 3; ++i) {
    a[i] = ExpectedAccel(law, g, i, x.p_W[i] - r.p[i], x.v_W[i] - r.v[i], r.a[i]);
  }
  const double u_z = std::cos(x.euler.x()) * std::cos(x.euler.y());
  const double thrust = m * (grav + a.z()) / u_z;
  const double ux = m * a.x() / thrust, uy = m * a.y() / thrust;
  const double sps = std::sin(r.psi), cps = std::cos(r.psi);
  const double phi_des = std::asin(ux * sps - uy * cps);
  const double theta_des = std::atan((ux * cps + uy * sps) / u_z);
  const Eigen::Vector3d e_att(x.euler.x() - phi_des, x.euler.y() - theta_des,
                              Wrap(x.euler.z() - r.psi));
  const Eigen::Vector3d ed_att(0.0, 0.0, -r.psi_dot);
  const Eigen::Vector3d rdd_att(0.0, 0.0, r.psi_ddot);
  Eigen::Vector3d a_eta;
  for (int i = 0; i < 3; ++i) {
    a_eta[i] = ExpectedAccel(law, g, 3 + i, e_att[i], ed_att[i], rdd_att[i]);
  }
  const Eigen::Vector3d tau = af.inertia.cwiseProduct(BodyRateFromEulerRate(x.euler) * a_eta);

  ASSERT_TRUE(out.valid);
  // The inputs are of order 1 and the formulas a few dozen operations: 1e-12 relative is
  // round-off (the thrust ~15 N, torques ~1e-2 N m; none reaches a (4.53) limit here).
  ASSERT_LT(thrust, af.ThrustMax());
  EXPECT_NEAR(out.thrust, thrust, 1e-12 * thrust);
  EXPECT_NEAR(out.euler_des.x(), phi_des, 1e-13);
  EXPECT_NEAR(out.euler_des.y(), theta_des, 1e-13);
  EXPECT_DOUBLE_EQ(out.euler_des.z(), r.psi);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    EXPECT_NEAR(out.torque[i], tau[i], 1e-12 * std::max(1e-3, std::abs(tau[i])));
    EXPECT_GT(std::abs(tau[i]), 1e-7);  // every channel actually exercised (I ~ 4e-3 kg m^2)
  }
  // The sliding variables the law documents.
  for (int i = 0; i < 3; ++i) {
    const double e = x.p_W[i] - r.p[i], ed = x.v_W[i] - r.v[i];
    const double s = law == ControlLaw::kBsmc ? (g.Get(0, i) + g.Get(1, i)) * e + ed
                                              : ed + g.Get(0, i) * e;
    EXPECT_NEAR(out.sliding[i], s, 1e-14);
  }
}

INSTANTIATE_TEST_SUITE_P(Laws, GuardLaw,
                         ::testing::Values(LawCase{ControlLaw::kBsmc, "bsmc"},
                                           LawCase{ControlLaw::kSmc, "smc"},
                                           LawCase{ControlLaw::kBsc, "bsc"}),
                         [](const ::testing::TestParamInfo<LawCase>& i) {
                           return std::string(i.param.name);
                         });

// ------------------------------------------------------------------------------------------
// Desired angles from psi_des. The commanded horizontal acceleration is resolved in the frame
// of the reference heading: with (u_f, u_l) = Rz(-psi_des) (U_x, U_y) (forward and left
// components), theta_des = atan(u_f / u_z) (pitch towards a forward acceleration) and
// phi_des = asin(-u_l) (roll towards a left acceleration is negative phi in z-up ZYX), which is
// (3.47)/(3.48). So turning psi_des turns the tilt with it, whatever the measured heading.
TEST(GuardDesiredAngles, DesiredTiltIsTheAccelerationInTheReferenceHeadingFrame) {
  const Airframe af = Airframe::Thesis();
  Gains g = Gains::BsmcThesis();
  for (int ch = 0; ch < 3; ++ch) g.switching[ch] = {SwitchingType::kSat, 10.0};  // linear here
  for (double psi_des : {-2.8, -1.2, 0.0, 0.4, 1.9, 3.0}) {
    SCOPED_TRACE(psi_des);
    CascadeController c(af, g);
    c.Reset();
    State x;  // level, at rest, measured heading 0.7: differs from psi_des
    x.p_W << 0.0, 0.0, 3.0;
    x.euler << 0.0, 0.0, 0.7;
    Reference r;
    r.p << 0.3, -0.2, 3.1;  // errors -0.3, 0.2, -0.1 m
    r.psi = psi_des;
    const ControlOutput out = c.Compute(0.0, x, r, Eigen::Vector4d::Constant(af.HoverSpeed()));
    ASSERT_TRUE(out.valid);
    // commanded acceleration of the position loops: bsmc with sat linear inside the layer,
    // e_dot = 0 and r_ddot = 0: a = -(h (k + c) + mu (k + c) / Phi) e
    Eigen::Vector3d a;
    for (int i = 0; i < 3; ++i) {
      const double e = x.p_W[i] - r.p[i], kc = g.Get(0, i) + g.Get(1, i);
      a[i] = -g.Get(2, i) * kc * e - g.Get(3, i) * kc * e / 10.0;
    }
    const double thrust = af.mass * (af.gravity + a.z());  // level: u_z = 1
    EXPECT_NEAR(out.thrust, thrust, 1e-12 * thrust);
    const Eigen::Vector3d u = af.mass * a / thrust;
    const double u_f = std::cos(psi_des) * u.x() + std::sin(psi_des) * u.y();
    const double u_l = -std::sin(psi_des) * u.x() + std::cos(psi_des) * u.y();
    // round-off of a dozen operations on numbers of order 1
    EXPECT_NEAR(out.euler_des.y(), std::atan(u_f), 1e-13);
    EXPECT_NEAR(out.euler_des.x(), std::asin(-u_l), 1e-13);
    EXPECT_GT(std::abs(out.euler_des.x()) + std::abs(out.euler_des.y()), 1e-2);
    EXPECT_DOUBLE_EQ(out.euler_des.z(), psi_des);
  }
}

// ------------------------------------------------------------------------------------------
// X layout: the rotors sit at 45 degrees between the body axes at arm length l (rotor 1 at
// front right (+x, -y), then clockwise seen from above, as models/quadrotor_x.xml), and each
// mixer column is the wrench of its rotor's thrust: (F, (r x F)_x, (r x F)_y, yaw reaction).
TEST(GuardLayout, XLayoutArmSignsAndMixerColumnsAreRCrossF) {
  const double l = 0.5, c = l / std::sqrt(2.0);
  const Eigen::Vector3d where[4] = {{c, -c, 0}, {-c, -c, 0}, {-c, c, 0}, {c, c, 0}};
  for (const Airframe& af : {Airframe::ThesisX(), Airframe::Thesis()}) {
    const Eigen::Matrix4d mixer = af.Mixer();
    const bool x_layout = af.rotors[0].p_B.y() != 0.0;
    for (int i = 0; i < 4; ++i) {
      SCOPED_TRACE(i);
      const Eigen::Vector3d& p = af.rotors[i].p_B;
      if (x_layout) EXPECT_LT((p - where[i]).norm(), 1e-15);
      EXPECT_NEAR(p.norm(), l, 1e-15);
      const Eigen::Vector3d f(0, 0, af.k_t);  // thrust per unit Omega^2, body z
      const Eigen::Vector3d tau = p.cross(f);
      EXPECT_DOUBLE_EQ(mixer(0, i), af.k_t);
      EXPECT_NEAR(mixer(1, i), tau.x(), 1e-20);
      EXPECT_NEAR(mixer(2, i), tau.y(), 1e-20);
      EXPECT_DOUBLE_EQ(mixer(3, i), af.k_d * af.rotors[i].yaw_sign);
    }
    // and the allocation inverts it: a pure roll torque speeds up the rotors on the -y side
    const Eigen::Vector4d s = AllocateSquares(af, 0.0, Eigen::Vector3d(1e-3, 0, 0));
    for (int i = 0; i < 4; ++i) {
      const double y = af.rotors[i].p_B.y();
      if (y > 1e-9) EXPECT_GT(s[i], 0.0) << i;
      if (y < -1e-9) EXPECT_LT(s[i], 0.0) << i;
    }
  }
}

// ------------------------------------------------------------------------------------------
// The trapezoid rule of the error integrals, exact for sampled data on an irregular grid:
// IAE = sum (t_k - t_{k-1}) (|e_{k-1}| + |e_k|) / 2, and likewise ISE, ITAE (t |e|), ITSE.
TEST(GuardMetrics, ErrorIntegralsAreTheTrapezoidRuleOnAnIrregularGrid) {
  const std::vector<double> t = {0.0, 0.1, 0.35, 0.4, 1.0, 1.7, 1.75, 3.0};
  const std::vector<double> e = {0.5, -0.2, 0.3, 0.25, -0.6, 0.1, 0.0, 0.4};
  MetricsAccumulator acc;
  double iae = 0, ise = 0, itae = 0, itse = 0;
  for (size_t k = 0; k < t.size(); ++k) {
    State s;
    s.p_W << e[k], 0, 1;
    FlightLog log;
    log.ref.p << 0, 0, 1;
    acc.Add(t[k], s, Eigen::Vector4d::Constant(300), log);
    if (k == 0) continue;
    const double h = t[k] - t[k - 1], a = e[k - 1], b = e[k];
    iae += 0.5 * h * (std::abs(a) + std::abs(b));
    ise += 0.5 * h * (a * a + b * b);
    itae += 0.5 * h * (t[k - 1] * std::abs(a) + t[k] * std::abs(b));
    itse += 0.5 * h * (t[k - 1] * a * a + t[k] * b * b);
  }
  const MetricsResult m = acc.Finish();
  // A dozen additions of numbers <= 3: round-off 1e-15.
  EXPECT_NEAR(m.channel[0].iae, iae, 1e-14);
  EXPECT_NEAR(m.channel[0].ise, ise, 1e-14);
  EXPECT_NEAR(m.channel[0].itae, itae, 1e-14);
  EXPECT_NEAR(m.channel[0].itse, itse, 1e-14);
  EXPECT_NEAR(m.duration, 3.0, 1e-15);
}

TEST(GuardMetrics, YawErrorIsWrappedAcrossPlusMinusPi) {
  // psi = -3.1 held against psi_des = 3.1 for 2 s: the error is 2 pi - 6.2 = 0.0832 rad, so
  // IAE = 2 * 0.0832 (a constant: the trapezoid is exact), not 2 * 6.2.
  MetricsAccumulator acc;
  for (int k = 0; k <= 200; ++k) {
    State s;
    s.p_W << 0, 0, 1;
    s.euler << 0, 0, -3.1;
    FlightLog log;
    log.ref.p << 0, 0, 1;
    log.ref.psi = 3.1;
    acc.Add(k * 0.01, s, Eigen::Vector4d::Constant(300), log);
  }
  EXPECT_NEAR(acc.Finish().channel[kChPsi].iae, 2.0 * (2.0 * kPi - 6.2), 1e-12);
}

// ------------------------------------------------------------------------------------------
// The BLDC voltage clamp of the analytic plant: a 500 V command acts as V_max, so from rest the
// speed after 5 ms equals the (3.42) solution at V_max (about 132 rad/s), not the 500 V one.
double MotorOde(const MotorParams& p, double w0, double v, double t_end) {
  const double h = 1e-6;  // RK4, local error (lambda h)^5 ~ 1e-25: exact for this purpose
  double w = w0;
  for (int k = 0; k < std::lround(t_end / h); ++k) {
    const double k1 = p.OmegaDot(w, v), k2 = p.OmegaDot(w + 0.5 * h * k1, v);
    const double k3 = p.OmegaDot(w + 0.5 * h * k2, v), k4 = p.OmegaDot(w + h * k3, v);
    w += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return w;
}

TEST(GuardBldc, FiveHundredVoltsSpinNoFasterThanVMaxInTheAnalyticPlant) {
  Airframe af = Airframe::Thesis();
  af.mode = ActuationMode::kBldc;
  AnalyticPlant plant(af);
  PlantState x;
  x.body.p_W.z() = 100.0;
  ActuatorCommand u;
  u.u << 500.0, 500.0, 500.0, 500.0;
  const double dt = 1e-4;
  for (int k = 0; k < 50; ++k) plant.StepRK4(k * dt, dt, u, &x);  // 5 ms
  const double want = MotorOde(af.motor, 0.0, af.VMax(), 5e-3);
  EXPECT_NEAR(want, 132.0, 1.0);  // the figure, from (3.42) at V_max = 96.6 V
  // RK4 at 0.1 ms on a ~100 1/s ODE: global error ~ (lambda h)^4 t |w'| ~ 1e-6 rad/s.
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(x.omega[i], want, 1e-4) << i;
  // and the motor speed loop never asks for more than V_max either
  EXPECT_DOUBLE_EQ(MotorVoltage(af, 1e4, af.omega_max, 0.0), af.VMax());
  EXPECT_DOUBLE_EQ(MotorVoltage(af, 1e4, 0.0, af.omega_max), 0.0);
}

// ------------------------------------------------------------------------------------------
// The circle of thesis 5.3.2: X = cx + r cos(2 pi t / P), Y = cy + r sin(2 pi t / P): it starts
// at (cx + r, cy) and turns counter-clockwise seen from above (Y rising first).
TEST(GuardTrajectory, CirclePhaseAndDirectionAreTheThesis) {
  std::string error;
  const auto circle = MakeTrajectory(
      "circle", {{"cx", "0"}, {"cy", "0.5"}, {"radius", "0.5"}, {"period", "40"}, {"z", "3"}},
      &error);
  ASSERT_TRUE(circle) << error;
  const double w = 2.0 * kPi / 40.0;
  for (double t : {0.0, 1.0, 7.5, 10.0, 23.0, 39.0}) {
    SCOPED_TRACE(t);
    const Reference r = circle->At(t);
    EXPECT_NEAR(r.p.x(), 0.5 * std::cos(w * t), 1e-15);
    EXPECT_NEAR(r.p.y(), 0.5 + 0.5 * std::sin(w * t), 1e-15);
    EXPECT_NEAR(r.v.x(), -0.5 * w * std::sin(w * t), 1e-15);
    EXPECT_NEAR(r.v.y(), 0.5 * w * std::cos(w * t), 1e-15);
    EXPECT_NEAR(r.a.y(), -0.5 * w * w * std::sin(w * t), 1e-15);
  }
  // counter-clockwise: the angular momentum about the centre, (p - c) x v, is +r^2 w
  const Reference r = circle->At(3.0);
  const double lz = r.p.x() * r.v.y() - (r.p.y() - 0.5) * r.v.x();
  EXPECT_NEAR(lz, 0.25 * w, 1e-15);
  // a phase offset advances the start point counter-clockwise
  const auto shifted = MakeTrajectory(
      "circle", {{"cy", "0.5"}, {"radius", "0.5"}, {"period", "40"}, {"phase", "0.3"}}, &error);
  ASSERT_TRUE(shifted) << error;
  EXPECT_NEAR(shifted->At(0.0).p.y(), 0.5 + 0.5 * std::sin(0.3), 1e-15);
}

// ------------------------------------------------------------------------------------------
// The attitude terms of (4.35) at non-zero body rates: with eta_dot = T_M^-1 w, the documented
// tau = I .* (T_M (a_eta - d(T_M^-1)/dt w) - A), where A is the rigid-body and rotor
// gyroscopic acceleration of (3.26) with the gyroscopic sign corrected (docs/physics.md):
// I w_dot = -w x (I w) + J_r Omega_r (w x e_z) + tau, i.e.
//   A = ((I_y - I_z) q r + J_r Omega_r q) / I_x, ((I_z - I_x) p r - J_r Omega_r p) / I_y,
//       (I_x - I_y) p q / I_z,   Omega_r = sum_i yaw_sign_i Omega_i.
// d(T_M^-1)/dt is taken here by a central difference along eta_dot (h = 1e-6: error ~h^2).
TEST(GuardLawRates, AttitudeTorqueAtNonZeroRatesIsEquation435) {
  Gains g(ControlLaw::kBsc);
  for (int ch = 0; ch < 6; ++ch) {
    g.Set(0, ch, 1.1 + 0.3 * ch);
    g.Set(1, ch, 2.3 + 0.2 * ch);
  }
  const Airframe af = Airframe::Thesis();
  CascadeController c(af, g);
  c.Reset();
  State x;
  x.p_W << 0.0, 0.0, 3.0;
  x.euler << 0.2, -0.15, 0.4;
  x.w_B << 0.9, -0.7, 1.3;  // rad/s
  Reference r;
  r.p = x.p_W;  // no position error: a_x = a_y = 0 -> phi_des = theta_des = 0
  r.psi = 0.1;
  r.psi_dot = 0.3;
  const Eigen::Vector4d omega(420.0, 300.0, 380.0, 350.0);  // Omega_r = 420 - 300 + 380 - 350
  const ControlOutput out = c.Compute(0.0, x, r, omega);
  ASSERT_TRUE(out.valid);
  ASSERT_NEAR(out.euler_des.x(), 0.0, 1e-15);
  ASSERT_NEAR(out.euler_des.y(), 0.0, 1e-15);

  const Eigen::Vector3d eta = x.euler, w = x.w_B, I = af.inertia;
  const Eigen::Vector3d eta_dot = EulerRateFromBodyRate(eta) * w;
  const Eigen::Vector3d e(eta.x(), eta.y(), Wrap(eta.z() - r.psi));
  const Eigen::Vector3d ed(eta_dot.x(), eta_dot.y(), eta_dot.z() - r.psi_dot);
  Eigen::Vector3d a_eta;
  for (int i = 0; i < 3; ++i) a_eta[i] = ExpectedAccel(ControlLaw::kBsc, g, 3 + i, e[i], ed[i], 0.0);
  const double h = 1e-6;
  const Eigen::Matrix3d tinv_dot =
      (EulerRateFromBodyRate(eta + h * eta_dot) - EulerRateFromBodyRate(eta - h * eta_dot)) / (2 * h);
  const double omega_r = omega[0] - omega[1] + omega[2] - omega[3];
  const double jr = af.j_r;
  const Eigen::Vector3d A(((I.y() - I.z()) * w.y() * w.z() + jr * omega_r * w.y()) / I.x(),
                          ((I.z() - I.x()) * w.x() * w.z() - jr * omega_r * w.x()) / I.y(),
                          (I.x() - I.y()) * w.x() * w.y() / I.z());
  const Eigen::Vector3d tau =
      I.cwiseProduct(BodyRateFromEulerRate(eta) * (a_eta - tinv_dot * w) - A);
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    ASSERT_LT(std::abs(tau[i]), af.RollPitchTorqueMax());
    // the central difference (h^2 times a third derivative of order 1: 1e-12) and round-off:
    // 1e-8 relative
    EXPECT_NEAR(out.torque[i], tau[i], 1e-8 * std::max(1e-3, std::abs(tau[i])));
  }
  // the rotor gyroscopic part is far above that tolerance at this state
  EXPECT_GT(std::abs(jr * omega_r * w.y()), 1e-4 * std::abs(tau.x()));
}

// ------------------------------------------------------------------------------------------
// The documented trajectory defaults (apps/scenarios/README.md "trajectory"): unset parameters
// keep the thesis values, and each type is its closed form.
TEST(GuardTrajectory, DefaultsAreTheDocumentedThesisValues) {
  std::string error;
  auto make = [&](const std::string& type) {
    auto t = MakeTrajectory(type, {}, &error);
    EXPECT_TRUE(t) << error;
    return t;
  };
  const auto sp = make("setpoint");
  const auto ci = make("circle");
  const auto ei = make("eight");
  const auto he = make("helix");
  ASSERT_TRUE(sp && ci && ei && he);
  for (double t : {0.0, 0.7, 3.3, 12.0}) {
    SCOPED_TRACE(t);
    EXPECT_EQ(sp->At(t).p, Eigen::Vector3d(2, 2, 4));
    const double wc = 2 * kPi / 40;
    EXPECT_LT((ci->At(t).p -
               Eigen::Vector3d(0.5 * std::cos(wc * t), 0.5 + 0.5 * std::sin(wc * t), 3)).norm(),
              1e-15);
    EXPECT_LT((ei->At(t).p - Eigen::Vector3d(std::cos(t), 0.5 * std::sin(2 * t), 2)).norm(), 1e-15);
    const double c = std::cos(0.05 * t), s = std::sin(0.05 * t);
    EXPECT_LT((he->At(t).p - Eigen::Vector3d(c - c * c * c, s - s * s * s, 0.3 * t)).norm(), 1e-15);
    for (const auto* tr : {sp.get(), ci.get(), ei.get(), he.get()}) EXPECT_EQ(tr->At(t).psi, 0.0);
  }
}

// ------------------------------------------------------------------------------------------
// The steps and gust winds are their closed forms (wind.h): steps hold value k from time k on
// (zero before the first); the gust is A_i sin(omega t + phase_i) per axis.
TEST(GuardWind, StepsAndGustAreTheirClosedForms) {
  WindConfig steps;
  steps.type = "steps";
  steps.step_times = {1.0, 2.5, 4.0};
  steps.step_values = {{1, 0, 0}, {0, -2, 0}, {0, 0, 3}};
  std::string error;
  const auto sw = steps.Make(&error);
  ASSERT_TRUE(sw) << error;
  const Eigen::Vector3d p = Eigen::Vector3d::Zero();
  EXPECT_EQ(sw->Accel_W(0.0, p), Eigen::Vector3d::Zero());
  EXPECT_EQ(sw->Accel_W(0.999, p), Eigen::Vector3d::Zero());
  EXPECT_EQ(sw->Accel_W(1.0, p), Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(sw->Accel_W(2.49, p), Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(sw->Accel_W(2.5, p), Eigen::Vector3d(0, -2, 0));
  EXPECT_EQ(sw->Accel_W(3.9, p), Eigen::Vector3d(0, -2, 0));
  EXPECT_EQ(sw->Accel_W(4.0, p), Eigen::Vector3d(0, 0, 3));
  EXPECT_EQ(sw->Accel_W(100.0, p), Eigen::Vector3d(0, 0, 3));

  WindConfig gust;
  gust.type = "gust";
  gust.amplitude << 2, 3, 5;
  gust.omega = 0.3;
  gust.phase << 0.1, -0.4, 1.2;
  const auto gw = gust.Make(&error);
  ASSERT_TRUE(gw) << error;
  for (double t : {0.0, 1.3, 7.0, 40.0}) {
    const Eigen::Vector3d d = gw->Accel_W(t, p);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(d[i], gust.amplitude[i] * std::sin(0.3 * t + gust.phase[i]), 1e-15)
          << t << " " << i;
    }
  }
}

// ------------------------------------------------------------------------------------------
// Gains files: "key: value" with quotes stripped exactly and '#' comments after whitespace.
TEST(GuardGainsFile, QuotesAndCommentsAreStrippedExactly) {
  std::map<std::string, std::string> kv;
  std::string error;
  ASSERT_TRUE(ParseFlatKeyValue("# header\nswitch_x: 'sat'   # comment\nc_x: \"3.5\"\nk_x: 2#x\n",
                                "g.yaml", &kv, &error))
      << error;
  EXPECT_EQ(kv["switch_x"], "sat");
  EXPECT_EQ(kv["c_x"], "3.5");
  EXPECT_EQ(kv["k_x"], "2#x");  // '#' not after whitespace is part of the value
  EXPECT_EQ(kv.size(), 3u);
}

// ------------------------------------------------------------------------------------------
// Feasible rotor speeds (allocation.h): clip keeps every Omega_i^2 in [0, Omega_max^2];
// prioritized keeps T, tau_phi and tau_theta exactly and gives up yaw first (the largest
// feasible fraction f of tau_psi: some rotor sits on a bound).
TEST(GuardAllocation, ClipStaysInRangeAndPrioritizedKeepsThrustRollPitch) {
  const Airframe af = Airframe::Thesis();
  const double s_max = af.omega_max * af.omega_max;
  // clip: a thrust beyond the limit and a negative-rotor torque
  const Eigen::Vector4d c = FeasibleSquares(af, 1.3 * af.ThrustMax(), Eigen::Vector3d(5, -3, 0.2),
                                            AllocationMode::kClip);
  for (int i = 0; i < 4; ++i) {
    EXPECT_GE(c[i], 0.0) << i;
    EXPECT_LE(c[i], s_max) << i;
  }
  EXPECT_EQ(c, AllocateSquares(af, 1.3 * af.ThrustMax(), Eigen::Vector3d(5, -3, 0.2))
                   .cwiseMax(0.0).cwiseMin(s_max));
  // prioritized: hover-ish thrust, roll and pitch torques that fit, a yaw torque that does not
  const double thrust = 60.0;                      // N, of 188.5
  const Eigen::Vector3d tau(1.5, -2.0, 0.9);       // N m; yaw limit 2 K_D Omega_max^2 = 1.02
  const Eigen::Vector4d s = FeasibleSquares(af, thrust, tau, AllocationMode::kPrioritized);
  const Eigen::Vector4d w = af.Mixer() * s;        // the wrench actually produced
  // round-off of the 4x4 inverse on squares ~1e6: 1e-9 relative
  EXPECT_NEAR(w[0], thrust, 1e-9 * thrust);
  EXPECT_NEAR(w[1], tau.x(), 1e-9 * thrust);
  EXPECT_NEAR(w[2], tau.y(), 1e-9 * thrust);
  EXPECT_GT(w[3], 0.0);        // yaw kept in its direction,
  EXPECT_LT(w[3], tau.z());    // but reduced
  bool on_bound = false;
  for (int i = 0; i < 4; ++i) {
    EXPECT_GE(s[i], -1e-9 * s_max) << i;
    EXPECT_LE(s[i], s_max * (1 + 1e-12)) << i;
    on_bound = on_bound || s[i] < 1e-6 * s_max || s[i] > s_max * (1 - 1e-9);
  }
  EXPECT_TRUE(on_bound);  // the largest feasible yaw: a rotor is at 0 or Omega_max
  EXPECT_LT(AllocateSquares(af, thrust, tau).minCoeff(), 0.0);  // the case needs giving up
}

// ------------------------------------------------------------------------------------------
// Ideal actuation in the analytic plant: after a step the rotor speeds are the roots of the
// step's first-stage command (analytic_plant.h; what the logs show), not of a later stage's.
TEST(GuardPlant, IdealRotorSpeedsFollowTheFirstStageCommand) {
  const Airframe af = Airframe::Thesis();
  AnalyticPlant plant(af);
  PlantState x;
  x.body.p_W.z() = 10.0;
  int stage = 0;
  plant.StepRK4(0.0, 1e-3,
                [&](double, const PlantState&) {
                  ActuatorCommand u;
                  u.u.setConstant(1.0e5 + 2.0e4 * stage++);  // differs at every stage
                  return u;
                },
                &x);
  ASSERT_EQ(stage, 4);
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(x.omega[i], std::sqrt(1.0e5)) << i;
}

}  // namespace
}  // namespace quadsim
