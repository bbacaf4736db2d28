// Airframe::Validate is scale-free: the same verdict for an airframe and for the same airframe
// scaled by 1e-3 and 1e3 in every length and mass (the similarity law is derived in
// controller/vehicle/airframe.cc above Validate).
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "controller/vehicle/airframe.h"

namespace quadsim {
namespace {

// Every length and every mass times s, time and gravity kept: K_T ~ s, K_D ~ s^2, inertia and
// J_r ~ s^3; Omega_max and the motor constants unchanged.
Airframe Scaled(Airframe a, double s) {
  a.mass *= s;
  a.inertia *= s * s * s;
  a.arm_length *= s;
  for (Rotor& r : a.rotors) r.p_B *= s;
  a.k_t *= s;
  a.k_d *= s * s;
  a.j_r *= s * s * s;
  return a;
}

// The Crazyflie 2.x-class micro quadrotor of models/crazyflie.xml (30 g, X layout, 43 mm arm).
Airframe Micro() {
  Airframe a = Airframe::ThesisX();
  a.mass = 0.030;
  a.inertia = Eigen::Vector3d(1.657e-5, 1.666e-5, 2.926e-5);
  a.arm_length = 0.043;
  const double c = 0.043 / std::sqrt(2.0);
  a.rotors[0].p_B = Eigen::Vector3d(c, -c, 0);
  a.rotors[1].p_B = Eigen::Vector3d(-c, -c, 0);
  a.rotors[2].p_B = Eigen::Vector3d(-c, c, 0);
  a.rotors[3].p_B = Eigen::Vector3d(c, c, 0);
  a.k_t = 2.3e-8;
  a.k_d = 7.8e-10;
  a.j_r = 1.0e-8;
  a.omega_max = 2500.0;
  return a;
}

struct Case {
  std::string name;
  Airframe airframe;
  bool valid;       // Validate() == ""
  bool can_hover;   // HoverWarning() == ""
};

std::vector<Case> Cases() {
  std::vector<Case> cases;
  cases.push_back({"thesis plus", Airframe::Thesis(), true, true});
  cases.push_back({"thesis X", Airframe::ThesisX(), true, true});
  cases.push_back({"micro", Micro(), true, true});
  Airframe collinear = Airframe::Thesis();  // all rotors on the x axis: no roll authority
  collinear.rotors[1].p_B = Eigen::Vector3d(0.25, 0, 0);
  collinear.rotors[3].p_B = Eigen::Vector3d(-0.25, 0, 0);
  cases.push_back({"collinear rotors", collinear, false, true});
  Airframe same_spin = Airframe::Thesis();  // all yaw reactions alike: no yaw authority
  for (Rotor& r : same_spin.rotors) r.yaw_sign = 1.0;
  cases.push_back({"one spin direction", same_spin, false, true});
  Airframe flat = Airframe::Thesis();  // I_zz > I_xx + I_yy: no rigid body has it
  flat.inertia = Eigen::Vector3d(1e-3, 1e-3, 3e-3);
  cases.push_back({"triangle inequality", flat, false, true});
  Airframe heavy = Micro();  // the 1.5 kg airframe on micro rotors: 0.58 N of thrust
  heavy.mass = 1.5;
  cases.push_back({"micro rotors at 1.5 kg", heavy, true, false});
  return cases;
}

// GIVEN valid and invalid airframes from 30 g to 1.5 kg WHEN scaled by 1e-3 and 1e3 THEN
// Validate and HoverWarning give the same verdict as unscaled, and the normalised mixer's
// condition number (when not singular) and the thrust-to-weight ratio agree to 1e-9 relative (they are invariant
// under the similarity; only round-off of the scaling differs). The absolute determinant of the
// old check (|det| < 1e-30) goes as K_T^3 l^2 K_D ~ s^7 and is about 2e-35 for the micro vehicle
// itself, which it refused: that case is the regression test of issue 14.
TEST(AirframeTest, ValidationIsScaleFree) {
  for (const Case& c : Cases()) {
    for (double s : {1.0, 1e-3, 1e3}) {
      SCOPED_TRACE(c.name + " scaled by " + std::to_string(s));
      const Airframe a = Scaled(c.airframe, s);
      EXPECT_EQ(a.Validate().empty(), c.valid) << a.Validate();
      EXPECT_EQ(a.HoverWarning().empty(), c.can_hover) << a.HoverWarning();
      const double cond0 = c.airframe.MixerConditionNumber(), cond = a.MixerConditionNumber();
      if (cond0 <= kMaxMixerCondition) {
        EXPECT_NEAR(cond / cond0, 1.0, 1e-9);
      } else {  // singular: only round-off decides how large (1e16 or infinite)
        EXPECT_FALSE(cond <= kMaxMixerCondition);
      }
      EXPECT_NEAR(a.ThrustToWeight() / c.airframe.ThrustToWeight(), 1.0, 1e-9);
    }
  }
}

// GIVEN the plus and X layouts WHEN their normalised mixer is conditioned THEN sqrt(2) (rows
// orthogonal with norms 2, sqrt(2), sqrt(2), 2), 1e-12 round-off.
TEST(AirframeTest, PlusAndXMixersHaveConditionRootTwo) {
  EXPECT_NEAR(Airframe::Thesis().MixerConditionNumber(), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(Airframe::ThesisX().MixerConditionNumber(), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(Micro().MixerConditionNumber(), std::sqrt(2.0), 1e-12);
}

// GIVEN the thesis vehicle THEN T/W = 4 K_T Omega_max^2 / (m g) = 188.5 / 14.715 = 12.81
// (models/README.md's derived limits), and the 1.5 kg on micro rotors 0.0391: 4 x 2.3e-8
// x 2500^2 = 0.575 N over 14.715 N. In bldc mode with a supply below the steady voltage at
// Omega_max the speed limit is the steady speed at V_max (closed form of (3.42) at rest).
TEST(AirframeTest, ThrustToWeightAndTheBldcSpeedLimit) {
  Airframe a = Airframe::Thesis();
  EXPECT_NEAR(a.ThrustToWeight(), 4 * 2.9842e-5 * std::pow(400 * M_PI, 2) / (1.5 * 9.81), 1e-12);
  EXPECT_NEAR(a.ThrustToWeight(), 12.81, 0.005);
  Airframe m = Micro();
  m.mass = 1.5;
  EXPECT_NEAR(m.ThrustToWeight(), 0.575 / 14.715, 1e-12);
  a.mode = ActuationMode::kBldc;
  EXPECT_DOUBLE_EQ(a.MaxSteadyRotorSpeed(), a.omega_max);  // v_max unset: V at omega_max
  a.motor.v_max = a.motor.SteadyVoltage(600.0);
  EXPECT_NEAR(a.MaxSteadyRotorSpeed(), 600.0, 1e-9);
}

}  // namespace
}  // namespace quadsim
