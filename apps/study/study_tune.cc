#include "apps/study/study_tune.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>

#include "apps/io/outputs.h"
#include "apps/run/runner.h"
#include "controller/sim/metrics.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;

const char* ToString(PerformanceIndex p) {
  switch (p) {
    case PerformanceIndex::kIae: return "iae";
    case PerformanceIndex::kIse: return "ise";
    case PerformanceIndex::kItae: return "itae";
    case PerformanceIndex::kItse: return "itse";
  }
  return "iae";
}

const Channels& IndexOf(const Flight& f, PerformanceIndex p) {
  switch (p) {
    case PerformanceIndex::kIae: return f.iae;
    case PerformanceIndex::kIse: return f.ise;
    case PerformanceIndex::kItae: return f.itae;
    case PerformanceIndex::kItse: return f.itse;
  }
  return f.iae;
}

std::string Num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

std::string GnuplotQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

double Median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }),
          v.end());
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

nlohmann::json EvaluationJson(const TuneSpec& spec, const TuneEvaluation& e) {
  nlohmann::json j;
  j["objective"] = e.cost;
  j["scenarios"] = nlohmann::json::array();
  for (std::size_t s = 0; s < spec.scenarios.size() && s < e.flights.size(); ++s) {
    nlohmann::json f = FlightJson(e.flights[s]);
    f["label"] = spec.scenarios[s].label;
    f["weight"] = spec.scenarios[s].weight;
    f["cost"] = e.costs[s];
    j["scenarios"].push_back(f);
  }
  return j;
}

}  // namespace

TuneSpec ParseTuneSpec(const std::string& text, const std::string& file, const std::string& dir,
                       const std::vector<std::string>& overrides) {
  InputReader r = InputReader::Parse(text, file, dir, overrides);
  TuneSpec spec;
  spec.file = file;
  if (YAML::Node n = r.Get("controller"); n.IsDefined() && n.IsMap()) {
    const LawChoice choice = ReadLawChoice(r, n);
    spec.law_library = choice.law;
    for (const LawParam& p : choice.law->params()) {
      const auto it = choice.params.find(p.name);
      spec.law_start[p.name] = it != choice.params.end() ? it->second : p.default_value;
    }
    for (const char* key : {"gains", "gains_override"}) {
      if (r.Has(key)) {
        r.Fail(key, r.node()[key],
               "applies to the built-in laws (bsmc, smc, bsc), not to the loaded law '" +
                   choice.law->name() + "': use controller.params");
      }
    }
  } else {
    const std::string c = r.Choice("controller", "bsmc", {"bsmc", "smc", "bsc"});
    if (!ParseControlLaw(c, &spec.law)) r.Fail("controller", n, "unknown controller");
  }
  spec.start = Gains::Default(spec.law);
  if (!spec.law_library) {
    YAML::Node n = r.Get("gains");
    spec.start_file = r.ExistingFile("gains");
    if (!spec.start_file.empty()) {
      spec.start = LoadGains(spec.start_file, spec.law);
      if (spec.start.law() != spec.law) {
        r.Fail("gains", n, std::string("the gains file is for controller '") +
                               ToString(spec.start.law()) + "', the tune file says '" +
                               ToString(spec.law) + "'");
      }
    }
  }
  if (!spec.law_library && r.Has("gains_override")) {
    InputReader g = r.Child("gains_override");
    for (const std::string& k : g.Keys()) {
      YAML::Node v = g.Get(k);
      if (!v.IsDefined()) continue;
      const std::string error = spec.start.Apply({{k, g.ToScalar(k, v)}});
      if (!error.empty()) g.Fail(k, v, error);
    }
  }
  {
    const std::string error = spec.start.Validate();
    if (!error.empty()) r.Fail("gains", r.node()["gains"], error);
  }
  spec.init = r.Choice("init", "random", {"random", "start", "around_start"});
  spec.init_spread = r.Number("init_spread", 1.0, 1e-6, 1e6);
  spec.verify = r.Bool("verify", true);

  // Tuned gains (or a loaded law's declared parameters) and bounds.
  std::vector<std::string> all = spec.start.Names();
  const std::string what = spec.law_library ? "parameter" : "gain";
  if (spec.law_library) {
    all.clear();
    for (const LawParam& p : spec.law_library->params()) all.push_back(p.name);
    if (all.empty()) {
      r.Fail("controller", r.node()["controller"],
             "the loaded law '" + spec.law_library->name() + "' declares no parameter to tune");
    }
  }
  {
    YAML::Node n = r.Get("tune");
    if (!n.IsDefined() || (n.IsScalar() && n.Scalar() == "all")) {
      spec.names = all;
    } else if (n.IsSequence() && n.size() > 0) {
      for (std::size_t i = 0; i < n.size(); ++i) {
        const std::string name = r.ToScalar("tune", n[i]);
        if (std::find(all.begin(), all.end(), name) == all.end()) {
          std::string list;
          for (const auto& a : all) list += (list.empty() ? "" : ", ") + a;
          r.Fail("tune", n[i], "'" + name + "' is not a " + what + " of " + TuneLawName(spec) +
                                   " (" + what + "s: " + list + ")");
        }
        if (std::find(spec.names.begin(), spec.names.end(), name) != spec.names.end()) {
          r.Fail("tune", n[i], "'" + name + "' is listed twice");
        }
        spec.names.push_back(name);
      }
    } else {
      r.Fail("tune", n, "expected 'all' or a non-empty list of " + what + " names, got " +
                            InputReader::Describe(n));
    }
  }
  for (const auto& name : spec.names) {
    spec.index.push_back(static_cast<int>(std::find(all.begin(), all.end(), name) - all.begin()));
  }
  double lo = 0.0, hi = 100.0;  // thesis §4.3 search range
  auto read_bounds = [&](InputReader& rr, const std::string& k, const YAML::Node& n, double* l,
                         double* h) {
    const std::vector<double> b = rr.ToNumbers(k, n);
    if (b.size() != 2) rr.Fail(k, n, "expected [lower, upper]");
    if (!spec.law_library && b[0] < 0) {
      rr.Fail(k, n, "gains must be >= 0: lower bound " + Num(b[0]));
    }
    if (!(b[1] > b[0])) rr.Fail(k, n, "upper bound must be above the lower bound");
    *l = b[0];
    *h = b[1];
  };
  {
    YAML::Node n = r.Get("bounds");
    if (n.IsDefined()) read_bounds(r, "bounds", n, &lo, &hi);
  }
  spec.pso.lower = Eigen::VectorXd::Constant(static_cast<int>(spec.names.size()), lo);
  spec.pso.upper = Eigen::VectorXd::Constant(static_cast<int>(spec.names.size()), hi);
  if (spec.law_library) {
    // The declared bounds, unless `bounds` narrows them all (bounds_override: one).
    const bool given = r.node()["bounds"].IsDefined();
    for (std::size_t i = 0; i < spec.names.size(); ++i) {
      const LawParam& p = spec.law_library->params()[spec.law_library->Find(spec.names[i])];
      if (given && (lo < p.lower || hi > p.upper)) {
        r.Fail("bounds", r.node()["bounds"],
               "[" + Num(lo) + ", " + Num(hi) + "] leaves the bounds [" + Num(p.lower) + ", " +
                   Num(p.upper) + "] law '" + spec.law_library->name() + "' declares for '" +
                   p.name + "'");
      }
      if (!given) {
        spec.pso.lower[i] = p.lower;
        spec.pso.upper[i] = p.upper;
      }
    }
  }
  if (r.Has("bounds_override")) {
    InputReader b = r.Child("bounds_override");
    for (const std::string& k : b.Keys()) {
      YAML::Node v = b.Get(k);
      const auto pos = std::find(spec.names.begin(), spec.names.end(), k);
      if (pos == spec.names.end()) b.Fail(k, v, "not a tuned gain (see 'tune')");
      const int i = static_cast<int>(pos - spec.names.begin());
      read_bounds(b, k, v, &spec.pso.lower[i], &spec.pso.upper[i]);
      if (spec.law_library) {
        const LawParam& p = spec.law_library->params()[spec.law_library->Find(k)];
        if (spec.pso.lower[i] < p.lower || spec.pso.upper[i] > p.upper) {
          b.Fail(k, v, "leaves the bounds [" + Num(p.lower) + ", " + Num(p.upper) + "] law '" +
                           spec.law_library->name() + "' declares");
        }
      }
    }
  }

  {
    YAML::Node n = r.Get("plant");
    const std::string p = r.Choice("plant", "analytic", {"analytic", "mujoco"});
    ParseStudyPlant(p, &spec.plant);
  }
  std::vector<std::string> common;  // overrides applied to every scenario
  if (spec.law_library) {
    common.push_back("controller=" + LawChoiceYaml(*spec.law_library, spec.law_start));
  } else {
    common.push_back(std::string("controller=") + ToString(spec.law));
  }
  common.push_back("gains=~");
  common.push_back("gains_override=~");
  common.push_back("switching=~");
  if (r.Has("actuation")) {
    common.push_back("actuation=" + r.Choice("actuation", "ideal", {"ideal", "bldc"}));
  }
  if (r.Has("duration")) {
    common.push_back("duration=" + Num(r.Number("duration", 20.0, 1e-3, 36000.0)));
  }

  if (r.Has("objective")) {
    InputReader o = r.Child("objective");
    const std::string idx = o.Choice("index", "iae", {"iae", "ise", "itae", "itse"});
    spec.performance = idx == "ise"    ? PerformanceIndex::kIse
                       : idx == "itae" ? PerformanceIndex::kItae
                       : idx == "itse" ? PerformanceIndex::kItse
                                       : PerformanceIndex::kIae;
    if (o.Has("weights")) {
      InputReader w = o.Child("weights");
      for (int c = 0; c < kNumChannels; ++c) {
        spec.channel_weights[c] = w.Number(ChannelName(c), 1.0, 0.0, 1e9);
      }
      w.Finish();
    }
    spec.failure_penalty = o.Number("failure_penalty", spec.failure_penalty, 1e-9, 1e30);
    o.Finish();
  }

  {
    YAML::Node n = r.Get("scenarios");
    if (!n.IsDefined() || !n.IsSequence() || n.size() == 0) {
      r.Fail("scenarios", n, "expected a non-empty list of {file, weight, set}");
    }
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string key = "scenarios[" + std::to_string(i) + "]";
      InputReader e = r.Sub(n[i], key);
      YAML::Node fn = e.Get("file");
      if (!fn.IsDefined()) e.Fail("file", n[i], "required (a scenario file)");
      const std::string path = e.ExistingFile("file");
      TuneScenario ts;
      ts.weight = e.Number("weight", 1.0, 0.0, 1e9);
      std::vector<std::string> sets = common;
      ts.label = fs::path(path).stem().string();
      if (e.Has("set")) {
        InputReader st = e.Child("set");
        const YAML::Node& set = st.node();
        for (const std::string& k : st.Keys()) {
          st.Get(k);
          sets.push_back(k + "=" + YamlFlow(set[k]));
          ts.label += " " + k + "=" + YamlFlow(set[k]);
        }
      }
      e.Finish();
      try {
        ts.scenario = LoadScenarioFileRelative(path, sets);
        ValidateScenario(ts.scenario);
      } catch (const ScenarioError& err) {
        e.Fail("file", fn, err.what());
      }
      spec.scenarios.push_back(std::move(ts));
    }
    double total = 0;
    for (const auto& s : spec.scenarios) total += s.weight;
    if (!(total > 0)) r.Fail("scenarios", n, "the weights sum to zero");
  }

  if (r.Has("pso")) {
    InputReader p = r.Child("pso");
    spec.pso.swarm_size = static_cast<int>(p.Integer("swarm", 40, 1, 100000));
    spec.pso.iterations = static_cast<int>(p.Integer("iterations", 100, 0, 1000000));
    spec.pso.seed = static_cast<std::uint64_t>(
        p.Integer("seed", 1, 0, std::numeric_limits<long long>::max()));
    spec.pso.inertia = p.Number("inertia", spec.pso.inertia, 0.0, 2.0);
    spec.pso.cognitive = p.Number("cognitive", spec.pso.cognitive, 0.0, 10.0);
    spec.pso.social = p.Number("social", spec.pso.social, 0.0, 10.0);
    spec.pso.velocity_fraction =
        p.Number("velocity_fraction", spec.pso.velocity_fraction, 1e-6, 1.0);
    p.Finish();
  }
  if (spec.init != "random") {
    const int dim = static_cast<int>(spec.names.size());
    const Eigen::VectorXd x0 = StartPoint(spec);
    spec.pso.initial = {x0};
    if (spec.init == "around_start") {
      // Own generator (seeded from the PSO seed), so the PSO's own draws are unchanged.
      std::mt19937_64 rng(spec.pso.seed ^ 0x9E3779B97F4A7C15ULL);
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      const double log_f = std::log1p(spec.init_spread);
      for (int k = 1; k < spec.pso.swarm_size; ++k) {
        Eigen::VectorXd x(dim);
        for (int i = 0; i < dim; ++i) {
          const double u = unit(rng);
          x[i] = x0[i] > 0 ? x0[i] * std::exp(log_f * (2.0 * u - 1.0)) : spec.init_spread * u;
        }
        spec.pso.initial.push_back(x);
      }
    }
  }
  const std::string err = spec.pso.Validate();
  if (!err.empty()) r.Fail("pso", r.node()["pso"], err);
  r.Finish();
  return spec;
}

TuneSpec LoadTuneSpec(const std::string& path, const std::vector<std::string>& overrides) {
  // InputReader::Load does the file checks; re-read through Parse for one code path.
  InputReader probe = InputReader::Load(path, {}, "study file");
  std::ifstream in(path);
  std::stringstream buf;
  buf << in.rdbuf();
  return ParseTuneSpec(buf.str(), path, probe.dir(), overrides);
}

Gains GainsAt(const TuneSpec& spec, const Eigen::VectorXd& x) {
  Eigen::VectorXd v = spec.start.ToVector();
  for (std::size_t i = 0; i < spec.index.size(); ++i) v[spec.index[i]] = x[i];
  Gains g = spec.start;
  g.FromVector(v);
  return g;
}

std::map<std::string, double> LawParamsAt(const TuneSpec& spec, const Eigen::VectorXd& x) {
  std::map<std::string, double> p = spec.law_start;
  for (std::size_t i = 0; i < spec.names.size(); ++i) p[spec.names[i]] = x[i];
  return p;
}

Eigen::VectorXd StartPoint(const TuneSpec& spec) {
  const int dim = static_cast<int>(spec.names.size());
  Eigen::VectorXd x0(dim);
  if (spec.law_library) {
    for (int i = 0; i < dim; ++i) x0[i] = spec.law_start.at(spec.names[i]);
  } else {
    const Eigen::VectorXd v = spec.start.ToVector();
    for (int i = 0; i < dim; ++i) x0[i] = v[spec.index[i]];
  }
  return x0;
}

std::string TuneLawName(const TuneSpec& spec) {
  return spec.law_library ? spec.law_library->name() : std::string(ToString(spec.law));
}

double FlightCost(const TuneSpec& spec, const Flight& f) {
  const double p = spec.failure_penalty;
  if (f.ok()) {
    const Channels& idx = IndexOf(f, spec.performance);
    double c = 0.0;
    for (int k = 0; k < kNumChannels; ++k) c += spec.channel_weights[k] * idx[k];
    if (std::isfinite(c)) return c;
    return 2.0 * p;
  }
  const double frac =
      f.duration > 0 && f.status_time > 0 ? std::min(1.0, f.status_time / f.duration) : 0.0;
  return p * (2.0 - frac);
}

namespace {

// With the gains g, or (law_params non-null) the loaded law's parameters.
Flight FlyWith(const TuneSpec& spec, const TuneScenario& ts, const Gains& g, StudyPlant plant,
               const std::map<std::string, double>* law_params = nullptr) {
  Scenario s = ts.scenario;
  if (law_params != nullptr) {
    s.law_params = *law_params;
  } else {
    s.gains = g;
  }
  FlyOptions o;
  o.plant = plant;
  o.final_error = false;
  o.time_limit = spec.time_limit;
  return Fly(s, o);
}

}  // namespace

TuneEvaluation EvaluateGains(const TuneSpec& spec, const Gains& gains, StudyPlant plant,
                             int threads) {
  TuneEvaluation e;
  const int m = static_cast<int>(spec.scenarios.size());
  e.flights.resize(m);
  e.costs.resize(m);
  ParallelFor(m, threads, [&](int s) {
    e.flights[s] = FlyWith(spec, spec.scenarios[s], gains, plant);
    e.costs[s] = FlightCost(spec, e.flights[s]);
  });
  for (int s = 0; s < m; ++s) e.cost += spec.scenarios[s].weight * e.costs[s];
  return e;
}

TuneEvaluation EvaluateLawParams(const TuneSpec& spec, const std::map<std::string, double>& params,
                                 StudyPlant plant, int threads) {
  TuneEvaluation e;
  const int m = static_cast<int>(spec.scenarios.size());
  e.flights.resize(m);
  e.costs.resize(m);
  ParallelFor(m, threads, [&](int s) {
    e.flights[s] = FlyWith(spec, spec.scenarios[s], spec.start, plant, &params);
    e.costs[s] = FlightCost(spec, e.flights[s]);
  });
  for (int s = 0; s < m; ++s) e.cost += spec.scenarios[s].weight * e.costs[s];
  return e;
}

TuneResult RunTune(const TuneSpec& spec, int threads,
                   const std::function<void(const TuneProgress&)>& progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  auto wall = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  };
  TuneResult result;
  result.threads = threads <= 0 ? DefaultThreadCount() : threads;
  const int m = static_cast<int>(spec.scenarios.size());
  const bool law = spec.law_library != nullptr;
  auto evaluate = [&](const Gains& g, const std::map<std::string, double>& p, StudyPlant plant) {
    return law ? EvaluateLawParams(spec, p, plant, result.threads)
               : EvaluateGains(spec, g, plant, result.threads);
  };
  result.start_eval = evaluate(spec.start, spec.law_start, spec.plant);
  result.flights += m;
  const long long total =
      static_cast<long long>(spec.pso.swarm_size) * (spec.pso.iterations + 1) * m + 2LL * m;
  int batch = 0;
  double best_so_far = std::numeric_limits<double>::infinity();
  auto cost = [&](const std::vector<Eigen::VectorXd>& xs, std::vector<double>* costs) {
    const int n = static_cast<int>(xs.size());
    std::vector<Gains> gains;
    std::vector<std::map<std::string, double>> params;
    gains.reserve(n);
    for (const auto& x : xs) {
      if (law) {
        params.push_back(LawParamsAt(spec, x));
      } else {
        gains.push_back(GainsAt(spec, x));
      }
    }
    std::vector<double> c(static_cast<std::size_t>(n) * m);
    std::vector<char> failed(static_cast<std::size_t>(n) * m, 0);
    ParallelFor(n * m, result.threads, [&](int job) {
      const int i = job / m, s = job % m;
      const Flight f = law ? FlyWith(spec, spec.scenarios[s], spec.start, spec.plant, &params[i])
                           : FlyWith(spec, spec.scenarios[s], gains[i], spec.plant);
      c[job] = FlightCost(spec, f);
      failed[job] = f.ok() ? 0 : 1;
    });
    int n_failed = 0;
    for (int i = 0; i < n; ++i) {
      double j = 0.0;
      bool any_failed = false;
      for (int s = 0; s < m; ++s) {
        j += spec.scenarios[s].weight * c[static_cast<std::size_t>(i) * m + s];
        any_failed = any_failed || failed[static_cast<std::size_t>(i) * m + s];
      }
      (*costs)[i] = j;
      n_failed += any_failed ? 1 : 0;
    }
    result.flights += static_cast<long long>(n) * m;
    result.swarm_median.push_back(Median(*costs));
    result.swarm_failed_fraction.push_back(static_cast<double>(n_failed) / n);
    for (double v : *costs) best_so_far = std::min(best_so_far, v);
    if (progress) {
      TuneProgress p;
      p.iteration = batch;
      p.iterations = spec.pso.iterations;
      p.best = best_so_far;
      p.evaluations = result.flights;
      p.evaluations_total = total;
      p.wall = wall();
      progress(p);
    }
    ++batch;
  };
  result.pso = RunPso(spec.pso, cost);
  result.best = GainsAt(spec, result.pso.best);
  if (law) result.best_params = LawParamsAt(spec, result.pso.best);
  result.best_eval = evaluate(result.best, result.best_params, spec.plant);
  result.flights += m;
  if (spec.verify && spec.plant != StudyPlant::kMujoco) {
    result.start_verify = evaluate(spec.start, spec.law_start, StudyPlant::kMujoco);
    result.best_verify = evaluate(result.best, result.best_params, StudyPlant::kMujoco);
    result.verified = true;
    result.flights += 2LL * m;
  }
  result.wall_time = wall();
  return result;
}

std::string GainsFileText(const TuneSpec& spec, const TuneResult& result,
                          const std::string& gains_dir) {
  std::ostringstream os;
  os << "# " << TuneLawName(spec) << (spec.law_library ? " parameters" : " gains")
     << " tuned by `quadsim tune " << spec.file
     << "` (particle swarm optimisation, thesis 4.3).\n";
  os << "# PSO: swarm " << spec.pso.swarm_size << ", iterations " << spec.pso.iterations
     << ", seed " << spec.pso.seed << ", w " << spec.pso.inertia << ", c1 "
     << spec.pso.cognitive << ", c2 " << spec.pso.social << "; bounds ["
     << spec.pso.lower.minCoeff() << ", " << spec.pso.upper.maxCoeff() << "]; plant "
     << ToString(spec.plant) << ".\n";
  os << "# Objective: weighted sum of " << ToString(spec.performance)
     << " over x, y, z, phi, theta, psi on:\n";
  for (const auto& s : spec.scenarios) {
    os << "#   " << s.label << " (weight " << s.weight << ", " << ToString(s.scenario.actuation)
       << ", " << s.scenario.duration << " s)\n";
  }
  os << "# Start gains (" << (spec.start_file.empty() ? "built-in defaults" : spec.start_file)
     << "): J = " << Num(result.start_eval.cost) << "; these gains: J = "
     << Num(result.best_eval.cost) << ".\n";
  if (result.verified) {
    os << "# On the MuJoCo plant: start J = " << Num(result.start_verify.cost)
       << ", these gains J = " << Num(result.best_verify.cost) << ".\n";
  }
  if (spec.law_library) {
    // The scenario key that flies them.
    std::string path = spec.law_library->path();
    if (!gains_dir.empty()) {
      std::error_code ec;
      const fs::path rel = fs::proximate(fs::absolute(path, ec), fs::absolute(gains_dir, ec), ec);
      if (!ec && !rel.empty()) path = rel.string();
    }
    os << "# For a scenario: controller: {plugin: LIB, params: {...}} with these values (the\n"
       << "# library's path is relative to this file's folder).\n";
    os << "controller:\n  plugin: " << YamlQuoted(path) << "\n  params:\n";
    for (const auto& [k, v] : result.best_params) os << "    " << k << ": " << Num(v) << "\n";
    return os.str();
  }
  const std::map<std::string, std::string> params = result.best.ToParamMap();
  os << "controller: " << ToString(spec.law) << "\n";
  const std::vector<std::string> names = result.best.Names();
  for (const auto& n : names) {
    auto it = params.find(n);
    if (it != params.end()) os << n << ": " << it->second << "\n";
  }
  for (const auto& [k, v] : params) {
    if (k == "controller" || std::find(names.begin(), names.end(), k) != names.end()) continue;
    os << k << ": " << v << "\n";
  }
  return os.str();
}

std::vector<std::string> WriteTuneOutputs(const std::string& dir, const TuneSpec& spec,
                                          const TuneResult& result,
                                          const std::string& final_dir) {
  std::vector<std::string> files;
  const std::string gains = (fs::path(dir) / "gains.yaml").string();
  const std::string text = GainsFileText(spec, result, final_dir.empty() ? dir : final_dir);
  WriteFileAtomic(gains, text);
  files.push_back(gains);

  const std::string csv = (fs::path(dir) / "convergence.csv").string();
  WriteFileAtomic(csv, [&](std::ostream& out) {
    out << "iteration,best_cost,swarm_median,failed_fraction,flights\n";
    const long long per = static_cast<long long>(spec.pso.swarm_size) *
                          static_cast<long long>(spec.scenarios.size());
    for (std::size_t i = 0; i < result.pso.history.size(); ++i) {
      out << i << "," << Num(result.pso.history[i]) << ","
          << (i < result.swarm_median.size() ? Num(result.swarm_median[i]) : "") << ","
          << (i < result.swarm_failed_fraction.size() ? Num(result.swarm_failed_fraction[i])
                                                      : "")
          << "," << per * static_cast<long long>(i + 1) << "\n";
    }
  });
  files.push_back(csv);

  // Convergence curve (thesis Fig. 4.2): best objective per iteration, with the swarm median.
  const std::string png = (fs::path(dir) / "convergence.png").string();
  {
    TimeSeries ts;
    ts.columns = {"t", "best", "median"};
    bool positive = true;
    for (std::size_t i = 0; i < result.pso.history.size(); ++i) {
      const double b = result.pso.history[i];
      const double med = i < result.swarm_median.size() ? result.swarm_median[i] : NAN;
      ts.data.insert(ts.data.end(), {static_cast<double>(i), b, med});
      if (std::isfinite(b) && b <= 0) positive = false;
      if (std::isfinite(med) && med <= 0) positive = false;
    }
    std::ostringstream title;
    title << "PSO convergence: " << ToString(spec.law) << ", "
          << ToString(spec.performance) << " objective, swarm " << spec.pso.swarm_size
          << ", seed " << spec.pso.seed;
    // Custom plot: iterations on x, log y.
    const std::string data = (fs::path(dir) / ".convergence.dat.tmp").string();
    WriteFileAtomic(data, [&](std::ostream& out) {
      for (std::size_t i = 0; i < ts.rows(); ++i) {
        const double ff =
            i < result.swarm_failed_fraction.size() ? result.swarm_failed_fraction[i] : NAN;
        out << ts.At(i, 0) << " " << Num(ts.At(i, 1)) << " "
            << (std::isfinite(ts.At(i, 2)) ? Num(ts.At(i, 2)) : std::string("NaN")) << " "
            << (std::isfinite(ff) ? Num(ff) : std::string("NaN")) << "\n";
      }
    });
    const std::string tmp = (fs::path(dir) / ".convergence.png.tmp").string();
    std::ostringstream gp;
    gp << "set terminal pngcairo size 1000,650 enhanced font 'Sans,11'\n"
       << "set output " << GnuplotQuote(tmp) << "\n"
       << "set datafile missing 'NaN'\nset grid\nset key top right box opaque\n"
       << (positive ? "set logscale y\n" : "") << "set title " << GnuplotQuote(title.str())
       << "\n"
       << "set xlabel 'iteration'\nset ylabel 'best objective J (lower is better)'\n"
       << "set y2label 'particles whose flights all stay up [%]'\nset y2range [0:100]\n"
       << "set y2tics\nset ytics nomirror\n"
       << "plot " << GnuplotQuote(data) << " using 1:2 with linespoints lw 2 pt 7 ps 0.5"
       << " lc rgb '#d95f02' title 'best (gbest)', " << GnuplotQuote(data)
       << " using 1:(100*(1-$4)) axes x1y2 with lines lw 1 dt 2 lc rgb '#1b63c6'"
       << " title 'swarm flying [%]'\n"
       << "unset output\n";
    try {
      RunGnuplot(png, gp.str());
    } catch (...) {
      std::remove(data.c_str());
      std::remove(tmp.c_str());
      throw;
    }
    std::remove(data.c_str());
    std::error_code ec;
    fs::rename(tmp, png, ec);
    if (ec) throw OutputError(png + ": cannot rename: " + ec.message());
    files.push_back(png);
  }

  nlohmann::json j;
  j["file"] = spec.file;
  j["controller"] = TuneLawName(spec);
  if (spec.law_library) {
    j["controller_plugin"] = {{"library", spec.law_library->path()},
                              {"start", spec.law_start},
                              {"best", result.best_params}};
  }
  j["plant"] = ToString(spec.plant);
  j["objective"] = {{"index", ToString(spec.performance)},
                    {"channel_weights", spec.channel_weights},
                    {"failure_penalty", spec.failure_penalty}};
  j["pso"] = {{"swarm", spec.pso.swarm_size},     {"iterations", spec.pso.iterations},
              {"seed", spec.pso.seed},            {"inertia", spec.pso.inertia},
              {"cognitive", spec.pso.cognitive},  {"social", spec.pso.social},
              {"velocity_fraction", spec.pso.velocity_fraction},
              {"init", spec.init},
              {"init_spread", spec.init_spread}};
  j["tuned"] = nlohmann::json::array();
  for (std::size_t i = 0; i < spec.names.size(); ++i) {
    j["tuned"].push_back({{"name", spec.names[i]},
                          {"lower", spec.pso.lower[i]},
                          {"upper", spec.pso.upper[i]},
                          {"start", StartPoint(spec)[i]},
                          {"best", result.pso.best[i]}});
  }
  j["start_gains_file"] = spec.start_file;
  j["start"] = EvaluationJson(spec, result.start_eval);
  j["best"] = EvaluationJson(spec, result.best_eval);
  if (result.verified) {
    j["verify_mujoco"] = {{"start", EvaluationJson(spec, result.start_verify)},
                          {"best", EvaluationJson(spec, result.best_verify)}};
  }
  j["history"] = result.pso.history;
  j["swarm_median"] = result.swarm_median;
  j["evaluations"] = result.pso.evaluations;
  j["flights"] = result.flights;
  j["threads"] = result.threads;
  j["wall_time"] = result.wall_time;
  const std::string json = (fs::path(dir) / "tune.json").string();
  WriteJson(json, j);
  files.push_back(json);
  return files;
}

}  // namespace quadsim
