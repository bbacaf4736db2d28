// Particle swarm optimisation (controller/tune/pso.h) on test functions with known minima, its
// reproducibility for a seed, and independence from the number of evaluation threads.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "controller/tune/parallel_for.h"
#include "controller/tune/pso.h"

namespace quadsim {
namespace {

double Sphere(const Eigen::VectorXd& x, const Eigen::VectorXd& x_star) {
  return (x - x_star).squaredNorm();
}

double Rosenbrock(const Eigen::VectorXd& x) {
  double f = 0.0;
  for (int i = 0; i + 1 < x.size(); ++i) {
    f += 100.0 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1.0 - x[i], 2);
  }
  return f;
}

// A batch cost evaluated on `threads` threads, results written by index (as `quadsim tune`).
PsoBatchCost Parallel(std::function<double(const Eigen::VectorXd&)> f, int threads) {
  return [f, threads](const std::vector<Eigen::VectorXd>& xs, std::vector<double>* costs) {
    ParallelFor(static_cast<int>(xs.size()), threads, [&](int i) { (*costs)[i] = f(xs[i]); });
  };
}

PsoConfig ThesisConfig(int dim, double lo, double hi, std::uint64_t seed) {
  PsoConfig c;
  c.lower = Eigen::VectorXd::Constant(dim, lo);
  c.upper = Eigen::VectorXd::Constant(dim, hi);
  c.swarm_size = 40;   // thesis §4.3
  c.iterations = 100;  // thesis §4.3
  c.seed = seed;
  return c;
}

// GIVEN a shifted sphere in the thesis's search box [0, 100]^6 with its minimum off-centre and
// one coordinate on the lower bound (as Table 5-2's h_y = mu_x = 0)
// WHEN PSO runs with the thesis's swarm and iterations, for five seeds
// THEN it finds the minimiser within 1e-2 per coordinate (0.01 % of the box width). The
// swarm contracts geometrically on a convex quadratic; 4000 evaluations reach far below this,
// so a failure means a broken update rule, not bad luck.
TEST(Pso, FindsShiftedSphereMinimumInThesisBox) {
  Eigen::VectorXd x_star(6);
  x_star << 12.5, 87.25, 0.0, 46.0854, 3.7395, 65.7034;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const PsoResult r = RunPso(ThesisConfig(6, 0.0, 100.0, seed),
                               Parallel([&](const Eigen::VectorXd& x) { return Sphere(x, x_star); }, 1));
    SCOPED_TRACE("seed " + std::to_string(seed));
    for (int d = 0; d < 6; ++d) EXPECT_NEAR(r.best[d], x_star[d], 1e-2) << "dimension " << d;
    EXPECT_LT(r.best_cost, 1e-4);
    EXPECT_EQ(r.evaluations, 40 * 101);
    ASSERT_EQ(r.history.size(), 101u);
    for (std::size_t i = 1; i < r.history.size(); ++i) EXPECT_LE(r.history[i], r.history[i - 1]);
  }
}

// GIVEN the 2-D Rosenbrock valley on [-5, 5]^2 (minimum 0 at (1, 1), a curved narrow valley)
// WHEN PSO runs with the thesis's swarm and iterations, for five seeds
// THEN it ends within 0.05 of (1, 1) per coordinate with f < 1e-3. Along the valley floor
// f ~ (1 - x)^2 grows slowly, so 1e-3 in f allows ~0.03 in x; 0.05 leaves margin.
TEST(Pso, FindsRosenbrockMinimum) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const PsoResult r = RunPso(ThesisConfig(2, -5.0, 5.0, seed), Parallel(Rosenbrock, 1));
    SCOPED_TRACE("seed " + std::to_string(seed));
    EXPECT_NEAR(r.best[0], 1.0, 0.05);
    EXPECT_NEAR(r.best[1], 1.0, 0.05);
    EXPECT_LT(r.best_cost, 1e-3);
  }
}

// GIVEN a 24-D sphere (the BSMC gain count) THEN PSO improves the best cost by 3 orders of
// magnitude from its random start. (Full convergence in 24-D needs more than 4000 evaluations;
// this checks the update rule works in the tuner's dimension.)
TEST(Pso, ImprovesIn24Dimensions) {
  const Eigen::VectorXd x_star = Eigen::VectorXd::LinSpaced(24, 5.0, 95.0);
  const PsoResult r = RunPso(ThesisConfig(24, 0.0, 100.0, 7),
                             Parallel([&](const Eigen::VectorXd& x) { return Sphere(x, x_star); }, 1));
  EXPECT_LT(r.best_cost, 1e-3 * r.history.front());
}

// GIVEN one seed THEN two runs give bit-identical results; a different seed a different path.
TEST(Pso, ReproducibleForASeed) {
  auto cost = Parallel(Rosenbrock, 1);
  const PsoResult a = RunPso(ThesisConfig(2, -5.0, 5.0, 42), cost);
  const PsoResult b = RunPso(ThesisConfig(2, -5.0, 5.0, 42), cost);
  const PsoResult c = RunPso(ThesisConfig(2, -5.0, 5.0, 43), cost);
  EXPECT_EQ(a.best, b.best);
  EXPECT_EQ(a.history, b.history);
  EXPECT_NE(a.history, c.history);
}

// GIVEN the same seed, evaluated on 1 and on 2 threads THEN the results are bit-identical
// (the random draws never depend on the evaluation order; results are written by index).
TEST(Pso, OneAndTwoThreadsIdentical) {
  Eigen::VectorXd x_star = Eigen::VectorXd::Constant(8, 30.0);
  auto f = [&](const Eigen::VectorXd& x) { return Sphere(x, x_star) + Rosenbrock(x / 50.0); };
  const PsoResult one = RunPso(ThesisConfig(8, 0.0, 100.0, 3), Parallel(f, 1));
  const PsoResult two = RunPso(ThesisConfig(8, 0.0, 100.0, 3), Parallel(f, 2));
  EXPECT_EQ(one.best, two.best);
  EXPECT_EQ(one.history, two.history);
  EXPECT_EQ(one.best_cost, two.best_cost);
}

// GIVEN costs that are NaN or infinite for half the box THEN those count as +infinity and the
// minimum in the finite half is still found; starting points are evaluated first.
TEST(Pso, NonFiniteCostsAndInitialPoints) {
  PsoConfig c = ThesisConfig(2, -10.0, 10.0, 5);
  c.iterations = 50;
  Eigen::VectorXd start(2);
  start << 9.0, 9.0;
  c.initial = {start};
  int calls = 0;
  Eigen::VectorXd first_seen;
  const PsoResult r = RunPso(c, [&](const std::vector<Eigen::VectorXd>& xs, std::vector<double>* costs) {
    if (calls++ == 0) first_seen = xs[0];
    for (std::size_t i = 0; i < xs.size(); ++i) {
      (*costs)[i] = xs[i][0] < 0 ? std::numeric_limits<double>::quiet_NaN()
                                 : (xs[i] - Eigen::Vector2d(2.0, -3.0)).squaredNorm();
    }
  });
  EXPECT_EQ(first_seen, start);
  EXPECT_NEAR(r.best[0], 2.0, 1e-2);
  EXPECT_NEAR(r.best[1], -3.0, 1e-2);
}

// GIVEN invalid configurations THEN RunPso throws, naming the problem.
TEST(Pso, RejectsBadConfig) {
  auto cost = Parallel(Rosenbrock, 1);
  PsoConfig c = ThesisConfig(2, 0.0, 1.0, 1);
  c.upper[1] = 0.0;
  EXPECT_THROW(RunPso(c, cost), std::invalid_argument);
  c = ThesisConfig(2, 0.0, 1.0, 1);
  c.swarm_size = 0;
  EXPECT_THROW(RunPso(c, cost), std::invalid_argument);
}

// ParallelFor: every index once; the lowest-index exception is rethrown.
TEST(ParallelFor, CoversEveryIndexAndRethrows) {
  std::vector<int> hits(1000, 0);
  ParallelFor(1000, 2, [&](int i) { hits[i] += 1; });
  for (int h : hits) EXPECT_EQ(h, 1);
  EXPECT_THROW(ParallelFor(10, 2, [](int i) {
                 if (i == 3) throw std::runtime_error("job 3");
               }),
               std::runtime_error);
}

}  // namespace
}  // namespace quadsim
