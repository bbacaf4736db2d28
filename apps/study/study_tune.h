// `quadsim tune TUNE.yaml`: particle swarm optimisation of controller gains (thesis §4.3) on a
// weighted set of scenarios. The file format is documented in apps/studies/README.md.
//
// Objective (lower is better), for a gain vector g:
//   J(g) = sum_s weight_s * cost_s(g)
//   cost_s = sum_c w_c * index_c       when the flight of scenario s ends "ok"
//            P * (2 - t_fail / D)      when it diverged, crashed or failed at t_fail (of D)
// where index is the IAE (thesis) or ISE/ITAE/ITSE of channel c in (x, y, z, phi, theta, psi)
// and P the failure penalty (default 1000, far above any flying cost): every flying gain set
// beats every failing one, and among failing ones the longer flight is better, which gives the
// swarm a slope towards stability (needed in bldc mode, where most random gains diverge).
// The (4.53) limits are always on: the controller clamps T and tau to them.
//
// Determinism: the PSO is seeded (controller/tune/pso.h) and every flight is deterministic; flights
// run in parallel but are written by index and summed in a fixed order, so the result is
// bit-identical for any thread count.
#ifndef QUADSIM_APPS_STUDY_TUNE_H_
#define QUADSIM_APPS_STUDY_TUNE_H_

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "apps/io/scenario.h"
#include "apps/study/studies.h"
#include "controller/control/gains.h"
#include "controller/tune/pso.h"

namespace quadsim {

enum class PerformanceIndex { kIae, kIse, kItae, kItse };

struct TuneScenario {
  std::string label;   // file stem plus overrides, for tables
  double weight = 1.0;
  Scenario scenario;   // resolved, with the tune's actuation and duration applied
};

struct TuneSpec {
  // s of wall time one flight of a control-law library may take (0: none; FlyOptions; set by
  // the command line's --time-limit)
  double time_limit = kDefaultLawCallTimeLimit;
  std::string file;              // the TUNE.yaml (for messages and the gains file header)
  ControlLaw law = ControlLaw::kBsmc;
  Gains start;                   // starting gains: untuned settings and the reference point
  std::string start_file;        // where they came from ("" = the law's built-in defaults)
  // Initial swarm: "random" (uniform in the bounds, thesis), "start" (particle 0 = the start
  // gains, the rest uniform) or "around_start" (particle 0 = start, the rest log-uniform within
  // a factor (1 + init_spread) of each start gain; zero start gains uniform in [0, init_spread]).
  std::string init = "random";
  double init_spread = 1.0;
  // A loaded law (`controller: {plugin: LIB.so, params: {...}}`, controller/abi/): the tune
  // searches its declared parameters, within its declared bounds; `start` is then unused and
  // law_start holds every declared parameter at its start value (the params, else default).
  std::shared_ptr<const LawLibrary> law_library;
  std::map<std::string, double> law_start;
  std::vector<std::string> names;  // tuned gains (Gains::Names() order subset) or law params
  std::vector<int> index;          // their positions in Gains::ToVector()
  PsoConfig pso;                   // bounds per tuned gain, swarm, iterations, seed...
  StudyPlant plant = StudyPlant::kAnalytic;
  PerformanceIndex performance = PerformanceIndex::kIae;
  std::array<double, 6> channel_weights{{1, 1, 1, 1, 1, 1}};  // x, y, z, phi, theta, psi
  double failure_penalty = 1000.0;
  bool verify = true;  // re-fly start and best gains on MuJoCo at the end
  std::vector<TuneScenario> scenarios;
};

// Reads TUNE.yaml with `--set` overrides. Throws ScenarioError (file, line, key, problem).
TuneSpec LoadTuneSpec(const std::string& path, const std::vector<std::string>& overrides = {});
TuneSpec ParseTuneSpec(const std::string& text, const std::string& file, const std::string& dir,
                       const std::vector<std::string>& overrides = {});

// The gains of a position of the search space (start gains with the tuned entries replaced).
Gains GainsAt(const TuneSpec& spec, const Eigen::VectorXd& x);

// A loaded law's parameters at a position of the search space (law_start with the tuned
// entries replaced).
std::map<std::string, double> LawParamsAt(const TuneSpec& spec, const Eigen::VectorXd& x);
// The start position (the start value of every tuned gain or parameter).
Eigen::VectorXd StartPoint(const TuneSpec& spec);
// "bsmc" | "smc" | "bsc" or the loaded law's name.
std::string TuneLawName(const TuneSpec& spec);

// Cost of one flight (see the file comment).
double FlightCost(const TuneSpec& spec, const Flight& f);

struct TuneEvaluation {
  double cost = 0.0;                 // J(g)
  std::vector<Flight> flights;       // per scenario
  std::vector<double> costs;         // per scenario, unweighted
};

// J(g) of one gain set, flights on `threads` threads, on `plant`.
TuneEvaluation EvaluateGains(const TuneSpec& spec, const Gains& gains, StudyPlant plant,
                             int threads);
// J of one parameter set of the loaded law (spec.law_library).
TuneEvaluation EvaluateLawParams(const TuneSpec& spec, const std::map<std::string, double>& params,
                                 StudyPlant plant, int threads);

struct TuneProgress {
  int iteration = 0;    // 0 = initial swarm, then 1..iterations
  int iterations = 0;
  double best = 0.0;    // best cost so far
  long long evaluations = 0;  // flights so far
  long long evaluations_total = 0;
  double wall = 0.0;    // s
};

struct TuneResult {
  PsoResult pso;
  Gains best;                                     // built-in laws
  std::map<std::string, double> best_params;      // a loaded law: every declared parameter
  TuneEvaluation start_eval, best_eval;           // on spec.plant
  bool verified = false;
  TuneEvaluation start_verify, best_verify;       // on MuJoCo when spec.verify
  std::vector<double> swarm_median;               // median finite particle cost per iteration
  std::vector<double> swarm_failed_fraction;      // fraction of particles with a failed flight
  double wall_time = 0.0;
  int threads = 1;
  long long flights = 0;
};

// Runs the PSO. progress (may be empty) is called after the initial swarm and every iteration.
TuneResult RunTune(const TuneSpec& spec, int threads,
                   const std::function<void(const TuneProgress&)>& progress = nullptr);

// The gains file (same format as apps/gains/*.yaml, loadable by any scenario's `gains:`). For a
// law library, its `controller: {plugin: ...}` path is written relative to `gains_dir`, the
// folder the file will live in (paths inside a file are relative to its folder); as loaded
// when `gains_dir` is empty.
std::string GainsFileText(const TuneSpec& spec, const TuneResult& result,
                          const std::string& gains_dir = {});

// Writes gains.yaml, convergence.csv, convergence.png, tune.json into dir (atomically each).
// `final_dir`: where the files end up when dir is a staging folder (the library path of
// gains.yaml is relative to it); empty: dir. Returns the paths written.
std::vector<std::string> WriteTuneOutputs(const std::string& dir, const TuneSpec& spec,
                                          const TuneResult& result,
                                          const std::string& final_dir = {});

}  // namespace quadsim

#endif  // QUADSIM_APPS_STUDY_TUNE_H_
