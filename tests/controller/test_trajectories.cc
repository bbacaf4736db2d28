// Reference trajectories (thesis §5.3 and the waypoint path): the formulas of the thesis, and
// analytic first and second derivatives against central finite differences.
#include <cmath>
#include <map>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "controller/trajectory/trajectories.h"

namespace quadsim {
namespace {

using Params = std::map<std::string, std::string>;

std::unique_ptr<Trajectory> Make(const std::string& type, const Params& p = {}) {
  std::string error;
  std::unique_ptr<Trajectory> t = MakeTrajectory(type, p, &error);
  EXPECT_TRUE(t) << error;
  return t;
}

// Central differences with step h: error h^2/6 |p'''| (truncation) + eps |p| / h (round-off).
// With h = 1e-4 and |p'''| <= 8 m/s^3 (the eight's y: 0.5 * 2^3) the truncation is 1.3e-8; the
// round-off 2e-16 * 4 / 1e-4 = 1e-11. Tolerance 1e-7 (m/s, m/s^2).
void ExpectDerivativesMatch(const Trajectory& traj, double t0, double t1, double tol = 1e-7) {
  SCOPED_TRACE(traj.Name());
  const double h = 1e-4;
  for (double t = t0; t <= t1; t += (t1 - t0) / 397.0) {
    const Reference r = traj.At(t), rp = traj.At(t + h), rm = traj.At(t - h);
    const Eigen::Vector3d v_fd = (rp.p - rm.p) / (2 * h);
    const Eigen::Vector3d a_fd = (rp.v - rm.v) / (2 * h);
    ASSERT_LE((r.v - v_fd).cwiseAbs().maxCoeff(), tol) << "t=" << t;
    ASSERT_LE((r.a - a_fd).cwiseAbs().maxCoeff(), tol) << "t=" << t;
    ASSERT_NEAR(r.psi_dot, (rp.psi - rm.psi) / (2 * h), tol);
  }
}

TEST(Trajectories, DerivativesMatchFiniteDifferences) {
  ExpectDerivativesMatch(*Make("setpoint"), 0.0, 20.0);
  ExpectDerivativesMatch(*Make("circle"), 0.0, 50.0);
  ExpectDerivativesMatch(*Make("eight"), 0.0, 20.0);
  ExpectDerivativesMatch(*Make("helix"), 0.0, 200.0);
  ExpectDerivativesMatch(*Make("circle", {{"radius", "2"}, {"period", "7"}, {"phase", "1"}}),
                         0.0, 20.0);
  ExpectDerivativesMatch(*Make("helix", {{"scale", "3"}, {"omega", "0.7"}}), 0.0, 20.0);
}

TEST(Trajectories, ThesisFormulas) {
  // §5.3.1 .. §5.3.4, the defaults of the factory (psi_des = 0 everywhere)
  const auto sp = Make("setpoint");
  const auto ci = Make("circle");
  const auto ei = Make("eight");
  const auto he = Make("helix");
  EXPECT_TRUE(sp->IsStep());
  EXPECT_FALSE(ci->IsStep());
  for (double t : {0.0, 0.37, 5.0, 13.3, 20.0, 49.9}) {
    EXPECT_EQ(sp->At(t).p, Eigen::Vector3d(2, 2, 4));
    const double pi = 3.14159265358979323846;
    // round-off of one trig call and a product: 1e-15
    EXPECT_LE((ci->At(t).p - Eigen::Vector3d(0.5 * std::cos(pi * t / 20),
                                             0.5 * std::sin(pi * t / 20) + 0.5, 3))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-15);
    EXPECT_LE((ei->At(t).p - Eigen::Vector3d(std::cos(t), 0.5 * std::sin(2 * t), 2))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-15);
    const double c = std::cos(0.05 * t), s = std::sin(0.05 * t);
    EXPECT_LE((he->At(t).p - Eigen::Vector3d(c - c * c * c, s - s * s * s, 0.3 * t))
                  .cwiseAbs()
                  .maxCoeff(),
              1e-15);
    for (const Trajectory* tr : {sp.get(), ci.get(), ei.get(), he.get()}) {
      EXPECT_EQ(tr->At(t).psi, 0.0);
    }
  }
}

TEST(Trajectories, WaypointsAreMinimumJerkRestToRest) {
  // GIVEN three waypoints
  const auto w = Make("waypoints", {{"points", "1 0 0 1; 3 2 -1 2; 4 2 0 2"}});
  // THEN the path holds the first point before its time and the last one after
  EXPECT_EQ(w->At(0.0).p, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(w->At(9.0).p, Eigen::Vector3d(2, 0, 2));
  EXPECT_EQ(w->At(9.0).v, Eigen::Vector3d::Zero());
  // passes every waypoint at its time with zero velocity and acceleration (rest to rest)
  const double times[] = {1, 3, 4};
  const Eigen::Vector3d pts[] = {{0, 0, 1}, {2, -1, 2}, {2, 0, 2}};
  for (int i = 0; i < 3; ++i) {
    for (double eps : {-1e-12, 0.0, 1e-12}) {
      const Reference r = w->At(times[i] + eps);
      EXPECT_LE((r.p - pts[i]).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_LE(r.v.cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_LE(r.a.cwiseAbs().maxCoeff(), 1e-9);
    }
  }
  // the minimum-jerk profile s = 10 tau^3 - 15 tau^4 + 6 tau^5: half way at mid-segment with
  // the peak speed 15/8 * distance / duration
  const Reference mid = w->At(2.0);
  EXPECT_LE((mid.p - Eigen::Vector3d(1, -0.5, 1.5)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE((mid.v - 15.0 / 8.0 * Eigen::Vector3d(2, -1, 1) / 2.0).cwiseAbs().maxCoeff(), 1e-12);
  // and its derivatives are analytic. The truncation error of the acceleration's difference is
  // h^2/6 |snap|, with snap = 720 |dp| / d^4 <= 1440 m/s^4 on the 1 s segment: 2.4e-6 (the
  // sample times stay > h away from the knots, where the jerk is discontinuous)
  ExpectDerivativesMatch(*w, 0.0, 5.0, 1e-5);
}

TEST(Trajectories, BadParametersAreNamed) {
  struct Case {
    const char* type;
    Params p;
    const char* needle;
  } cases[] = {
      {"circle", {{"radus", "1"}}, "radus"},
      {"circle", {{"period", "-1"}}, "period"},
      {"circle", {{"radius", "abc"}}, "radius"},
      {"eight", {{"omega", "0"}}, "omega"},
      {"helix", {{"climb", "nan"}}, "climb"},
      {"waypoints", {}, "points"},
      {"waypoints", {{"points", "1 0 0"}}, "points"},
      {"waypoints", {{"points", "2 0 0 1; 1 0 0 2"}}, "increase"},
      {"spiral", {}, "spiral"},
  };
  for (const Case& c : cases) {
    std::string error;
    EXPECT_EQ(MakeTrajectory(c.type, c.p, &error), nullptr) << c.type;
    EXPECT_NE(error.find(c.needle), std::string::npos) << error;
  }
}

}  // namespace
}  // namespace quadsim
