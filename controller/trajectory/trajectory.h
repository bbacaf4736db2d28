// Reference trajectories with analytic first and second derivatives (thesis §5.3).
#ifndef QUADSIM_CONTROLLER_TRAJECTORY_H_
#define QUADSIM_CONTROLLER_TRAJECTORY_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace quadsim {

// Desired flat outputs at one instant. World frame, SI units.
struct Reference {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  // m/s
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  // m/s^2
  double psi = 0.0, psi_dot = 0.0, psi_ddot = 0.0;  // rad, rad/s, rad/s^2
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  virtual Reference At(double t) const = 0;
  // "setpoint", "circle", "eight", "helix", "waypoints".
  virtual std::string Name() const = 0;
  // True for set-point (step-like) references, where rise/settling/overshoot apply.
  virtual bool IsStep() const { return false; }
};

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_TRAJECTORY_H_
