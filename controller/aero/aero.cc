// Aerodynamic terms (controller/aero/aero.h).
#include "controller/aero/aero.h"

#include <algorithm>
#include <cmath>

namespace quadsim {

double GroundEffectRatio(double r, double z) {
  if (!(r > 0.0) || !std::isfinite(z)) return 1.0;
  const double h = std::max(z, 0.5 * r);
  const double q = r / (4.0 * h);
  return 1.0 / (1.0 - q * q);
}

AeroWrench Aerodynamics::Compute(double t, const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W,
                                 const Eigen::Matrix3d& r_WB, const Eigen::Vector3d& w_B,
                                 const std::array<Eigen::Vector3d, 4>& rotor_B,
                                 const Eigen::Vector4d& omega,
                                 const Eigen::Vector4d& thrust) const {
  AeroWrench out;
  const Eigen::Vector3d v_rel_B = r_WB.transpose() * (v_W - Air_W(t, p_W));
  // body drag through the COM: the quadratic law -|v| C v, C = diag(c) in the body frame (along
  // the airspeed when c is isotropic; RotorPy's form), not -c_i |v_i| v_i per axis
  Eigen::Vector3d f_B = -v_rel_B.norm() * p_.body_drag.cwiseProduct(v_rel_B);
  Eigen::Vector3d tau_B = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector3d f_i = Eigen::Vector3d::Zero();
    if (p_.rotor_drag != 0.0) {
      const Eigen::Vector3d v_hub = v_rel_B + w_B.cross(rotor_B[i]);
      f_i += -p_.rotor_drag * omega[i] * Eigen::Vector3d(v_hub.x(), v_hub.y(), 0.0);
    }
    if (p_.rotor_radius > 0.0) {
      const double z = p_W.z() + (r_WB * rotor_B[i]).z() - p_.floor_z;
      f_i.z() += (GroundEffectRatio(p_.rotor_radius, z) - 1.0) * thrust[i];
    }
    f_B += f_i;
    tau_B += rotor_B[i].cross(f_i);
  }
  out.force_W = r_WB * f_B;
  out.torque_B = tau_B;
  return out;
}

}  // namespace quadsim
