// Shared helpers of the plugin tests (tests/plugin/test_plugin.cc, test_plant_*.cc): a fixture that
// turns MuJoCo warnings into failures, model loading helpers, and a lock-step runner that flies
// the MuJoCo plant next to the analytic plant.
#ifndef QUADSIM_TESTS_TEST_PLUGIN_COMMON_H_
#define QUADSIM_TESTS_TEST_PLUGIN_COMMON_H_

#include <fstream>
#include <memory>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "controller/vehicle/analytic_plant.h"
#include "plugin/quad_model.h"

namespace quadsim {
namespace testing_util {

inline std::string ModelPath(const std::string& file) {
  return std::string(QUADSIM_SOURCE_DIR) + "/models/" + file;
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A shipped model's text without its <include> of the scene, for inline edits via LoadString.
inline std::string ShippedXmlWithoutScene(const std::string& file) {
  return std::regex_replace(ReadFile(ModelPath(file)), std::regex("<include file=\"[^\"]*\"/>"),
                            "");
}

// Every MuJoCo warning (mju_warning) and every per-mjData warning counter is a test failure.
// The fixture holds a MujocoScope for the whole test (these tests call mj_step themselves).
class MujocoTest : public ::testing::Test {
 protected:
  MujocoScope scope_;
  void SetUp() override {
    InstallCallbacks();
    TakeMujocoWarnings();
  }
  void TearDown() override {
    for (const std::string& w : TakeMujocoWarnings()) ADD_FAILURE() << "MuJoCo warning: " << w;
  }
  static void ExpectNoDataWarnings(const mjData* d) {
    for (int i = 0; i < mjNWARNING; ++i) {
      EXPECT_EQ(d->warning[i].number, 0) << "mjData warning " << i;
    }
  }
};

struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Result of flying both plants with the same constant command.
struct LockStepResult {
  State mujoco;
  State analytic;
  Eigen::Vector4d omega_mujoco = Eigen::Vector4d::Zero();
  Eigen::Vector4d omega_analytic = Eigen::Vector4d::Zero();
  double max_position_gap = 0.0;  // m, over the whole run
  // rad, over the whole run: the angle of the rotation between the two attitudes,
  // |log(R_analytic^T R_mujoco)|. Wrap-free (the analytic plant's psi is not wrapped to
  // (-pi, pi], EulerFromRotation's is), and it bounds every Euler-angle difference away from
  // the theta = +-pi/2 singularity.
  double max_angle_gap = 0.0;
};

// Rotation vector [rad] (axis * angle, in frame a) of the rotation taking attitude a to
// attitude b, both ZYX Euler angles: log(R_a^T R_b).
inline Eigen::Vector3d AttitudeError(const Eigen::Vector3d& euler_a,
                                     const Eigen::Vector3d& euler_b) {
  const Eigen::AngleAxisd aa(RotationFromEuler(euler_a).transpose() * RotationFromEuler(euler_b));
  return aa.angle() * aa.axis();
}

// Angle [rad] of the rotation taking attitude a to attitude b.
inline double AttitudeGap(const Eigen::Vector3d& euler_a, const Eigen::Vector3d& euler_b) {
  return AttitudeError(euler_a, euler_b).norm();
}

// Flies quad (MuJoCo, its own integrator and timestep) and the analytic plant (RK4, same dt)
// from x0 with rotor speeds omega0 and the constant command u for `steps` steps, with the same
// wind, rotor faults and aerodynamics (any may be null). omega_analytic is the speed the rotors
// turn at.
inline LockStepResult FlyLockStep(const QuadModel& quad, const State& x0,
                                  const Eigen::Vector4d& omega0, const ActuatorCommand& u,
                                  int steps, const Disturbance* wind = nullptr,
                                  const RotorFaults* faults = nullptr,
                                  const Aerodynamics* aero = nullptr) {
  const mjModel* m = quad.model();
  DataPtr d(mj_makeData(m));
  RunContext ctx;
  ctx.quad = &quad;
  ctx.disturbance = wind;
  ctx.faults = faults;
  ctx.aero = aero;
  AttachContext(d.get(), &ctx);
  SetInitialState(quad, x0, omega0, d.get());
  WriteCommand(quad, u, d.get());
  AnalyticPlant plant(quad.airframe(), wind, aero, faults);
  PlantState x;
  x.body = x0;
  x.omega = omega0;
  const double dt = m->opt.timestep;
  LockStepResult r;
  for (int k = 0; k < steps; ++k) {
    d->time = k * dt;  // the analytic plant's clock, as MujocoPlant::Step sets it (no drift)
    mj_step(m, d.get());
    plant.StepRK4(k * dt, dt, u, &x);
    const State s = ReadState(quad, d.get());
    r.max_position_gap = std::max(r.max_position_gap, (s.p_W - x.body.p_W).norm());
    r.max_angle_gap = std::max(r.max_angle_gap, AttitudeGap(x.body.euler, s.euler));
  }
  r.mujoco = ReadState(quad, d.get());
  r.analytic = x.body;
  r.omega_mujoco = ReadRotorSpeeds(quad, d.get());
  r.omega_analytic = plant.RotorSpeeds(x, u, steps * dt);
  return r;
}

inline ActuatorCommand IdealCommand(const Eigen::Vector4d& omega) {
  ActuatorCommand c;
  c.u = omega.cwiseProduct(omega);
  return c;
}

}  // namespace testing_util
}  // namespace quadsim

#endif  // QUADSIM_TESTS_TEST_PLUGIN_COMMON_H_
