// quadsim tune TUNE.yaml [--out DIR] [--threads N] [--set key=value ...] [--quiet]
//
// Particle swarm optimisation of controller gains (thesis §4.3) on a weighted set of scenarios;
// writes gains.yaml (usable by any scenario's `gains:`), convergence.csv/.png and tune.json.
// The TUNE.yaml format is in apps/studies/README.md.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "apps/cli/cli.h"
#include "apps/cli/console.h"
#include "apps/cli/out_dir.h"
#include "apps/io/input_error.h"
#include "apps/io/outputs.h"
#include "apps/study/study_tune.h"
#include "controller/sim/metrics.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;

struct TuneCliOptions {
  std::string file;
  std::string out;
  int threads = 0;
  bool quiet = false;
  double time_limit = kDefaultLawCallTimeLimit;
  std::vector<std::string> sets;
};

void PrintEvaluation(const char* what, const TuneSpec& spec, const TuneEvaluation& e) {
  std::printf("  %-22s J = %.6g\n", what, e.cost);
  for (std::size_t s = 0; s < spec.scenarios.size(); ++s) {
    const Flight& f = e.flights[s];
    std::printf("    %-40s %-8s", spec.scenarios[s].label.c_str(), ToString(f.status));
    if (f.ok()) {
      std::printf(" IAE");
      for (int c = 0; c < kNumChannels; ++c) std::printf(" %.4f", f.iae[c]);
    } else {
      std::printf(" at t = %.3f s (%s)", f.status_time, f.status_reason.c_str());
    }
    std::printf("  cost %.6g\n", e.costs[s]);
  }
}

int RunTuneCommand(const TuneCliOptions& o) {
  TuneSpec spec;
  try {
    spec = LoadTuneSpec(o.file, o.sets);
    spec.time_limit = o.time_limit;
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "quadsim: %s\n", e.what());
    return kExitBadInput;
  }
  const std::string out_dir =
      o.out.empty() ? (fs::path("out") / "tune" / fs::path(o.file).stem()).string() : o.out;
  std::unique_ptr<StagedOutputDir> out;
  try {
    out = std::make_unique<StagedOutputDir>(out_dir, std::vector<std::string>{"gains.yaml"});
  } catch (const OutputError& e) {
    std::fprintf(stderr, "quadsim: %s: key '--out': %s\n", EscapeControl(o.file).c_str(),
                 EscapeControl(e.what()).c_str());
    return kExitBadInput;
  }
  const std::string dir = out->stage();  // committed into out_dir when the tune finished
  Console console(o.quiet);
  const bool show = console.live();
  const std::string name = fs::path(o.file).filename().string();
  const int threads = ThreadsFor(kMaxThreads, o.threads);
  if (show) {
    std::fprintf(stderr,
                 "quadsim tune: %s, %zu gains, %zu scenario(s), swarm %d x %d iterations, "
                 "%s plant, %d thread(s)\n",
                 TuneLawName(spec).c_str(), spec.names.size(), spec.scenarios.size(),
                 spec.pso.swarm_size, spec.pso.iterations, ToString(spec.plant), threads);
  }
  auto progress = [&](const TuneProgress& p) {
    if (o.quiet) return;
    const double frac = p.evaluations_total > 0
                            ? static_cast<double>(p.evaluations) / p.evaluations_total
                            : 1.0;
    const double eta = frac > 1e-9 ? p.wall * (1.0 - frac) / frac : 0.0;
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  show ? "  iteration %4d/%d  best J %-12.6g flights %lld/%lld  %6.1f s  "
                         "ETA %6.1f s"
                       : ": iteration %d/%d, best J %.6g, flights %lld/%lld, %.1f s wall, "
                         "ETA %.1f s",
                  p.iteration, p.iterations, p.best, p.evaluations, p.evaluations_total, p.wall,
                  eta);
    console.Progress(show ? std::string(buf) : name + buf);
  };
  TuneResult result;
  std::vector<std::string> files;
  try {
    result = RunTune(spec, threads, progress);
    console.EndProgress();
    files = WriteTuneOutputs(dir, spec, result, out->dir());
    out->Commit();
    for (auto& f : files) f = out->Final(f);
  } catch (const ScenarioError& e) {
    console.EndProgress();
    std::fprintf(stderr, "quadsim: %s\n", e.what());
    out.reset();
    return kExitBadInput;
  } catch (const OutputConflict& e) {
    console.EndProgress();
    std::fprintf(stderr, "quadsim: %s: key '--out': %s\n", EscapeControl(o.file).c_str(),
                 EscapeControl(e.what()).c_str());
    out.reset();
    return kExitBadInput;
  } catch (const OutputError& e) {
    console.EndProgress();
    std::fprintf(stderr, "%s\n", out->FailureLine(e.what()).c_str());
    out.reset();
    return kExitInternal;
  } catch (const std::exception& e) {
    console.EndProgress();
    std::fprintf(stderr, "quadsim: internal error: %s\n", e.what());
    out.reset();
    return kExitInternal;
  }
  std::printf("\n%s tuned on the %s plant in %.1f s (%lld flights, %d threads)\n",
              TuneLawName(spec).c_str(), ToString(spec.plant), result.wall_time, result.flights,
              result.threads);
  PrintEvaluation("start gains:", spec, result.start_eval);
  PrintEvaluation("tuned gains:", spec, result.best_eval);
  if (result.verified) {
    std::printf("  on the MuJoCo plant:\n");
    PrintEvaluation("start gains (MuJoCo):", spec, result.start_verify);
    PrintEvaluation("tuned gains (MuJoCo):", spec, result.best_verify);
  }
  std::printf("\n  outputs:\n");
  for (const auto& f : files) std::printf("    %s\n", f.c_str());
  std::fflush(stdout);
  char buf[200];
  std::snprintf(buf, sizeof buf, ": J %.6g -> %.6g, %lld flights in %.1f s wall",
                result.start_eval.cost, result.best_eval.cost, result.flights, result.wall_time);
  console.Status(name + buf + "; outputs in " + out_dir);
  return kExitOk;
}

}  // namespace

void AddTuneCommand(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand(
      "tune", "particle swarm optimisation of controller gains (thesis 4.3) on a weighted set "
              "of scenarios; writes a gains file");
  auto opts = std::make_shared<TuneCliOptions>();
  cmd->add_option("TUNE", opts->file, "tune file (apps/studies/README.md)")->required();
  cmd->add_option("--out", opts->out, "output folder (default out/tune/<file stem>)");
  cmd->add_option("--threads", opts->threads, "parallel flights (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--set", opts->sets, "override a tune-file key, e.g. pso.iterations=10");
  cmd->add_flag("--quiet,-q", opts->quiet,
                "no progress output (warnings and the final status line stay)");
  AddTimeLimitOption(cmd, &opts->time_limit);
  cmd->callback([opts, exit_code] { *exit_code = RunTuneCommand(*opts); });
}

}  // namespace quadsim
