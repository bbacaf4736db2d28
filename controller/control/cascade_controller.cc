#include "controller/control/cascade_controller.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "controller/vehicle/angles.h"

namespace quadsim {
namespace {

constexpr double kMinTilt = 1e-6;    // u_z below this: (4.52) divides by ~0
constexpr double kMinThrust = 1e-9;  // N, |T| below this: U_x, U_y undefined

bool SameBits(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::memcmp(a.data(), b.data(), 3 * sizeof(double)) == 0;
}
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

bool SameInputs(const State& xa, const Reference& ra, double ua, const State& xb,
                const Reference& rb, double ub) {
  return SameBits(ua, ub) && SameBits(xa.p_W, xb.p_W) && SameBits(xa.v_W, xb.v_W) &&
         SameBits(xa.w_B, xb.w_B) && SameBits(xa.euler, xb.euler) && SameBits(ra.p, rb.p) &&
         SameBits(ra.v, rb.v) && SameBits(ra.a, rb.a) && SameBits(ra.psi, rb.psi) &&
         SameBits(ra.psi_dot, rb.psi_dot) && SameBits(ra.psi_ddot, rb.psi_ddot);
}

bool ReferenceFinite(const Reference& r) {
  // v - v is +0 for a finite v and NaN for an infinite or NaN one, so the sum is 0 exactly when
  // all twelve are finite (one pass, no branch per value: checked at every stage)
  const double z = (r.p - r.p).sum() + (r.v - r.v).sum() + (r.a - r.a).sum() + (r.psi - r.psi) +
                   (r.psi_dot - r.psi_dot) + (r.psi_ddot - r.psi_ddot);
  return z == 0.0;
}

}  // namespace

CascadeController::CascadeController(const Airframe& airframe, const Gains& gains)
    : airframe_(airframe), gains_(gains), differentiator_(gains.options) {}

void CascadeController::Reset() {
  differentiator_.Reset();
  memo_.valid = false;
}

void CascadeController::set_gains(const Gains& gains) {
  memo_.valid = false;
  gains_ = gains;
  differentiator_ = DesiredAngleDifferentiator(gains.options);
}

double CascadeController::ChannelAccel(int ch, double e, double e_dot, double r_ddot,
                                       double* sliding) const {
  const double* g = gains_.ChannelGains(ch);  // g[6 f] = gains_.Get(f, ch)
  switch (gains_.law()) {
    case ControlLaw::kBsmc: {
      const double c = g[0], k = g[6];
      const double h = g[12], mu = g[18];
      const double delta = (k + c) * e + e_dot;
      *sliding = delta;
      return r_ddot - (k + c) * e_dot - h * delta - mu * gains_.switching[ch].Apply(delta);
    }
    case ControlLaw::kSmc: {
      const double lambda = g[0], k = g[6];
      const double s = e_dot + lambda * e;
      *sliding = s;
      return r_ddot - lambda * e_dot - k * gains_.switching[ch].Apply(s);
    }
    case ControlLaw::kBsc:
    default: {
      const double c1 = g[0], c2 = g[6];
      const double e2 = e_dot + c1 * e;
      *sliding = e2;
      return r_ddot - c1 * e_dot - e - c2 * e2;
    }
  }
}

CascadeController::Translational CascadeController::ComputeTranslational(const State& x,
                                                                         const Reference& r,
                                                                         double u_z) const {
  Translational out;
  const double m = airframe_.mass, g = airframe_.gravity;
  const Eigen::Vector3d e = x.p_W - r.p, e_dot = x.v_W - r.v;
  Eigen::Vector3d acc;
  for (int i = 0; i < 3; ++i) acc[i] = ChannelAccel(i, e[i], e_dot[i], r.a[i], &out.sliding[i]);
  if (!(u_z > kMinTilt)) return out;  // invalid: (4.52) divides by u_z
  out.thrust_raw = m * (g + acc.z()) / u_z;
  if (!std::isfinite(out.thrust_raw)) return out;
  // (4.52) divides by T before the clamp. T <= 0 is invalid; with negative_thrust = divide the
  // law still divides by the (negative) T, as the thesis's simulation evidently did (docs/reproduction.md
  // numbers depend on it); with level, or when |T| is ~0, the fallback is level attitude.
  const bool positive = out.thrust_raw > 0.0;
  if (!positive && (!gains_.options.divide_negative_thrust ||
                    !(std::abs(out.thrust_raw) > kMinThrust))) {
    return out;
  }
  const double u_x = m * acc.x() / out.thrust_raw, u_y = m * acc.y() / out.thrust_raw;
  const double psi = gains_.options.psi_from_reference ? r.psi : x.euler.z();
  out.angles = ComputeDesiredAngles(u_x, u_y, psi, u_z);
  out.angles_ok = std::isfinite(out.angles.phi) && std::isfinite(out.angles.theta);
  out.valid = positive && out.angles_ok;
  return out;
}

const CascadeController::Translational& CascadeController::Translation(
    const State& x, const Reference& r, double u_z, Translational* scratch) const {
  if (memo_.valid && SameInputs(memo_.x, memo_.r, memo_.u_z, x, r, u_z)) return memo_.tr;
  *scratch = ComputeTranslational(x, r, u_z);
  return *scratch;
}

ControlOutput CascadeController::Compute(double /*t*/, const State& x, const Reference& r,
                                         const Eigen::Vector4d& omega) const {
  ControlOutput out;
  if (!x.AllFinite() || !ReferenceFinite(r) || !omega.allFinite()) return out;  // zeros

  // sin/cos of phi and theta, once per evaluation (libm calls are not merged by the compiler);
  // the first stage's are CommitStep's, on the same bits
  const Eigen::Vector3d& eta = x.euler;
  const bool same_angles = memo_.valid && SameBits(memo_.x.euler, eta);
  const double sp = same_angles ? memo_.sp : std::sin(eta.x());
  const double cp = same_angles ? memo_.cp : std::cos(eta.x());
  const double st = same_angles ? memo_.st : std::sin(eta.y());
  const double ct = same_angles ? memo_.ct : std::cos(eta.y());
  Translational scratch;
  const Translational& tr = Translation(x, r, cp * ct, &scratch);
  out.sliding = tr.sliding;
  out.valid = tr.valid;
  // fallback on invalid translational output: level attitude, no thrust
  const double phi_des = tr.angles_ok ? tr.angles.phi : 0.0;
  const double theta_des = tr.angles_ok ? tr.angles.theta : 0.0;
  out.thrust = std::isfinite(tr.thrust_raw) ? std::clamp(tr.thrust_raw, 0.0, airframe_.ThrustMax())
                                            : 0.0;

  // attitude: eta = (phi, theta, psi); derivatives of the desired angles from the differentiator
  const Eigen::Vector3d eta_des(phi_des, theta_des, r.psi);
  const Eigen::Vector2d& d1 = differentiator_.rate();
  const Eigen::Vector2d& d2 = differentiator_.accel();
  const Eigen::Vector3d eta_dot_des(d1.x(), d1.y(), r.psi_dot);
  const Eigen::Vector3d eta_ddot_des(d2.x(), d2.y(), r.psi_ddot);
  out.euler_des = eta_des;

  const Eigen::Vector3d& w = x.w_B;
  // T_M^-1 (4.19), as EulerRateFromBodyRate(eta)
  const double tt = same_angles ? memo_.tt : std::tan(eta.y());
  Eigen::Matrix3d tm_inv;
  tm_inv << 1, sp * tt, cp * tt, 0, cp, -sp, 0, sp / ct, cp / ct;
  if (!(std::abs(ct) > kMinTilt)) {
    out.valid = false;
    out.torque.setZero();
    return out;
  }
  const Eigen::Vector3d eta_dot = tm_inv * w;
  Eigen::Vector3d e1 = eta - eta_des;
  e1.z() = WrapAngle(e1.z());
  const Eigen::Vector3d e1_dot = eta_dot - eta_dot_des;
  Eigen::Vector3d g_r;
  for (int i = 0; i < 3; ++i) {
    g_r[i] = ChannelAccel(3 + i, e1[i], e1_dot[i], eta_ddot_des[i], &out.sliding_att[i]);
  }
  // (4.35): U_2 = B^-1 [T_M (G_R - d(T_M^-1)/dt w) - A]
  const Eigen::Vector3d& inertia = airframe_.inertia;
  const double omega_r = airframe_.RelativeRotorSpeed(omega);
  const double jr = airframe_.j_r;
  const Eigen::Vector3d a_vec(
      (inertia.y() - inertia.z()) / inertia.x() * w.y() * w.z() + jr / inertia.x() * w.y() * omega_r,
      (inertia.z() - inertia.x()) / inertia.y() * w.x() * w.z() - jr / inertia.y() * w.x() * omega_r,
      (inertia.x() - inertia.y()) / inertia.z() * w.x() * w.y());
  // T_M (4.18), as BodyRateFromEulerRate(eta)
  Eigen::Matrix3d tm;
  tm << 1, 0, -st, 0, cp, ct * sp, 0, -sp, ct * cp;
  const Eigen::Matrix3d tm_inv_dot = EulerRateMatrixDot(sp, cp, st, ct, eta_dot);
  const Eigen::Vector3d w_dot_des = tm * (g_r - tm_inv_dot * w);
  Eigen::Vector3d tau = inertia.cwiseProduct(w_dot_des - a_vec);
  const double t_rp = airframe_.RollPitchTorqueMax(), t_y = airframe_.YawTorqueMax();
  tau.x() = std::clamp(tau.x(), -t_rp, t_rp);
  tau.y() = std::clamp(tau.y(), -t_rp, t_rp);
  tau.z() = std::clamp(tau.z(), -t_y, t_y);
  if (!tau.allFinite()) {
    out.valid = false;
    tau.setZero();
  }
  out.torque = tau;
  return out;
}

void CascadeController::CommitStep(double t, const State& x, const Reference& r,
                                   const Eigen::Vector4d& /*omega*/) {
  if (!x.AllFinite() || !ReferenceFinite(r)) return;
  memo_.sp = std::sin(x.euler.x());
  memo_.cp = std::cos(x.euler.x());
  memo_.st = std::sin(x.euler.y());
  memo_.ct = std::cos(x.euler.y());
  memo_.tt = std::tan(x.euler.y());
  const double u_z = memo_.cp * memo_.ct;
  memo_.tr = ComputeTranslational(x, r, u_z);
  memo_.x = x;
  memo_.r = r;
  memo_.u_z = u_z;
  memo_.valid = true;
  const Translational& tr = memo_.tr;
  if (!tr.angles_ok) return;  // keep the last good derivatives
  differentiator_.Commit(t, Eigen::Vector2d(tr.angles.phi, tr.angles.theta));
}

std::unique_ptr<CascadeController> MakeController(const std::string& name,
                                                  const Airframe& airframe,
                                                  const std::map<std::string, std::string>& params,
                                                  std::string* error) {
  ControlLaw law;
  if (!ParseControlLaw(name, &law)) {
    *error = "controller: unknown controller '" + name + "' (bsmc, smc, bsc)";
    return nullptr;
  }
  Gains gains(law);
  const std::string err = gains.Apply(params);
  if (!err.empty()) {
    *error = "controller " + name + ": " + err;
    return nullptr;
  }
  return MakeController(gains, airframe, error);
}

std::unique_ptr<CascadeController> MakeController(const Gains& gains, const Airframe& airframe,
                                                  std::string* error) {
  const std::string af = airframe.Validate();
  if (!af.empty()) {
    *error = "controller airframe: " + af;
    return nullptr;
  }
  const std::string err = gains.Validate();
  if (!err.empty()) {
    *error = std::string("controller ") + ToString(gains.law()) + ": " + err;
    return nullptr;
  }
  return std::make_unique<CascadeController>(airframe, gains);
}

}  // namespace quadsim
