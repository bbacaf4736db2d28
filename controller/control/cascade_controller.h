// BSMC (thesis chapter 4 with the docs/control.md corrections) and the SMC and BSC baselines.
//
// All three share one cascade: per channel i in (x, y, z, phi, theta, psi) the law turns the
// error e_i = y_i - r_i, its rate and the reference's second derivative into a commanded
// acceleration a_i (see Gains for the families):
//   bsmc: delta = (k + c) e + e_dot;  a = r_ddot - (k + c) e_dot - h delta - mu sw(delta)
//         (this is (4.52) with u~_x = x_dot_des - c_x e_x, and G_R = eta_ddot_des -
//          (K_R + C_R) E1_dot - H_R delta_R - beta_R of docs/control.md; on the plant it gives
//          delta_dot = -h delta - mu sw(delta))
//   smc:  s = e_dot + lambda e;       a = r_ddot - lambda e_dot - k sw(s)
//   bsc:  e2 = e_dot + c1 e;          a = r_ddot - c1 e_dot - e - c2 e2
// Then
//   T = m (g + a_z) / u_z, u_z = cos(phi) cos(theta)                                 (4.52)
//   U_x = m a_x / T, U_y = m a_y / T  (T before the clamp)                           (4.52)
//   phi_des, theta_des from (3.47)/(3.48) (psi_des unless options.psi_from_reference == false)
//   eta_dot_des, eta_ddot_des: differentiator of (phi_des, theta_des); psi_des' from the
//   reference; eta_dot = T_M^-1 w_B; a_eta from the attitude channels
//   U_2 = B^-1 [T_M (a_eta - d(T_M^-1)/dt w_B) - A]                                   (4.35)
//   T, U_2 clamped to (4.53).
// Invalid (valid = false, output still finite): a non-finite input (all outputs zero);
// u_z <= 1e-6 or cos(theta) ~ 0 (level attitude requested, torques zero); the unclamped T <= 0.
// For T <= 0, U_x = m a_x / T is still evaluated with the negative T (option negative_thrust =
// divide, the default: the thesis's numbers of docs/reproduction.md are reproduced only this way; the thrust
// itself is clamped to 0) unless |T| < 1e-9 N or negative_thrust = level, where the fallback is
// phi_des = theta_des = 0. The desired-angle differentiator is not advanced on a fallback.
#ifndef QUADSIM_CONTROLLER_CASCADE_CONTROLLER_H_
#define QUADSIM_CONTROLLER_CASCADE_CONTROLLER_H_

#include <memory>
#include <string>

#include <Eigen/Dense>

#include "controller/vehicle/airframe.h"
#include "controller/control/controller.h"
#include "controller/control/desired_angles.h"
#include "controller/control/gains.h"
#include "controller/vehicle/state.h"
#include "controller/trajectory/trajectory.h"

namespace quadsim {

class CascadeController : public Controller {
 public:
  // `airframe` is the model the controller believes; gains.law() selects the law.
  CascadeController(const Airframe& airframe, const Gains& gains);

  std::string Name() const override { return ToString(gains_.law()); }
  void Reset() override;
  ControlOutput Compute(double t, const State& x, const Reference& r,
                        const Eigen::Vector4d& omega) const override;
  void CommitStep(double t, const State& x, const Reference& r,
                  const Eigen::Vector4d& omega) override;

  const Gains& gains() const { return gains_; }
  // Replaces the gains (and the differentiator options); call Reset before the next flight.
  void set_gains(const Gains& gains);
  const Airframe& airframe() const { return airframe_; }

  // Commanded acceleration of one channel (the law above), with *sliding the law's surface.
  double ChannelAccel(int channel, double e, double e_dot, double r_ddot, double* sliding) const;

 private:
  struct Translational {
    bool valid = false;      // T > 0 and angles finite
    bool angles_ok = false;  // desired angles computed (finite)
    double thrust_raw = 0.0;  // N, before the clamp
    DesiredAngles angles;
    Eigen::Vector3d sliding = Eigen::Vector3d::Zero();
  };
  // u_z = cos(phi) cos(theta) of the state (passed in: Compute has the trig already).
  Translational ComputeTranslational(const State& x, const Reference& r, double u_z) const;

  // ComputeTranslational of the last CommitStep, with its inputs: the Compute that follows (the
  // first stage of the step) has the same state and reference, and then reuses it. A pure
  // function of (x, r, u_z) and the gains, so reusing it on bitwise-equal inputs is exact.
  struct TranslationalMemo {
    bool valid = false;
    State x;
    Reference r;
    double u_z = 0.0;
    Translational tr;
    // sin, cos of phi and theta and tan(theta) of x.euler (the same libm calls Compute makes on
    // the same bits, so the first stage's Compute reuses them exactly)
    double sp = 0.0, cp = 1.0, st = 0.0, ct = 1.0, tt = 0.0;
  };
  const Translational& Translation(const State& x, const Reference& r, double u_z,
                                   Translational* scratch) const;

  Airframe airframe_;
  Gains gains_;
  DesiredAngleDifferentiator differentiator_;
  TranslationalMemo memo_;
};

// Builds the controller of gains.law() with those gains. Returns null and sets *error naming the
// offending gain or airframe parameter when they do not validate.
std::unique_ptr<CascadeController> MakeController(const Gains& gains, const Airframe& airframe,
                                                  std::string* error);

// Builds "bsmc" | "smc" | "bsc" with that law's defaults overridden by `params` (gain names and
// options of controller/control/gains.h). Returns null and sets *error naming the key on bad input.
std::unique_ptr<CascadeController> MakeController(const std::string& name,
                                                  const Airframe& airframe,
                                                  const std::map<std::string, std::string>& params,
                                                  std::string* error);

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_CASCADE_CONTROLLER_H_
