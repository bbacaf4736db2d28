#include "controller/tune/pso.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace quadsim {

std::string PsoConfig::Validate() const {
  if (lower.size() == 0) return "pso: lower bound is empty";
  if (lower.size() != upper.size()) return "pso: lower and upper have different sizes";
  for (int i = 0; i < lower.size(); ++i) {
    if (!std::isfinite(lower[i]) || !std::isfinite(upper[i]) || !(upper[i] > lower[i])) {
      return "pso: bounds of dimension " + std::to_string(i) + " must be finite with upper > lower";
    }
  }
  if (swarm_size < 1) return "pso: swarm_size must be >= 1";
  if (iterations < 0) return "pso: iterations must be >= 0";
  if (!std::isfinite(inertia) || !std::isfinite(cognitive) || !std::isfinite(social)) {
    return "pso: inertia, cognitive and social must be finite";
  }
  if (!(velocity_fraction > 0.0)) return "pso: velocity_fraction must be > 0";
  for (const Eigen::VectorXd& p : initial) {
    if (p.size() != lower.size()) return "pso: an initial point has the wrong dimension";
  }
  return "";
}

PsoResult RunPso(const PsoConfig& config, const PsoBatchCost& cost, const PsoProgress& progress) {
  const std::string err = config.Validate();
  if (!err.empty()) throw std::invalid_argument(err);
  const int n = config.swarm_size;
  const int dim = static_cast<int>(config.lower.size());
  const Eigen::VectorXd& lo = config.lower;
  const Eigen::VectorXd& hi = config.upper;
  const Eigen::VectorXd vmax = config.velocity_fraction * (hi - lo);
  std::mt19937_64 rng(config.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);

  std::vector<Eigen::VectorXd> x(n), v(n), pbest(n);
  std::vector<double> pcost(n, std::numeric_limits<double>::infinity());
  for (int i = 0; i < n; ++i) {
    x[i].resize(dim);
    v[i].resize(dim);
    for (int d = 0; d < dim; ++d) {
      x[i][d] = lo[d] + unit(rng) * (hi[d] - lo[d]);
      v[i][d] = (2.0 * unit(rng) - 1.0) * vmax[d];
    }
    if (i < static_cast<int>(config.initial.size())) {
      x[i] = config.initial[i].cwiseMax(lo).cwiseMin(hi);
    }
  }
  PsoResult result;
  result.best = x[0];
  result.best_cost = std::numeric_limits<double>::infinity();
  std::vector<double> costs(n);
  auto evaluate = [&]() {
    std::fill(costs.begin(), costs.end(), std::numeric_limits<double>::infinity());
    cost(x, &costs);
    result.evaluations += n;
    for (int i = 0; i < n; ++i) {
      const double c = std::isfinite(costs[i]) ? costs[i] : std::numeric_limits<double>::infinity();
      if (c < pcost[i]) {
        pcost[i] = c;
        pbest[i] = x[i];
      }
      // ties keep the earlier best, so the result does not depend on evaluation order
      if (c < result.best_cost) {
        result.best_cost = c;
        result.best = x[i];
      }
    }
  };
  evaluate();
  for (int i = 0; i < n; ++i) {
    if (pbest[i].size() == 0) pbest[i] = x[i];
  }
  result.history.push_back(result.best_cost);
  for (int it = 0; it < config.iterations; ++it) {
    const Eigen::VectorXd gbest = result.best;
    for (int i = 0; i < n; ++i) {
      for (int d = 0; d < dim; ++d) {
        const double r1 = unit(rng), r2 = unit(rng);
        double vd = config.inertia * v[i][d] + config.cognitive * r1 * (pbest[i][d] - x[i][d]) +
                    config.social * r2 * (gbest[d] - x[i][d]);
        vd = std::clamp(vd, -vmax[d], vmax[d]);
        double xd = x[i][d] + vd;
        if (xd < lo[d]) {
          xd = lo[d];
          vd = 0.0;
        } else if (xd > hi[d]) {
          xd = hi[d];
          vd = 0.0;
        }
        v[i][d] = vd;
        x[i][d] = xd;
      }
    }
    evaluate();
    result.history.push_back(result.best_cost);
    if (progress) progress(it, result.best_cost);
  }
  return result;
}

}  // namespace quadsim
