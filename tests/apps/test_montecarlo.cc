// Monte-Carlo studies (apps/study/study_montecarlo.h, `montecarlo:` in a sweep file): the draws
// against their distributions, their purity (a function of seed, sample, key and element only),
// tables identical for 1 and 2 threads, the summary against a recomputation from runs.csv, and
// bad distribution specs refused naming file, line and key.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apps/io/outputs.h"
#include "apps/io/scenario.h"
#include "apps/study/study_montecarlo.h"
#include "apps/study/study_sweep.h"
#include "tests/apps/test_util.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;

constexpr long long kN = 20000;  // draws per distribution check

std::vector<double> Draws(const Distribution& d, const std::string& key, std::uint64_t seed = 7) {
  std::vector<double> x;
  for (long long k = 0; k < kN; ++k) x.push_back(DrawValue(d, seed, key, k, 0));
  return x;
}

double Mean(const std::vector<double>& x) {
  double s = 0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

double Variance(const std::vector<double>& x) {
  const double m = Mean(x);
  double s = 0;
  for (double v : x) s += (v - m) * (v - m);
  return s / static_cast<double>(x.size() - 1);
}

// Kolmogorov-Smirnov statistic of x against the CDF F.
template <typename Cdf>
double KsStatistic(std::vector<double> x, Cdf F) {
  std::sort(x.begin(), x.end());
  const double n = static_cast<double>(x.size());
  double d = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double f = F(x[i]);
    d = std::max({d, f - static_cast<double>(i) / n, static_cast<double>(i + 1) / n - f});
  }
  return d;
}

// Tolerances: 5 standard errors of the statistic for N = 20000 draws (a false alarm of a
// correct generator has probability < 1e-6 per check); the KS statistic against the 0.1 %
// critical value 1.95 / sqrt(N) = 0.0138. The generator is deterministic, so each check is a
// fixed pass or fail; they fail for a wrong distribution (e.g. sd used as variance: the
// variance is off by 50 % for sd = 0.5, 100x the tolerance).
const double kKs = 1.95 / std::sqrt(static_cast<double>(kN));

TEST(MonteCarloDraws, UniformMatchesItsDistribution) {
  Distribution d;
  d.kind = Distribution::Kind::kUniform;
  d.p0 = 0.8;
  d.p1 = 1.2;
  const std::vector<double> x = Draws(d, "mismatch.mass");
  const double sigma2 = 0.4 * 0.4 / 12.0;
  EXPECT_NEAR(Mean(x), 1.0, 5.0 * std::sqrt(sigma2 / kN));
  // Var(s^2) = (mu4 - sigma^4) / N, mu4 = (b - a)^4 / 80 for a uniform
  EXPECT_NEAR(Variance(x), sigma2, 5.0 * std::sqrt((std::pow(0.4, 4) / 80.0 - sigma2 * sigma2) / kN));
  EXPECT_GE(*std::min_element(x.begin(), x.end()), 0.8);
  EXPECT_LT(*std::max_element(x.begin(), x.end()), 1.2);
  EXPECT_LT(KsStatistic(x, [](double v) { return (v - 0.8) / 0.4; }), kKs);
}

TEST(MonteCarloDraws, NormalMatchesItsDistribution) {
  Distribution d;
  d.kind = Distribution::Kind::kNormal;
  d.p0 = 2.0;
  d.p1 = 0.5;
  const std::vector<double> x = Draws(d, "sensors.position.noise");
  EXPECT_NEAR(Mean(x), 2.0, 5.0 * 0.5 / std::sqrt(kN));
  // Var(s^2) = 2 sigma^4 / (N - 1) for a normal
  EXPECT_NEAR(Variance(x), 0.25, 5.0 * 0.25 * std::sqrt(2.0 / (kN - 1)));
  EXPECT_LT(KsStatistic(x, [](double v) { return 0.5 * std::erfc(-(v - 2.0) / (0.5 * std::sqrt(2.0))); }),
            kKs);
}

TEST(MonteCarloDraws, LognormalMatchesItsDistribution) {
  Distribution d;
  d.kind = Distribution::Kind::kLognormal;
  d.p0 = 0.1;
  d.p1 = 0.2;
  const std::vector<double> x = Draws(d, "mismatch.k_t");
  std::vector<double> lx;
  for (double v : x) {
    ASSERT_GT(v, 0.0);
    lx.push_back(std::log(v));
  }
  EXPECT_NEAR(Mean(lx), 0.1, 5.0 * 0.2 / std::sqrt(kN));
  EXPECT_NEAR(Variance(lx), 0.04, 5.0 * 0.04 * std::sqrt(2.0 / (kN - 1)));
  // the mean of the values: exp(mu + sigma^2 / 2), sd sqrt((e^s2 - 1) e^(2 mu + s2))
  const double mean = std::exp(0.1 + 0.02);
  const double sd = std::sqrt((std::exp(0.04) - 1.0) * std::exp(0.2 + 0.04));
  EXPECT_NEAR(Mean(x), mean, 5.0 * sd / std::sqrt(kN));
  EXPECT_LT(KsStatistic(x, [](double v) {
              return 0.5 * std::erfc(-(std::log(v) - 0.1) / (0.2 * std::sqrt(2.0)));
            }),
            kKs);
}

TEST(MonteCarloDraws, IntegerDrawsEveryValueEquallyOften) {
  Distribution d;
  d.kind = Distribution::Kind::kInteger;
  d.p0 = 3;
  d.p1 = 12;
  std::map<double, long long> count;
  for (double v : Draws(d, "wind.seed")) {
    ASSERT_EQ(v, std::floor(v));
    ++count[v];
  }
  ASSERT_EQ(count.size(), 10u);
  EXPECT_EQ(count.begin()->first, 3.0);
  EXPECT_EQ(count.rbegin()->first, 12.0);
  // binomial count: N p = 2000, sd sqrt(N p (1 - p)) = 42.4
  for (const auto& [v, c] : count) EXPECT_NEAR(c, 2000.0, 5.0 * std::sqrt(kN * 0.1 * 0.9)) << v;
}

// The value of (seed, sample, key, element) depends on nothing else: not on the other keys, not
// on the order of evaluation; different keys, elements and seeds are uncorrelated (|r| below
// 5 / sqrt(N), the 5-sigma bound of a correlation of independent samples).
TEST(MonteCarloDraws, DrawsArePureAndIndependent) {
  Distribution u;
  u.kind = Distribution::Kind::kUniform;
  EXPECT_EQ(DrawValue(u, 1, "a", 17, 0), DrawValue(u, 1, "a", 17, 0));
  MonteCarloSpec one, two;
  one.seed = two.seed = 5;
  one.draws = {{"b", u, ""}};
  two.draws = {{"a", u, ""}, {"b", u, ""}};
  for (long long k = 0; k < 50; ++k) EXPECT_EQ(DrawSample(one, k)[0], DrawSample(two, k)[1]);
  auto corr = [](const std::vector<double>& a, const std::vector<double>& b) {
    const double ma = Mean(a), mb = Mean(b);
    double sab = 0, saa = 0, sbb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      sab += (a[i] - ma) * (b[i] - mb);
      saa += (a[i] - ma) * (a[i] - ma);
      sbb += (b[i] - mb) * (b[i] - mb);
    }
    return sab / std::sqrt(saa * sbb);
  };
  const double tol = 5.0 / std::sqrt(static_cast<double>(kN));
  EXPECT_LT(std::abs(corr(Draws(u, "a"), Draws(u, "b"))), tol);
  EXPECT_LT(std::abs(corr(Draws(u, "a", 1), Draws(u, "a", 2))), tol);
  std::vector<double> e0, e1, next;
  for (long long k = 0; k < kN; ++k) {
    e0.push_back(DrawValue(u, 3, "mismatch.inertia", k, 0));
    e1.push_back(DrawValue(u, 3, "mismatch.inertia", k, 1));
    next.push_back(DrawValue(u, 3, "mismatch.inertia", k + 1, 0));
  }
  EXPECT_LT(std::abs(corr(e0, e1)), tol);
  EXPECT_LT(std::abs(corr(e0, next)), tol);
  // a sized draw is a list
  Distribution three = u;
  three.size = 3;
  MonteCarloSpec s3;
  s3.draws = {{"mismatch.inertia", three, ""}};
  const std::string v = DrawSample(s3, 0)[0];
  EXPECT_EQ(v.front(), '[');
  EXPECT_EQ(std::count(v.begin(), v.end(), ','), 2);
}

TEST(MonteCarloPercentile, LinearInterpolationBetweenClosestRanks) {
  EXPECT_DOUBLE_EQ(Percentile({1, 2, 3, 4}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(Percentile({0, 10}, 0.95), 9.5);
  std::vector<double> x;
  for (int i = 1; i <= 21; ++i) x.push_back(i);
  EXPECT_DOUBLE_EQ(Percentile(x, 0.05), 2.0);
  EXPECT_DOUBLE_EQ(Percentile(x, 0.95), 20.0);
  EXPECT_DOUBLE_EQ(Percentile({7}, 0.05), 7.0);
  EXPECT_TRUE(std::isnan(Percentile({}, 0.5)));
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

class MonteCarloTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("quadsim_test_mc_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  SweepSpec Parse(const std::string& text) {
    return ParseSweepSpec(text, (dir_ / "mc.yaml").string(), dir_.string());
  }
  // 2 controllers x 6 samples of 1 s circles on the analytic plant.
  static std::string Small() {
    return "base: " + ScenarioDir() + "/circle.yaml\n"
           "set: {duration: 1}\n"
           "plant: analytic\n"
           "grid: {controller: [bsmc, bsc]}\n"
           "montecarlo:\n"
           "  samples: 6\n"
           "  seed: 11\n"
           "  draw:\n"
           "    mismatch.mass: {uniform: [0.8, 1.2]}\n"
           "    mismatch.inertia: {uniform: [0.8, 1.2]}\n"
           "    seed: {integer: [0, 1000]}\n";
  }
  fs::path dir_;
};

// GIVEN 2 cells x 6 samples WHEN run on 1 and on 2 threads THEN runs.csv, runs/*.json,
// montecarlo.csv and montecarlo.md are byte-identical; runs.csv has one row per flight with the
// drawn values (the same draws in both cells) and each flight flew exactly them; the summary
// equals a recomputation from runs.csv.
TEST_F(MonteCarloTest, TablesIdenticalForOneAndTwoThreads) {
  const SweepSpec spec = Parse(Small());
  ASSERT_TRUE(spec.montecarlo.enabled);
  EXPECT_FALSE(spec.figures);
  const std::vector<SweepRun> one = RunSweep(spec, 1);
  const std::vector<SweepRun> two = RunSweep(spec, 2);
  ASSERT_EQ(one.size(), 12u);
  const std::string d1 = (dir_ / "one").string(), d2 = (dir_ / "two").string();
  PrepareOutputDir(d1);
  PrepareOutputDir(d2);
  WriteSweepOutputs(d1, spec, one);
  WriteSweepOutputs(d2, spec, two);
  for (const char* f : {"/runs.csv", "/montecarlo.csv", "/montecarlo.md", "/runs/0011.json"}) {
    EXPECT_EQ(ReadAll(d1 + f), ReadAll(d2 + f)) << f;
  }
  // rows: the drawn values, the same in both cells, and flown
  for (int i = 0; i < 12; ++i) {
    EXPECT_EQ(one[i].cell, i / 6);
    EXPECT_EQ(one[i].sample, i % 6);
    EXPECT_EQ(one[i].draws, one[i % 6].draws);
    EXPECT_EQ(one[i].draws, DrawSample(spec.montecarlo, i % 6));
    EXPECT_EQ(one[i].scenario.mismatch.mass, std::stod(one[i].draws[0]));
    EXPECT_EQ(one[i].scenario.mismatch.inertia.z(), std::stod(one[i].draws[1]));
    EXPECT_EQ(std::to_string(one[i].scenario.seed), one[i].draws[2]);
  }
  EXPECT_EQ(one[7].scenario.controller, "bsc");
  std::istringstream csv(ReadAll(d1 + "/runs.csv"));
  std::string line;
  std::getline(csv, line);
  const std::vector<std::string> head = SplitCsvLine(line);
  // the drawn seed is "drawn_seed": no two columns share a name (it was "seed" twice)
  EXPECT_EQ(line.rfind("run,label,mass,wind,controller,actuation,seed,sample,mismatch.mass,"
                       "mismatch.inertia,drawn_seed,status,",
                       0),
            0u)
      << line;
  EXPECT_EQ(std::set<std::string>(head.begin(), head.end()).size(), head.size()) << line;
  const int iae_col = static_cast<int>(std::find(head.begin(), head.end(), "iae_total") - head.begin());
  const int status_col = static_cast<int>(std::find(head.begin(), head.end(), "status") - head.begin());
  std::vector<std::vector<double>> iae(2);
  int rows = 0;
  while (std::getline(csv, line)) {
    const std::vector<std::string> f = SplitCsvLine(line);
    EXPECT_EQ(f[8], one[rows].draws[0]);
    if (f[status_col] == "ok") iae[rows / 6].push_back(std::stod(f[iae_col]));
    ++rows;
  }
  EXPECT_EQ(rows, 12);
  const std::vector<MonteCarloCell> cells = SummarizeMonteCarlo(spec, one);
  ASSERT_EQ(cells.size(), 2u);
  EXPECT_EQ(cells[1].label, "controller=bsc");
  for (int c = 0; c < 2; ++c) {
    EXPECT_EQ(cells[c].flights, 6);
    EXPECT_EQ(cells[c].ok, static_cast<long long>(iae[c].size()));
    ASSERT_FALSE(iae[c].empty());
    std::sort(iae[c].begin(), iae[c].end());
    double sum = 0;
    for (double v : iae[c]) sum += v;
    const MonteCarloStat& st = cells[c].stats[6];
    ASSERT_EQ(MonteCarloMetrics()[6], "iae_total");
    // runs.csv holds 10 significant digits
    EXPECT_NEAR(st.mean, sum / iae[c].size(), 1e-9 * st.mean);
    EXPECT_NEAR(st.median, Percentile(iae[c], 0.5), 1e-9 * st.mean);
    EXPECT_NEAR(st.p5, Percentile(iae[c], 0.05), 1e-9 * st.mean);
    EXPECT_NEAR(st.p95, Percentile(iae[c], 0.95), 1e-9 * st.mean);
  }
  const std::string mc = ReadAll(d1 + "/montecarlo.csv");
  EXPECT_EQ(mc.rfind("cell,label,mass,wind,controller,actuation,seed,flights,ok,ok_fraction,"
                     "iae_x_mean,iae_x_median,iae_x_p5,iae_x_p95,",
                     0),
            0u)
      << mc;
  EXPECT_NE(ReadAll(d1 + "/montecarlo.md").find("Hyndman & Fan definition 7"), std::string::npos);
}

// GIVEN a Monte-Carlo cell whose flights end differently (the mass drawn in [1, 40] kg: above
// the rotors' 19.2 kg of lift the vehicle sinks and ends "crashed") WHEN its tables are written
// THEN montecarlo.csv's ok is the number of runs.csv rows of the cell with status ok, and
// ok_fraction = ok / flights exactly as printed (10 significant digits); the cell is mixed
// (0 < ok < flights), so a fraction of 0 or 1 cannot pass.
TEST_F(MonteCarloTest, OkFractionIsTheShareOfOkFlights) {
  const SweepSpec spec = Parse("base: " + ScenarioDir() + "/setpoint.yaml\n"
                               "set: {duration: 0.5}\n"
                               "plant: analytic\n"
                               "montecarlo:\n"
                               "  samples: 8\n"
                               "  seed: 3\n"
                               "  draw:\n"
                               "    mass: {uniform: [1, 40]}\n");
  const std::vector<SweepRun> runs = RunSweep(spec, 2);
  ASSERT_EQ(runs.size(), 8u);
  const std::string d = (dir_ / "mixed").string();
  PrepareOutputDir(d);
  WriteSweepOutputs(d, spec, runs);
  std::istringstream csv(ReadAll(d + "/runs.csv"));
  std::string line;
  std::getline(csv, line);
  const std::vector<std::string> head = SplitCsvLine(line);
  const auto status_col = std::find(head.begin(), head.end(), "status") - head.begin();
  long long ok = 0, rows = 0;
  while (std::getline(csv, line)) {
    ok += SplitCsvLine(line)[status_col] == "ok" ? 1 : 0;
    ++rows;
  }
  ASSERT_EQ(rows, 8);
  ASSERT_GT(ok, 0);
  ASSERT_LT(ok, 8);
  std::istringstream mc(ReadAll(d + "/montecarlo.csv"));
  std::getline(mc, line);
  const std::vector<std::string> mhead = SplitCsvLine(line);
  auto col = [&](const char* name) {
    return std::find(mhead.begin(), mhead.end(), name) - mhead.begin();
  };
  std::getline(mc, line);
  const std::vector<std::string> cell = SplitCsvLine(line);
  EXPECT_EQ(cell[col("flights")], "8");
  EXPECT_EQ(cell[col("ok")], std::to_string(ok));
  char expect[32];
  std::snprintf(expect, sizeof expect, "%.10g", static_cast<double>(ok) / 8.0);
  EXPECT_EQ(cell[col("ok_fraction")], expect) << line;
  std::printf("[ montecarlo ] %lld of 8 flights ok, ok_fraction %s\n", ok,
              cell[col("ok_fraction")].c_str());
}

// Bad Monte-Carlo sections are refused before any flight, naming the file, the line and the key.
TEST_F(MonteCarloTest, BadDistributionSpecsAreRefused) {
  const std::string file = (dir_ / "mc.yaml").string();
  auto error_of = [&](const std::string& mc) -> std::string {
    try {
      ExpandGrid(Parse("base: " + ScenarioDir() + "/circle.yaml\nplant: analytic\n"
                       "grid: {controller: [bsmc]}\nmontecarlo:\n" + mc));
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "accepted";
  };
  struct Case {
    std::string mc, expect;
  };
  const std::vector<Case> cases = {
      {"  samples: 3\n  draw: {mismatch.mass: {uniform: [1.2, 0.8]}}\n",
       ":6: key 'montecarlo.draw.mismatch.mass.uniform': needs a < b"},
      {"  samples: 3\n  draw: {mismatch.mass: {normal: [1, 0]}}\n",
       "key 'montecarlo.draw.mismatch.mass.normal': the standard deviation must be > 0"},
      {"  samples: 3\n  draw: {mismatch.mass: {lognormal: [0, -1]}}\n", "sigma must be > 0"},
      {"  samples: 3\n  draw: {mismatch.mass: {lognormal: [600, 20]}}\n", "would overflow"},
      {"  samples: 3\n  draw: {mismatch.mass: {gaussian: [0, 1]}}\n",
       "key 'montecarlo.draw.mismatch.mass.gaussian': unknown key"},
      {"  samples: 3\n  draw: {mismatch.mass: {uniform: [0.8, 1.2], normal: [1, 0.1]}}\n",
       "one distribution per key"},
      {"  samples: 3\n  draw: {mismatch.mass: {uniform: 3}}\n",
       "key 'montecarlo.draw.mismatch.mass.uniform': expected a list of 2 numbers"},
      {"  samples: 3\n  draw: {mismatch.mass: {uniform: [a, 1]}}\n", "not a finite number"},
      {"  samples: 3\n  draw: {seed: {integer: [0.5, 3]}}\n", "bounds must be integers"},
      {"  samples: 3\n  draw: {mismatch.mass: 1.1}\n", "key 'montecarlo.draw.mismatch.mass': expected a distribution"},
      {"  samples: 3\n  draw: {mismatch.mass: {}}\n", "no distribution"},
      {"  samples: 3\n  draw: {mismatch.mass: {uniform: [0.8, 1.2], size: 0}}\n", "key 'montecarlo.draw.mismatch.mass.size'"},
      {"  samples: 0\n  draw: {mismatch.mass: {uniform: [0.8, 1.2]}}\n", "key 'montecarlo.samples'"},
      {"  draw: {mismatch.mass: {uniform: [0.8, 1.2]}}\n", "key 'montecarlo.samples': required"},
      {"  samples: 3\n", "key 'montecarlo.draw': required"},
      {"  samples: 3\n  draw: {controller: {integer: [0, 1]}}\n", "also a grid axis"},
      {"  samples: 100000\n  draw: {mismatch.mass: {uniform: [0.8, 1.2]}}\n  seed: -1\n",
       "key 'montecarlo.seed'"},
      // a drawn value the scenario refuses: at the draw's line, naming the sample and the value
      {"  samples: 50\n  draw:\n    mismatch.mass: {normal: [1, 2]}\n",
       ":7: key 'montecarlo.draw.mismatch.mass': grid point 'controller=bsmc sample="},
      // the draw apps/studies/README.md once showed: half its flights start below the ground
      // (Z = 0), a quarter of them "crashed" at t = 0; refused at the draw's line
      {"  samples: 20\n  draw:\n    initial.position: {uniform: [-0.1, 0.1], size: 3}\n",
       ":7: key 'montecarlo.draw.initial.position': grid point 'controller=bsmc sample="},
      // an unknown scenario key, likewise
      {"  samples: 2\n  draw:\n    mismatch.mas: {uniform: [0.8, 1.2]}\n",
       ":7: key 'montecarlo.draw.mismatch.mas': grid point 'controller=bsmc sample=0' (drawn"},
  };
  for (const Case& c : cases) {
    const std::string e = error_of(c.mc);
    EXPECT_EQ(e.rfind(file, 0), 0u) << c.mc << " -> " << e;
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.mc << " -> " << e;
  }
  // with an envelope
  const std::string e = error_of("  samples: 3\n  draw: {mismatch.mass: {uniform: [0.8, 1.2]}}\n"
                                 "envelope: {min: 1, max: 2}\n");
  EXPECT_NE(e.find("not with 'envelope'"), std::string::npos) << e;
}

// The command line: a bad distribution exits 2 with the file:line message and writes nothing;
// the shipped study parses (every one of its 300 points checked) without flying.
TEST_F(MonteCarloTest, CommandLineRefusesBadSpecsAndParsesTheShippedStudy) {
  const std::string file = (dir_ / "bad.yaml").string();
  std::ofstream(file) << "base: " << ScenarioDir() << "/circle.yaml\nplant: analytic\n"
                      << "montecarlo:\n  samples: 3\n  draw:\n    mismatch.mass: {normal: [1, -1]}\n";
  const std::string out = (dir_ / "out").string();
  const testing_util::Result r =
      testing_util::Quadsim("sweep " + testing_util::Q(file) + " --out " + testing_util::Q(out));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(file + ":6: key 'montecarlo.draw.mismatch.mass.normal'"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
  const SweepSpec shipped =
      LoadSweepSpec(std::string(QUADSIM_SOURCE_DIR) + "/apps/studies/montecarlo_mismatch.yaml");
  EXPECT_EQ(shipped.montecarlo.samples, 100);
  ASSERT_EQ(shipped.montecarlo.draws.size(), 2u);
  const std::vector<SweepRun> runs = ExpandGrid(shipped);
  ASSERT_EQ(runs.size(), 300u);
  EXPECT_EQ(runs[299].scenario.controller, "bsc");
  for (const SweepRun& run : runs) {
    EXPECT_GE(run.scenario.mismatch.mass, 0.8);
    EXPECT_LT(run.scenario.mismatch.mass, 1.2);
  }
}

}  // namespace
}  // namespace quadsim
