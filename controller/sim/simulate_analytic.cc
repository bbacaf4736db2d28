#include "controller/sim/simulate_analytic.h"

#include <cmath>

#include "controller/vehicle/analytic_plant.h"

namespace quadsim {

AnalyticSimResult SimulateAnalytic(const Airframe& plant_airframe, FlightLoop* loop,
                                   const State& x0, const AnalyticSimOptions& options,
                                   const Disturbance* disturbance) {
  AnalyticSimResult result;
  const AnalyticPlant plant(plant_airframe, disturbance);
  MetricsAccumulator metrics(options.metrics);
  const double dt = options.dt;
  const long n_steps = std::lround(options.duration / dt);
  if (options.record) result.samples.reserve(n_steps + 1);

  PlantState x;
  x.body = x0;
  x.omega = options.omega0;
  loop->Reset();

  FlightSample sample;
  for (long k = 0; k <= n_steps; ++k) {
    const double t = k * dt;
    if (k < n_steps) loop->CommitStep(t, x.body, x.omega);
    // first stage at (t, x): the recorded sample and the RK4 stage-1 command
    const ActuatorCommand c1 = loop->Compute(t, x.body, x.omega, &sample.log);
    sample.t = t;
    sample.x = x.body;
    sample.omega = x.omega;
    metrics.Add(sample);
    if (options.on_sample) options.on_sample(sample);
    if (options.record) result.samples.push_back(sample);
    if (k == n_steps) break;
    if (options.stop_on_divergence && metrics.status() == FlightStatus::kDiverged) break;
    int stage = 0;
    plant.StepRK4(
        t, dt,
        [&](double ts, const PlantState& xs) {
          if (stage++ == 0) return c1;
          return loop->Compute(ts, xs.body, xs.omega, nullptr);
        },
        &x);
  }
  result.metrics = metrics.Finish();
  result.final_state = x;
  return result;
}

}  // namespace quadsim
