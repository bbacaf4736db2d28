// Closed-loop flight on the analytic plant (no MuJoCo): FlightLoop + AnalyticPlant::StepRK4.
//
// Timing follows the FlightLoop contract (controller/control/flight_loop.h): for k = 0..N-1,
// CommitStep(t_k, x_k, omega_k), record sample k, then one RK4 step with Compute at each of the
// four stages (the first stage's command is the one recorded). The final state x_N is recorded
// too (with a first-stage evaluation but no commit after it), so a run of duration D at step dt
// has N + 1 = round(D / dt) + 1 samples from t = 0 to t = D.
#ifndef QUADSIM_CONTROLLER_SIMULATE_ANALYTIC_H_
#define QUADSIM_CONTROLLER_SIMULATE_ANALYTIC_H_

#include <functional>
#include <vector>

#include "controller/vehicle/airframe.h"
#include "controller/control/flight_loop.h"
#include "controller/sim/metrics.h"
#include "controller/vehicle/state.h"
#include "controller/wind/wind.h"

namespace quadsim {

struct AnalyticSimOptions {
  double duration = 20.0;  // s
  double dt = 1e-3;        // s, fixed RK4 step
  bool record = true;      // keep every sample in AnalyticSimResult::samples
  bool stop_on_divergence = true;  // stop once the metrics status is "diverged"
  Eigen::Vector4d omega0 = Eigen::Vector4d::Zero();  // rad/s, initial rotor speeds
  std::function<void(const FlightSample&)> on_sample;  // optional, called for every sample
  MetricsConfig metrics;
};

struct AnalyticSimResult {
  std::vector<FlightSample> samples;  // empty unless options.record
  MetricsResult metrics;
  PlantState final_state;
};

// Flies `loop` (Reset first) on the analytic plant built from `plant_airframe` (its mode must
// match loop.actuation().mode) from body state x0. `disturbance` may be null.
AnalyticSimResult SimulateAnalytic(const Airframe& plant_airframe, FlightLoop* loop,
                                   const State& x0, const AnalyticSimOptions& options,
                                   const Disturbance* disturbance = nullptr);

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_SIMULATE_ANALYTIC_H_
