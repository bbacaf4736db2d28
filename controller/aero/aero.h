// Aerodynamics on the air-relative velocity, shared by both plants (the MuJoCo plugin's
// mjcb_passive and the analytic plant): body (parasitic) drag, the rotors' H-force and ground
// effect on thrust. Coefficients come from the MJCF (models/README.md); docs/physics.md has
// the equations. Off unless a scenario has an `air` map (the thesis scenarios have none).
#ifndef QUADSIM_CONTROLLER_AERO_AERO_H_
#define QUADSIM_CONTROLLER_AERO_AERO_H_

#include <array>
#include <limits>

#include <Eigen/Dense>

#include "controller/wind/air.h"

namespace quadsim {

struct AeroParams {
  // body drag F_B = -|v_B| C v_B, C = diag(body_drag) in the body frame [N/(m/s)^2], v_B the
  // air-relative velocity of the COM in the body frame
  Eigen::Vector3d body_drag = Eigen::Vector3d::Zero();
  // H-force of rotor i: F_i = -k_h * Omega_i * (in-plane part of the air-relative velocity of
  // the rotor hub), body frame [N/((rad/s)(m/s))], applied at the hub
  double rotor_drag = 0.0;
  // ground effect (Cheeseman-Bennett): rotor thrust times 1/(1 - (R/(4z))^2) at hub height z
  // above the floor; R = rotor_radius [m] (0: off); z clamped to >= R/2 (ratio <= 4/3)
  double rotor_radius = 0.0;
  double floor_z = -std::numeric_limits<double>::infinity();  // m, world z of the floor
};

// T / T_inf at hub height z above the floor for a rotor of radius r (1 when off or far).
double GroundEffectRatio(double r, double z);

struct AeroWrench {
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();   // N, world frame, through the COM
  Eigen::Vector3d torque_B = Eigen::Vector3d::Zero();  // N m, body frame, about the COM
};

class Aerodynamics {
 public:
  // `air` may be null (still air); it must outlive this object.
  Aerodynamics(const AeroParams& p, const AirField* air) : p_(p), air_(air) {}

  // p_W, v_W: COM position and velocity (world); r_WB body-to-world rotation; w_B body rates;
  // rotor_B: hub positions from the COM (body); omega: rotor speeds [rad/s]; thrust: the
  // rotors' thrusts [N] along body z (before ground effect).
  AeroWrench Compute(double t, const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W,
                     const Eigen::Matrix3d& r_WB, const Eigen::Vector3d& w_B,
                     const std::array<Eigen::Vector3d, 4>& rotor_B, const Eigen::Vector4d& omega,
                     const Eigen::Vector4d& thrust) const;

  Eigen::Vector3d Air_W(double t, const Eigen::Vector3d& p_W) const {
    return air_ != nullptr ? air_->Velocity_W(t, p_W) : Eigen::Vector3d::Zero();
  }
  const AeroParams& params() const { return p_; }

 private:
  AeroParams p_;
  const AirField* air_;
};

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_AERO_AERO_H_
