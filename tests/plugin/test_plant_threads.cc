// Many simulations at once: different models (plus, X, payload, an edited mass), both actuation
// modes, four wind models and a closed loop in mjcb_control, run serially and then all together
// in threads sharing the mjModels. The plugin keeps parameters in the model and per-run state in
// mjData (act, userdata -> RunContext), so every run must be bit-identical to its serial twin.
// Tolerance: none (EXPECT_EQ on every double of qpos, qvel, act and ctrl), because the same
// floating-point operations run in the same order on each thread.
#include <cmath>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "controller/wind/wind.h"
#include "tests/plugin/test_plugin_common.h"

namespace quadsim {
namespace {

using testing_util::DataPtr;
using testing_util::ModelPath;
using testing_util::MujocoTest;

// A small altitude + attitude PD loop (ideal mode: writes s_i = Omega_i^2), run by mjcb_control
// at every integrator stage. It keeps per-run mutable state (a call counter and a filtered
// altitude error) to show that a hook's state is the run's own.
class HoverHook : public ControlHook {
 public:
  HoverHook(const QuadModel* q, double z_ref) : q_(q), z_ref_(z_ref) {}
  void Control(const mjModel*, mjData* d) override {
    ++calls_;
    const State s = ReadState(*q_, d);
    const Airframe& a = q_->airframe();
    filtered_ += 0.01 * ((z_ref_ - s.p_W.z()) - filtered_);
    const double thrust = a.mass * (a.gravity + 4.0 * (z_ref_ - s.p_W.z()) - 3.0 * s.v_W.z() +
                                    0.5 * filtered_);
    const Eigen::Vector3d tau = -a.inertia.cwiseProduct(25.0 * s.euler + 10.0 * s.w_B);
    ActuatorCommand c;
    c.u = a.Allocation() * Eigen::Vector4d(thrust, tau.x(), tau.y(), tau.z());
    WriteCommand(*q_, c, d);
  }
  long calls() const { return calls_; }

 private:
  const QuadModel* q_;
  double z_ref_;
  long calls_ = 0;
  double filtered_ = 0.0;
};

struct RunConfig {
  const QuadModel* quad;
  const Disturbance* wind;
  bool closed_loop;
  Eigen::Vector4d omega0;
  ActuatorCommand u;  // open loop
  int steps;
};

struct RunOutput {
  std::vector<double> trace;  // qpos, qvel, act, ctrl every 100 steps
  long hook_calls = 0;
};

RunOutput Simulate(const RunConfig& c) {
  const mjModel* m = c.quad->model();
  DataPtr d(mj_makeData(m));
  HoverHook hook(c.quad, 2.0);
  RunContext ctx;
  ctx.quad = c.quad;
  ctx.disturbance = c.wind;
  ctx.hook = c.closed_loop ? &hook : nullptr;
  AttachContext(d.get(), &ctx);
  State x0;
  x0.p_W = Eigen::Vector3d(0.1, -0.2, 1.5);
  x0.euler = Eigen::Vector3d(0.05, -0.04, 0.3);
  SetInitialState(*c.quad, x0, c.omega0, d.get());
  if (!c.closed_loop) WriteCommand(*c.quad, c.u, d.get());
  RunOutput out;
  for (int k = 0; k < c.steps; ++k) {
    mj_step(m, d.get());
    if (k % 100 == 99) {
      out.trace.insert(out.trace.end(), d->qpos, d->qpos + m->nq);
      out.trace.insert(out.trace.end(), d->qvel, d->qvel + m->nv);
      out.trace.insert(out.trace.end(), d->act, d->act + m->na);
      out.trace.insert(out.trace.end(), d->ctrl, d->ctrl + m->nu);
    }
  }
  out.hook_calls = hook.calls();
  return out;
}

std::unique_ptr<Disturbance> MakeWind(const std::string& type) {
  WindConfig cfg;
  cfg.type = type;
  if (type == "gust") {
    cfg.amplitude = Eigen::Vector3d(2, 3, 5);
    cfg.omega = 2.0;
  } else if (type == "constant") {
    cfg.amplitude = Eigen::Vector3d(0.5, -0.3, 0.2);
  } else if (type == "gauss_markov") {
    cfg.sigma = Eigen::Vector3d(0.5, 0.5, 0.2);
    cfg.tau = 0.5;
    cfg.duration = 5.0;
    cfg.seed = 42;
  } else if (type == "steps") {
    cfg.step_times = {0.2, 0.7};
    cfg.step_values = {Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d(0, -0.4, 0.1)};
  }
  std::string err;
  auto w = cfg.Make(&err);
  EXPECT_TRUE(w) << type << ": " << err;
  return w;
}

TEST_F(MujocoTest, ThreadsGiveTheSerialResults) {
  auto plus = QuadModel::Load(ModelPath("quadrotor.xml"));
  auto x_bldc = QuadModel::Load(ModelPath("quadrotor_x.xml"));
  x_bldc->SetMode(ActuationMode::kBldc);
  auto payload = QuadModel::Load(ModelPath("quadrotor_payload.xml"));
  auto heavy = plus->Clone();
  heavy->SetMass(10.0);
  heavy->SetMode(ActuationMode::kBldc);
  const auto gust = MakeWind("gust"), constant = MakeWind("constant"),
             dryden = MakeWind("gauss_markov"), steps = MakeWind("steps");

  std::vector<RunConfig> configs;
  const int n = 1000;  // 1 s at dt = 1e-3, RK4
  auto volts = [](const QuadModel& q, const Eigen::Vector4d& w) {
    ActuatorCommand u;
    for (int i = 0; i < 4; ++i) u.u[i] = q.airframe().motor.SteadyVoltage(w[i]);
    return u;
  };
  const double hx = x_bldc->airframe().HoverSpeed(), hh = heavy->airframe().HoverSpeed();
  configs.push_back({plus.get(), gust.get(), true, Eigen::Vector4d::Constant(351.1), {}, n});
  configs.push_back({payload.get(), constant.get(), true,
                     Eigen::Vector4d::Constant(payload->airframe().HoverSpeed()), {}, n});
  configs.push_back({x_bldc.get(), dryden.get(), false, Eigen::Vector4d::Constant(hx - 20),
                     volts(*x_bldc, Eigen::Vector4d(hx + 1, hx - 1, hx + 0.5, hx)), n});
  configs.push_back({heavy.get(), steps.get(), false, Eigen::Vector4d::Constant(hh),
                     volts(*heavy, Eigen::Vector4d(hh + 2, hh, hh - 2, hh)), n});
  configs.push_back({plus.get(), nullptr, false, Eigen::Vector4d::Constant(351.1),
                     testing_util::IdealCommand(Eigen::Vector4d(351.2, 351.0, 351.1, 351.1)), n});

  std::vector<RunOutput> serial;
  for (const RunConfig& c : configs) serial.push_back(Simulate(c));

  // Every configuration twice, all at once (10 threads on the shared models and winds).
  const int copies = 2;
  std::vector<RunOutput> parallel(copies * configs.size());
  std::vector<std::thread> threads;
  for (size_t i = 0; i < parallel.size(); ++i) {
    threads.emplace_back([&, i] { parallel[i] = Simulate(configs[i % configs.size()]); });
  }
  for (std::thread& t : threads) t.join();

  for (size_t i = 0; i < parallel.size(); ++i) {
    const RunOutput& s = serial[i % configs.size()];
    const RunOutput& p = parallel[i];
    SCOPED_TRACE(i);
    ASSERT_EQ(p.trace.size(), s.trace.size());
    ASSERT_GT(s.trace.size(), 0u);
    for (size_t k = 0; k < s.trace.size(); ++k) {
      ASSERT_TRUE(std::isfinite(s.trace[k])) << k;
      ASSERT_EQ(p.trace[k], s.trace[k]) << "entry " << k;
    }
    EXPECT_EQ(p.hook_calls, s.hook_calls);
  }
  // the closed loop ran at every RK4 stage
  EXPECT_EQ(serial[0].hook_calls, 4 * n);
  // and the runs differ from each other (the models, modes and winds took effect)
  EXPECT_NE(serial[0].trace.back(), serial[4].trace.back());
}

}  // namespace
}  // namespace quadsim
