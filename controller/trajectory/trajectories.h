// The shipped reference trajectories (thesis §5.3) and a factory by name.
//
// All have psi_des = 0 (parameter `psi`, constant) and analytic first and second derivatives.
// Parameters (flat string map, SI units; defaults are the thesis's):
//   setpoint:  x, y, z [m] (2, 2, 4), psi [rad] (0)
//   circle:    cx, cy [m] (0, 0.5), radius [m] (0.5), period [s] (40), z [m] (3), phase [rad] (0),
//              psi (0)          p = (cx + r cos(wt + phase), cy + r sin(wt + phase), z), w = 2pi/T
//   eight:     ax [m] (1), ay [m] (0.5), omega [rad/s] (1), cx, cy [m] (0, 0), z [m] (2), psi (0)
//              p = (cx + ax cos(wt), cy + ay sin(2wt), z)
//   helix:     scale [m] (1), omega [rad/s] (0.05), climb [m/s] (0.3), z0 [m] (0), psi (0)
//              p = scale (c - c^3, s - s^3) with c = cos(wt), s = sin(wt); z = z0 + climb t
//   waypoints: points "t x y z; t x y z; ..." (times increasing, s and m; at least one), psi (0);
//              minimum-jerk segments (zero velocity and acceleration at every waypoint), held
//              before the first and after the last time.
#ifndef QUADSIM_CONTROLLER_TRAJECTORIES_H_
#define QUADSIM_CONTROLLER_TRAJECTORIES_H_

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "controller/trajectory/trajectory.h"

namespace quadsim {

class SetPointTrajectory : public Trajectory {
 public:
  explicit SetPointTrajectory(const Eigen::Vector3d& p = Eigen::Vector3d(2, 2, 4),
                              double psi = 0.0);
  Reference At(double t) const override;
  std::string Name() const override { return "setpoint"; }
  bool IsStep() const override { return true; }

 private:
  Eigen::Vector3d p_;
  double psi_;
};

class CircleTrajectory : public Trajectory {
 public:
  CircleTrajectory(const Eigen::Vector2d& centre = Eigen::Vector2d(0, 0.5), double radius = 0.5,
                   double period = 40.0, double z = 3.0, double phase = 0.0, double psi = 0.0);
  Reference At(double t) const override;
  std::string Name() const override { return "circle"; }

 private:
  Eigen::Vector2d centre_;
  double radius_, omega_, z_, phase_, psi_;
};

class EightTrajectory : public Trajectory {
 public:
  EightTrajectory(double ax = 1.0, double ay = 0.5, double omega = 1.0,
                  const Eigen::Vector2d& centre = Eigen::Vector2d::Zero(), double z = 2.0,
                  double psi = 0.0);
  Reference At(double t) const override;
  std::string Name() const override { return "eight"; }

 private:
  double ax_, ay_, omega_;
  Eigen::Vector2d centre_;
  double z_, psi_;
};

class HelixTrajectory : public Trajectory {
 public:
  HelixTrajectory(double scale = 1.0, double omega = 0.05, double climb = 0.3, double z0 = 0.0,
                  double psi = 0.0);
  Reference At(double t) const override;
  std::string Name() const override { return "helix"; }

 private:
  double scale_, omega_, climb_, z0_, psi_;
};

struct Waypoint {
  double t = 0.0;                               // s
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  // m
};

class WaypointTrajectory : public Trajectory {
 public:
  // Waypoints with strictly increasing times (checked by MakeTrajectory; here assumed).
  explicit WaypointTrajectory(std::vector<Waypoint> points, double psi = 0.0);
  Reference At(double t) const override;
  std::string Name() const override { return "waypoints"; }

 private:
  std::vector<Waypoint> points_;
  double psi_;
};

// Builds a trajectory by name with parameters (see the file comment). Unset parameters keep
// the thesis defaults. On error returns null and sets *error naming the parameter, e.g.
// "trajectory circle: parameter 'period' must be > 0 (got -1)" or "unknown parameter 'radus'".
std::unique_ptr<Trajectory> MakeTrajectory(const std::string& type,
                                           const std::map<std::string, std::string>& params,
                                           std::string* error);

// The names MakeTrajectory accepts.
std::vector<std::string> TrajectoryTypes();

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_TRAJECTORIES_H_
