#include "controller/vehicle/battery.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace quadsim {

const std::vector<OcvPoint>& LipoCellOcv() {
  // Chen & Rincon-Mora (2006) V_oc(SoC) at these states of charge, rounded to 0.1 mV (the
  // linear interpolation between them stays within 16 mV of the fit, worst below SoC 0.03).
  static const std::vector<OcvPoint> kTable = {
      {0, 2.6540},    {0.01, 2.9606}, {0.02, 3.1773}, {0.03, 3.3306}, {0.05, 3.5164},
      {0.075, 3.6260}, {0.1, 3.6746},  {0.15, 3.7104}, {0.2, 3.7250},  {0.25, 3.7364},
      {0.3, 3.7477},  {0.35, 3.7597},  {0.4, 3.7729},  {0.45, 3.7873},  {0.5, 3.8034},
      {0.55, 3.8212}, {0.6, 3.8411},   {0.65, 3.8633}, {0.7, 3.8880},   {0.8, 3.9460},
      {0.9, 4.0170},  {0.95, 4.0580},  {1, 4.1029}};
  return kTable;
}

std::string BatteryConfig::Validate() const {
  std::ostringstream err;
  if (cells < 1 || cells > 1000) {
    err << "cells: must be an integer in [1, 1000] (got " << cells << ")";
  } else if (!(std::isfinite(capacity_ah) && capacity_ah > 0.0 && capacity_ah <= 1e6)) {
    err << "capacity: must be in (0, 1e6] Ah (got " << capacity_ah << ")";
  } else if (!(std::isfinite(r_internal) && r_internal >= 0.0 && r_internal <= 1e3)) {
    err << "r_internal: must be in [0, 1000] ohm (got " << r_internal << ")";
  } else if (!(std::isfinite(soc0) && soc0 > 0.0 && soc0 <= 1.0)) {
    err << "soc0: must be in (0, 1] (got " << soc0 << ")";
  } else if (ocv.size() < 2 || ocv.size() > 10000) {
    err << "ocv: needs 2 to 10000 points [soc, V] (got " << ocv.size() << ")";
  } else if (!(std::isfinite(cutoff_volts) && cutoff_volts >= 0.0 && cutoff_volts <= 100.0)) {
    err << "cutoff: must be in [0, 100] V per cell (got " << cutoff_volts << ")";
  } else if (!(std::isfinite(cutoff_soc) && cutoff_soc >= 0.0 && cutoff_soc < soc0)) {
    err << "cutoff_soc: must be in [0, soc0) (got " << cutoff_soc << ")";
  } else {
    for (std::size_t i = 0; i < ocv.size(); ++i) {
      const OcvPoint& p = ocv[i];
      if (!(std::isfinite(p.soc) && p.soc >= 0.0 && p.soc <= 1.0)) {
        err << "ocv: point " << i << ": soc must be in [0, 1] (got " << p.soc << ")";
      } else if (!(std::isfinite(p.volts) && p.volts > 0.0 && p.volts <= 100.0)) {
        err << "ocv: point " << i << ": volts must be in (0, 100] (got " << p.volts << ")";
      } else if (i > 0 && !(p.soc > ocv[i - 1].soc)) {
        err << "ocv: point " << i << ": soc must increase (" << p.soc << " after "
            << ocv[i - 1].soc << ")";
      }
      if (err.tellp() > 0) break;
    }
  }
  return err.str();
}

MotorElectrics MotorElectrics::From(const MotorParams& motor, double j_r) {
  MotorElectrics e;
  e.k_e = motor.a1 / motor.d;
  e.r = motor.a1 / (j_r * motor.d * motor.d);
  return e;
}

Battery::Battery(const BatteryConfig& config, const Airframe& airframe)
    : config_(config), motor_(MotorElectrics::From(airframe.motor, airframe.j_r)) {
  const std::string error = config_.Validate();
  if (!error.empty()) throw std::invalid_argument("battery." + error);
  if (!(airframe.motor.a1 > 0.0 && airframe.motor.d > 0.0 && airframe.j_r > 0.0) ||
      !(std::isfinite(motor_.k_e) && std::isfinite(motor_.r) && motor_.r > 0.0)) {
    throw std::invalid_argument(
        "battery: the motor current needs motor a1 > 0, d > 0 and J_r > 0 (k_e = a1/d, "
        "R_m = a1/(J_r d^2))");
  }
  Reset();
}

double Battery::CellOcv(double soc) const {
  const std::vector<OcvPoint>& t = config_.ocv;
  if (!(soc > t.front().soc)) return t.front().volts;  // also NaN
  if (soc >= t.back().soc) return t.back().volts;
  const auto hi = std::upper_bound(t.begin(), t.end(), soc,
                                   [](double s, const OcvPoint& p) { return s < p.soc; });
  const OcvPoint& b = *hi;
  const OcvPoint& a = *(hi - 1);
  return a.volts + (b.volts - a.volts) * (soc - a.soc) / (b.soc - a.soc);
}

SupplyPoint Battery::Solve(double soc, const Eigen::Vector4d& u,
                           const Eigen::Vector4d& omega) const {
  SupplyPoint out;
  out.soc = soc;
  const double e = config_.cells * CellOcv(soc);
  const double r = config_.r_internal;
  const double rm = motor_.r;
  std::array<double, 4> v_cmd{}, emf{};
  for (int i = 0; i < 4; ++i) {
    v_cmd[i] = std::isfinite(u[i]) ? std::max(u[i], 0.0) : 0.0;
    emf[i] = std::isfinite(omega[i]) ? motor_.k_e * omega[i] : 0.0;
  }
  // Electrical power [W] of the motors at terminal voltage v.
  auto power = [&](double v) {
    double p = 0.0;
    for (int i = 0; i < 4; ++i) {
      const double vi = std::min(v_cmd[i], v);
      p += std::max(vi * (vi - emf[i]), 0.0) / rm;
    }
    return p;
  };
  double v = e;
  if (r > 0.0 && power(e) > 0.0) {
    // Breakpoints of the pieces: where a motor starts or stops being limited by v (u_i) and
    // where a limited motor's power changes sign (its back-EMF).
    std::vector<double> cuts = {0.0, e};
    for (int i = 0; i < 4; ++i) {
      if (v_cmd[i] > 0.0 && v_cmd[i] < e) cuts.push_back(v_cmd[i]);
      if (emf[i] > 0.0 && emf[i] < e) cuts.push_back(emf[i]);
    }
    std::sort(cuts.begin(), cuts.end());
    bool found = false;
    for (std::size_t k = cuts.size() - 1; k > 0 && !found; --k) {
      const double lo = cuts[k - 1], hi = cuts[k];
      if (!(hi > lo)) continue;
      const double mid = 0.5 * (lo + hi);
      // h(v) = a v^2 + b v + c on this piece
      double a = 1.0, b = -e, c = 0.0;
      for (int i = 0; i < 4; ++i) {
        if (v_cmd[i] > mid) {  // limited: V_i = v
          if (mid > emf[i]) {
            a += r / rm;
            b -= r * emf[i] / rm;
          }
        } else {
          c += r * std::max(v_cmd[i] * (v_cmd[i] - emf[i]), 0.0) / rm;
        }
      }
      const double disc = b * b - 4.0 * a * c;
      if (disc < 0.0) continue;
      const double q = -0.5 * (b - std::sqrt(disc));  // b < 0: no cancellation
      const double roots[2] = {q / a, q != 0.0 ? c / q : 0.0};  // larger first
      const double slack = 1e-12 * e;
      for (double root : roots) {
        if (root >= lo - slack && root <= hi + slack) {
          v = std::clamp(root, lo, hi);
          found = true;
          break;
        }
      }
    }
    // h(e) = R P(e) > 0 and h(v) < 0 just above 0, and h is continuous: some piece holds the
    // root. Should round-off ever hide it, 0 V (a depleted pack) is reported, not a guess.
    if (!found) v = 0.0;
  }
  out.voltage = std::max(v, 0.0);
  out.current = out.voltage > 0.0 ? power(out.voltage) / out.voltage : 0.0;
  return out;
}

void Battery::Reset() {
  soc_ = config_.soc0;
  start_ = SupplyPoint{soc_, config_.cells * CellOcv(soc_), 0.0};
}

void Battery::Step(const Eigen::Vector4d& u, const Eigen::Vector4d& omega, double dt) {
  start_ = Solve(soc_, u, omega);
  soc_ = SocAfter(soc_, start_.current, dt);
}

bool Battery::Depleted(std::string* reason) const {
  std::ostringstream os;
  if (start_.soc <= 0.0) {
    os << "battery empty (SoC " << start_.soc << ")";
  } else if (config_.cutoff_soc > 0.0) {
    if (start_.soc >= config_.cutoff_soc) return false;
    os << "battery SoC " << start_.soc << " below the cutoff " << config_.cutoff_soc;
  } else {
    const double cut = config_.cells * config_.cutoff_volts;
    if (start_.voltage >= cut) return false;
    os << "battery terminal voltage " << start_.voltage << " V below the cutoff " << cut << " V ("
       << config_.cutoff_volts << " V per cell) at " << start_.current << " A";
  }
  *reason = os.str();
  return true;
}

}  // namespace quadsim
