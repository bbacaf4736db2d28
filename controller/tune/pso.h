// Particle swarm optimisation (thesis §4.3), seeded and reproducible.
//
// Global-best PSO with inertia w, cognitive c1 and social c2 weights:
//   v <- w v + c1 r1 (pbest - x) + c2 r2 (gbest - x),  x <- clamp(x + v, lower, upper)
// with r1, r2 ~ U(0, 1) per dimension from std::mt19937_64(seed). Velocities are limited to
// velocity_fraction * (upper - lower) per dimension. Each iteration hands the whole swarm to the
// user's batch callback, so the caller may evaluate the particles in parallel; the random draws
// never depend on the evaluation order, so a seed gives the same result with any parallelism.
// Non-finite costs count as +infinity.
#ifndef QUADSIM_CONTROLLER_PSO_H_
#define QUADSIM_CONTROLLER_PSO_H_

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace quadsim {

struct PsoConfig {
  Eigen::VectorXd lower;  // per-dimension lower bound
  Eigen::VectorXd upper;  // per-dimension upper bound (> lower)
  int swarm_size = 40;    // thesis: 40
  int iterations = 100;   // thesis: 100
  double inertia = 0.7;   // w
  double cognitive = 1.5; // c1
  double social = 1.5;    // c2
  double velocity_fraction = 0.2;
  std::uint64_t seed = 1;
  // Optional starting points (e.g. current gains), placed as the first particles (clamped).
  std::vector<Eigen::VectorXd> initial;
  // Empty when valid, else a message naming the field.
  std::string Validate() const;
};

struct PsoResult {
  Eigen::VectorXd best;             // best position found
  double best_cost = 0.0;
  std::vector<double> history;      // best cost after initialisation and after each iteration
  int evaluations = 0;              // number of particle evaluations
};

// Evaluates costs[i] for positions[i] (costs is pre-sized to positions.size()).
using PsoBatchCost =
    std::function<void(const std::vector<Eigen::VectorXd>& positions, std::vector<double>* costs)>;
// Called after each iteration with the iteration index and the best cost (may be empty).
using PsoProgress = std::function<void(int iteration, double best_cost)>;

// Runs PSO. Throws std::invalid_argument when config.Validate() fails.
PsoResult RunPso(const PsoConfig& config, const PsoBatchCost& cost,
                 const PsoProgress& progress = nullptr);

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_PSO_H_
