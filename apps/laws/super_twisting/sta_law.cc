// Super-twisting sliding-mode control of position and attitude through the C ABI of
// controller/abi/quadsim_law.h. The equations and their source are in README.md next to this
// file. Self-contained on purpose: it uses the C header alone (no quadsim or Eigen type), as a
// law written outside quadsim would.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>

#include "controller/abi/quadsim_law.h"

namespace {

constexpr double kPi = 3.14159265358979323846;

// Declared parameters: per group (xy: x and y; z; att: phi and theta; psi) the surface slope
// lambda [1/s] and the super-twisting gains k1 [sqrt of the channel's acceleration unit per s]
// and k2 [acceleration per s].
const quadsim_law_param kParams[] = {
    {"lambda_xy", 1.5, 0.0, 100.0, "surface slope of x and y, 1/s"},
    {"k1_xy", 2.0, 0.0, 100.0, "super-twisting gain k1 of x and y"},
    {"k2_xy", 1.0, 0.0, 100.0, "super-twisting gain k2 of x and y"},
    {"lambda_z", 2.0, 0.0, 100.0, "surface slope of z, 1/s"},
    {"k1_z", 4.0, 0.0, 100.0, "super-twisting gain k1 of z"},
    {"k2_z", 2.0, 0.0, 100.0, "super-twisting gain k2 of z"},
    {"lambda_att", 20.0, 0.0, 1000.0, "surface slope of phi and theta, 1/s"},
    {"k1_att", 30.0, 0.0, 1000.0, "super-twisting gain k1 of phi and theta"},
    {"k2_att", 40.0, 0.0, 1000.0, "super-twisting gain k2 of phi and theta"},
    {"lambda_psi", 10.0, 0.0, 1000.0, "surface slope of psi, 1/s"},
    {"k1_psi", 10.0, 0.0, 1000.0, "super-twisting gain k1 of psi"},
    {"k2_psi", 10.0, 0.0, 1000.0, "super-twisting gain k2 of psi"},
    {"filter_wn", 50.0, 1.0, 1000.0, "command filter of the desired roll and pitch, rad/s"},
};
constexpr size_t kNumParams = sizeof(kParams) / sizeof(kParams[0]);

double Sign(double s) { return s > 0.0 ? 1.0 : (s < 0.0 ? -1.0 : 0.0); }
double Clamp(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }
double WrapPi(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

// Channels x, y, z, phi, theta, psi.
struct Gains {
  double lambda[6], k1[6], k2[6];
  double filter_wn;  // rad/s
};

// What one evaluation gives (compute) and what commit keeps.
struct Eval {
  double thrust = 0.0;
  double torque[3] = {0, 0, 0};
  double eta_des[3] = {0, 0, 0};  // phi_des, theta_des, psi_des
  double s[6] = {0, 0, 0, 0, 0, 0};
  bool valid = false;
};

}  // namespace

struct quadsim_law {
  quadsim_law_vehicle vehicle;
  Gains gains;
  // Memory, advanced in commit only.
  double v[6];             // super-twisting integral terms
  double prev_t;           // s, time of the last commit (NaN before the first)
  double des_f[2];         // command filter state: filtered phi_des, theta_des
  double des_dot[2];       // and its rate (the filter's second state)
  double des_ddot[2];      // and acceleration
  int commits;

  // One super-twisting channel: the commanded acceleration for error e, rate e_dot and the
  // reference's second derivative r_ddot; *s the sliding variable.
  double Channel(int c, double e, double e_dot, double r_ddot, double* s) const {
    *s = e_dot + gains.lambda[c] * e;
    return r_ddot - gains.lambda[c] * e_dot - gains.k1[c] * std::sqrt(std::fabs(*s)) * Sign(*s) +
           v[c];
  }

  Eval Evaluate(const quadsim_law_state& x, const quadsim_law_reference& r) const {
    Eval out;
    const quadsim_law_vehicle& veh = vehicle;
    double a[3];
    for (int c = 0; c < 3; ++c) {
      a[c] = Channel(c, x.position[c] - r.position[c], x.velocity[c] - r.velocity[c],
                     r.acceleration[c], &out.s[c]);
    }
    const double phi = x.euler[0], theta = x.euler[1];
    const double sp = std::sin(phi), cp = std::cos(phi);
    const double st = std::sin(theta), ct = std::cos(theta);
    const double uz = cp * ct;
    if (!(uz > 1e-6)) return out;  // upside down or on edge: no meaningful thrust direction
    const double thrust_raw = veh.mass * (veh.gravity + a[2]) / uz;
    out.thrust = Clamp(thrust_raw, 0.0, veh.thrust_max);
    // Desired roll and pitch from the horizontal accelerations (thesis (3.47)/(3.48)).
    const double psi_r = r.yaw;
    out.eta_des[2] = psi_r;
    if (thrust_raw > 1e-9) {
      const double ux = veh.mass * a[0] / thrust_raw, uy = veh.mass * a[1] / thrust_raw;
      out.eta_des[0] = std::asin(Clamp(ux * std::sin(psi_r) - uy * std::cos(psi_r), -1.0, 1.0));
      out.eta_des[1] = std::atan((ux * std::cos(psi_r) + uy * std::sin(psi_r)) / uz);
    }
    // Attitude: eta_dot = T_M^-1 w (ZYX), errors against the desired angles, whose rates come
    // from commit's command filter (the yaw reference's analytically).
    const double p = x.body_rates[0], q = x.body_rates[1], rr = x.body_rates[2];
    const double tt = st / ct;
    const double eta_dot[3] = {p + sp * tt * q + cp * tt * rr, cp * q - sp * rr,
                               (sp * q + cp * rr) / ct};
    const double des_dot3[3] = {des_dot[0], des_dot[1], r.yaw_rate};
    const double des_ddot3[3] = {des_ddot[0], des_ddot[1], r.yaw_acceleration};
    double a_eta[3];
    for (int i = 0; i < 3; ++i) {
      double e = x.euler[i] - out.eta_des[i];
      if (i == 2) e = WrapPi(e);
      a_eta[i] = Channel(3 + i, e, eta_dot[i] - des_dot3[i], des_ddot3[i], &out.s[3 + i]);
    }
    // w_dot_des = T_M a_eta + d(T_M)/dt eta_dot, T_M = [1 0 -st; 0 cp ct sp; 0 -sp ct cp].
    const double pd = eta_dot[0], td = eta_dot[1], yd = eta_dot[2];
    double wd[3];
    wd[0] = a_eta[0] - st * a_eta[2] - ct * td * yd;
    wd[1] = cp * a_eta[1] + ct * sp * a_eta[2] - sp * pd * td +
            (-st * td * sp + ct * cp * pd) * yd;
    wd[2] = -sp * a_eta[1] + ct * cp * a_eta[2] - cp * pd * td +
            (-st * td * cp - ct * sp * pd) * yd;
    // tau = I w_dot_des + w x (I w) (rigid body; the rotors' gyroscopic torque is left to the
    // super-twisting term as a disturbance).
    const double* I = veh.inertia;
    const double gyro[3] = {q * I[2] * rr - rr * I[1] * q, rr * I[0] * p - p * I[2] * rr,
                            p * I[1] * q - q * I[0] * p};
    for (int i = 0; i < 3; ++i) {
      out.torque[i] = Clamp(I[i] * wd[i] + gyro[i], -veh.torque_max[i], veh.torque_max[i]);
    }
    out.valid = thrust_raw > 0.0;
    return out;
  }
};

extern "C" {

int quadsim_law_abi_version(void) { return QUADSIM_LAW_ABI_VERSION; }

const char* quadsim_law_name(void) { return "sta"; }

const quadsim_law_param* quadsim_law_params(size_t* count) {
  *count = kNumParams;
  return kParams;
}

quadsim_law* quadsim_law_create(const quadsim_law_vehicle* vehicle, const char* const* names,
                                const double* values, size_t count, char* error,
                                size_t error_size) {
  if (count != kNumParams) {
    std::snprintf(error, error_size, "expected %zu parameters, got %zu", kNumParams, count);
    return nullptr;
  }
  if (!(vehicle->mass > 0.0) || !(vehicle->inertia[0] > 0.0) || !(vehicle->inertia[1] > 0.0) ||
      !(vehicle->inertia[2] > 0.0)) {
    std::snprintf(error, error_size, "the vehicle needs a positive mass and inertia");
    return nullptr;
  }
  quadsim_law* law = new (std::nothrow) quadsim_law();
  if (law == nullptr) {
    std::snprintf(error, error_size, "out of memory");
    return nullptr;
  }
  law->vehicle = *vehicle;
  // values come in declaration order; look them up by name anyway (the ABI passes both)
  auto get = [&](const char* name) {
    for (size_t i = 0; i < count; ++i) {
      if (std::strcmp(names[i], name) == 0) return values[i];
    }
    return 0.0;
  };
  const char* groups[4] = {"xy", "z", "att", "psi"};
  const int group_of[6] = {0, 0, 1, 2, 2, 3};
  for (int c = 0; c < 6; ++c) {
    char key[32];
    std::snprintf(key, sizeof(key), "lambda_%s", groups[group_of[c]]);
    law->gains.lambda[c] = get(key);
    std::snprintf(key, sizeof(key), "k1_%s", groups[group_of[c]]);
    law->gains.k1[c] = get(key);
    std::snprintf(key, sizeof(key), "k2_%s", groups[group_of[c]]);
    law->gains.k2[c] = get(key);
  }
  law->gains.filter_wn = get("filter_wn");
  quadsim_law_reset(law);
  return law;
}

void quadsim_law_reset(quadsim_law* law) {
  for (double& v : law->v) v = 0.0;
  law->prev_t = NAN;
  law->des_f[0] = law->des_f[1] = 0.0;
  law->des_dot[0] = law->des_dot[1] = 0.0;
  law->des_ddot[0] = law->des_ddot[1] = 0.0;
  law->commits = 0;
}

void quadsim_law_commit(quadsim_law* law, const quadsim_law_state* x,
                        const quadsim_law_reference* r) {
  // With the memory of the previous step: the desired angles and the sliding variables at the
  // start of this step.
  const Eval e = law->Evaluate(*x, *r);
  const double dt = law->commits > 0 ? x->t - law->prev_t : 0.0;
  const double wn = law->gains.filter_wn;
  if (law->commits == 0) {
    for (int i = 0; i < 2; ++i) law->des_f[i] = e.eta_des[i];
  } else if (dt > 0.0) {
    // Command filter x_f'' = wn^2 (y - x_f) - 2 wn x_f' (critically damped), y = the desired
    // angle now, over the step in substeps of at most 0.1/wn (semi-implicit Euler).
    const int n = static_cast<int>(std::ceil(dt * wn / 0.1));
    const double h = dt / n;
    for (int i = 0; i < 2; ++i) {
      for (int k = 0; k < n; ++k) {
        const double acc = wn * wn * (e.eta_des[i] - law->des_f[i]) - 2.0 * wn * law->des_dot[i];
        law->des_dot[i] += h * acc;
        law->des_f[i] += h * law->des_dot[i];
      }
      law->des_ddot[i] = wn * wn * (e.eta_des[i] - law->des_f[i]) - 2.0 * wn * law->des_dot[i];
    }
    // v' = -k2 sign(s), integrated over the step that ended now (explicit Euler).
    for (int c = 0; c < 6; ++c) law->v[c] -= law->gains.k2[c] * Sign(e.s[c]) * dt;
  }
  law->prev_t = x->t;
  ++law->commits;
}

int quadsim_law_compute(const quadsim_law* law, const quadsim_law_state* x,
                        const quadsim_law_reference* r, quadsim_law_output* out) {
  const Eval e = law->Evaluate(*x, *r);
  out->kind = QUADSIM_LAW_WRENCH;
  out->wrench[0] = e.thrust;
  for (int i = 0; i < 3; ++i) {
    out->wrench[1 + i] = e.torque[i];
    out->euler_desired[i] = e.eta_des[i];
  }
  for (int c = 0; c < 6; ++c) out->sliding[c] = e.s[c];
  return e.valid ? 0 : 1;
}

void quadsim_law_destroy(quadsim_law* law) { delete law; }

}  // extern "C"
