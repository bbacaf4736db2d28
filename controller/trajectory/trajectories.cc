#include "controller/trajectory/trajectories.h"

#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

namespace quadsim {

SetPointTrajectory::SetPointTrajectory(const Eigen::Vector3d& p, double psi) : p_(p), psi_(psi) {}

Reference SetPointTrajectory::At(double /*t*/) const {
  Reference r;
  r.p = p_;
  r.psi = psi_;
  return r;
}

CircleTrajectory::CircleTrajectory(const Eigen::Vector2d& centre, double radius, double period,
                                   double z, double phase, double psi)
    : centre_(centre), radius_(radius), omega_(2.0 * M_PI / period), z_(z), phase_(phase),
      psi_(psi) {}

Reference CircleTrajectory::At(double t) const {
  Reference r;
  const double a = omega_ * t + phase_, c = std::cos(a), s = std::sin(a);
  const double w = omega_, rr = radius_;
  r.p << centre_.x() + rr * c, centre_.y() + rr * s, z_;
  r.v << -rr * w * s, rr * w * c, 0.0;
  r.a << -rr * w * w * c, -rr * w * w * s, 0.0;
  r.psi = psi_;
  return r;
}

EightTrajectory::EightTrajectory(double ax, double ay, double omega, const Eigen::Vector2d& centre,
                                 double z, double psi)
    : ax_(ax), ay_(ay), omega_(omega), centre_(centre), z_(z), psi_(psi) {}

Reference EightTrajectory::At(double t) const {
  Reference r;
  const double w = omega_;
  const double c1 = std::cos(w * t), s1 = std::sin(w * t);
  const double c2 = std::cos(2.0 * w * t), s2 = std::sin(2.0 * w * t);
  r.p << centre_.x() + ax_ * c1, centre_.y() + ay_ * s2, z_;
  r.v << -ax_ * w * s1, 2.0 * ay_ * w * c2, 0.0;
  r.a << -ax_ * w * w * c1, -4.0 * ay_ * w * w * s2, 0.0;
  r.psi = psi_;
  return r;
}

HelixTrajectory::HelixTrajectory(double scale, double omega, double climb, double z0, double psi)
    : scale_(scale), omega_(omega), climb_(climb), z0_(z0), psi_(psi) {}

Reference HelixTrajectory::At(double t) const {
  Reference r;
  const double w = omega_, k = scale_;
  const double c = std::cos(w * t), s = std::sin(w * t);
  // x = c - c^3: x' = -w s + 3 w c^2 s, x'' = -w^2 c + 3 w^2 (2 c (-s) s + c^2 c)
  //                                          = -w^2 c + 3 w^2 (c^3 - 2 c s^2)
  // y = s - s^3: y' = w c - 3 w s^2 c, y'' = -w^2 s - 3 w^2 (2 s c^2 - s^3)
  r.p << k * (c - c * c * c), k * (s - s * s * s), z0_ + climb_ * t;
  r.v << k * (-w * s + 3.0 * w * c * c * s), k * (w * c - 3.0 * w * s * s * c), climb_;
  r.a << k * (-w * w * c + 3.0 * w * w * (c * c * c - 2.0 * c * s * s)),
      k * (-w * w * s - 3.0 * w * w * (2.0 * s * c * c - s * s * s)), 0.0;
  r.psi = psi_;
  return r;
}

WaypointTrajectory::WaypointTrajectory(std::vector<Waypoint> points, double psi)
    : points_(std::move(points)), psi_(psi) {}

Reference WaypointTrajectory::At(double t) const {
  Reference r;
  r.psi = psi_;
  if (points_.empty()) return r;
  if (t <= points_.front().t) {
    r.p = points_.front().p;
    return r;
  }
  if (t >= points_.back().t) {
    r.p = points_.back().p;
    return r;
  }
  size_t i = 0;
  while (i + 1 < points_.size() && points_[i + 1].t <= t) ++i;
  const Waypoint& a = points_[i];
  const Waypoint& b = points_[i + 1];
  const double d = b.t - a.t, tau = (t - a.t) / d;
  // minimum jerk: s = 10 tau^3 - 15 tau^4 + 6 tau^5
  const double t2 = tau * tau, t3 = t2 * tau, t4 = t3 * tau, t5 = t4 * tau;
  const double s = 10 * t3 - 15 * t4 + 6 * t5;
  const double sd = (30 * t2 - 60 * t3 + 30 * t4) / d;
  const double sdd = (60 * tau - 180 * t2 + 120 * t3) / (d * d);
  const Eigen::Vector3d dp = b.p - a.p;
  r.p = a.p + s * dp;
  r.v = sd * dp;
  r.a = sdd * dp;
  return r;
}

namespace {

class ParamReader {
 public:
  ParamReader(const std::string& type, const std::map<std::string, std::string>& params,
              std::string* error)
      : type_(type), params_(params), error_(error) {}

  // Reads a number if present; checks the condition; returns false on error.
  bool Get(const std::string& key, double* v, const char* cond = nullptr) {
    used_.insert(key);
    auto it = params_.find(key);
    if (it == params_.end()) return true;
    char* end = nullptr;
    const double x = std::strtod(it->second.c_str(), &end);
    while (end != nullptr && (*end == ' ' || *end == '\t')) ++end;
    if (it->second.empty() || end == nullptr || *end != '\0' || !std::isfinite(x)) {
      return Fail(key, "must be a finite number (got '" + it->second + "')");
    }
    if (cond != nullptr && std::string(cond) == ">0" && !(x > 0.0)) {
      return Fail(key, "must be > 0 (got " + it->second + ")");
    }
    *v = x;
    return true;
  }
  bool GetString(const std::string& key, std::string* v) {
    used_.insert(key);
    auto it = params_.find(key);
    if (it != params_.end()) *v = it->second;
    return it != params_.end();
  }
  bool Fail(const std::string& key, const std::string& what) {
    *error_ = "trajectory " + type_ + ": parameter '" + key + "' " + what;
    return false;
  }
  // Rejects keys nobody read.
  bool CheckUnknown() {
    for (const auto& [k, v] : params_) {
      if (k == "type") continue;
      if (used_.count(k) == 0) {
        std::string known;
        for (const std::string& u : used_) known += (known.empty() ? "" : ", ") + u;
        *error_ = "trajectory " + type_ + ": unknown parameter '" + k + "' (known: " + known + ")";
        return false;
      }
    }
    return true;
  }

 private:
  std::string type_;
  const std::map<std::string, std::string>& params_;
  std::string* error_;
  std::set<std::string> used_;
};

}  // namespace

std::vector<std::string> TrajectoryTypes() {
  return {"setpoint", "circle", "eight", "helix", "waypoints"};
}

std::unique_ptr<Trajectory> MakeTrajectory(const std::string& type,
                                           const std::map<std::string, std::string>& params,
                                           std::string* error) {
  ParamReader p(type, params, error);
  double psi = 0.0;
  if (!p.Get("psi", &psi)) return nullptr;
  std::unique_ptr<Trajectory> out;
  if (type == "setpoint") {
    double x = 2, y = 2, z = 4;
    if (!p.Get("x", &x) || !p.Get("y", &y) || !p.Get("z", &z)) return nullptr;
    out = std::make_unique<SetPointTrajectory>(Eigen::Vector3d(x, y, z), psi);
  } else if (type == "circle") {
    double cx = 0, cy = 0.5, radius = 0.5, period = 40, z = 3, phase = 0;
    if (!p.Get("cx", &cx) || !p.Get("cy", &cy) || !p.Get("radius", &radius, ">0") ||
        !p.Get("period", &period, ">0") || !p.Get("z", &z) || !p.Get("phase", &phase)) {
      return nullptr;
    }
    out = std::make_unique<CircleTrajectory>(Eigen::Vector2d(cx, cy), radius, period, z, phase,
                                             psi);
  } else if (type == "eight") {
    double ax = 1, ay = 0.5, omega = 1, cx = 0, cy = 0, z = 2;
    if (!p.Get("ax", &ax) || !p.Get("ay", &ay) || !p.Get("omega", &omega, ">0") ||
        !p.Get("cx", &cx) || !p.Get("cy", &cy) || !p.Get("z", &z)) {
      return nullptr;
    }
    out = std::make_unique<EightTrajectory>(ax, ay, omega, Eigen::Vector2d(cx, cy), z, psi);
  } else if (type == "helix") {
    double scale = 1, omega = 0.05, climb = 0.3, z0 = 0;
    if (!p.Get("scale", &scale) || !p.Get("omega", &omega, ">0") || !p.Get("climb", &climb) ||
        !p.Get("z0", &z0)) {
      return nullptr;
    }
    out = std::make_unique<HelixTrajectory>(scale, omega, climb, z0, psi);
  } else if (type == "waypoints") {
    std::string text;
    if (!p.GetString("points", &text)) {
      p.Fail("points", "is required (\"t x y z; t x y z; ...\")");
      return nullptr;
    }
    std::vector<Waypoint> pts;
    std::stringstream all(text);
    std::string item;
    int index = 0;
    while (std::getline(all, item, ';')) {
      if (item.find_first_not_of(" \t\r\n") == std::string::npos) continue;
      std::istringstream in(item);
      Waypoint w;
      std::string extra;
      if (!(in >> w.t >> w.p.x() >> w.p.y() >> w.p.z()) || (in >> extra)) {
        p.Fail("points", "entry " + std::to_string(index) + " '" + item +
                             "' is not four numbers 't x y z'");
        return nullptr;
      }
      if (!pts.empty() && !(w.t > pts.back().t)) {
        p.Fail("points", "times must increase strictly (entry " + std::to_string(index) + ")");
        return nullptr;
      }
      pts.push_back(w);
      ++index;
    }
    if (pts.empty()) {
      p.Fail("points", "needs at least one waypoint");
      return nullptr;
    }
    out = std::make_unique<WaypointTrajectory>(std::move(pts), psi);
  } else {
    *error = "trajectory: unknown type '" + type + "' (setpoint, circle, eight, helix, waypoints)";
    return nullptr;
  }
  if (!p.CheckUnknown()) return nullptr;
  return out;
}

}  // namespace quadsim
