// quadsim sweep SWEEP.yaml [--out DIR] [--threads N] [--set key=value ...] [--quiet]
//
// A grid of flights over mass, wind level, controller, actuation mode and seed around a base
// scenario, in parallel (runs.csv, runs/NNNN.json, overlay figures), or with an `envelope:`
// section the load envelope by bisection (envelope.csv, envelope.md). See apps/studies/README.md.

#include <chrono>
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
#include "apps/study/study_sweep.h"
#include "controller/sim/metrics.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;

struct SweepCliOptions {
  std::string file;
  std::string out;
  int threads = 0;
  bool quiet = false;
  double time_limit = kDefaultLawCallTimeLimit;
  std::vector<std::string> sets;
};

int RunSweepCommand(const SweepCliOptions& o) {
  SweepSpec spec;
  try {
    spec = LoadSweepSpec(o.file, o.sets);
    spec.time_limit = o.time_limit;
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "quadsim: %s\n", e.what());
    return kExitBadInput;
  }
  const std::string out_dir =
      o.out.empty() ? (fs::path("out") / "sweep" / fs::path(o.file).stem()).string() : o.out;
  std::unique_ptr<StagedOutputDir> out;
  try {
    out = std::make_unique<StagedOutputDir>(
        out_dir, std::vector<std::string>{spec.envelope.enabled ? "envelope.csv" : "runs.csv"});
  } catch (const OutputError& e) {
    std::fprintf(stderr, "quadsim: %s: key '--out': %s\n", EscapeControl(o.file).c_str(),
                 EscapeControl(e.what()).c_str());
    return kExitBadInput;
  }
  const std::string dir = out->stage();  // committed into out_dir when the sweep finished
  auto cleanup = [&] { out.reset(); };
  Console console(o.quiet);
  const bool show = console.live();
  const int threads = ThreadsFor(kMaxThreads, o.threads);
  const std::string name = fs::path(o.file).filename().string();
  auto progress = [&](const SweepProgress& p) {
    if (o.quiet) return;
    const double frac = p.total > 0 ? std::min(1.0, static_cast<double>(p.done) / p.total) : 1.0;
    const double eta = frac > 1e-9 ? p.wall * (1.0 - frac) / frac : 0.0;
    char buf[200];
    std::snprintf(buf, sizeof buf, show ? "  flights %d/%s%d  %6.1f s  ETA %6.1f s"
                                        : ": flights %d/%s%d, %.1f s wall, ETA %.1f s",
                  p.done, spec.envelope.enabled ? "~" : "", p.total, p.wall, eta);
    console.Progress(show ? std::string(buf) : name + buf);
  };
  std::vector<std::string> files;
  std::string status;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    if (spec.envelope.enabled) {
      if (show) {
        std::fprintf(stderr, "quadsim sweep: load envelope of %s, %s plant, %d thread(s)\n",
                     spec.base_file.c_str(), ToString(spec.plant), threads);
      }
      const std::vector<EnvelopeRow> rows = RunEnvelope(spec, threads, progress);
      console.EndProgress();
      status = std::to_string(rows.size()) + " load envelope row(s)";
      files = WriteEnvelopeOutputs(dir, spec, rows);
      std::printf("\nload envelope (%s plant): largest mass that tracks, kg\n",
                  ToString(spec.plant));
      std::printf("  %-10s %-12s %-9s %-5s %10s %12s %8s\n", "wind", "controller", "actuation",
                  "seed", "limit", "first fail", "thesis");
      for (const auto& r : rows) {
        std::printf("  %-10s %-12s %-9s %-5s %10s %12s %8s\n", r.values[0].c_str(),
                    r.values[1].c_str(), r.values[2].c_str(), r.values[3].c_str(),
                    std::isnan(r.limit.limit) ? "none" : FormatFixed(r.limit.limit, 1).c_str(),
                    std::isnan(r.limit.first_fail) ? "-"
                                                   : FormatFixed(r.limit.first_fail, 1).c_str(),
                    ThesisLoadClaim(r.probes.empty() ? r.values[1]
                                                     : r.probes[0].scenario.controller,
                                    r.values[0]).c_str());
      }
    } else {
      if (show) {
        std::fprintf(stderr, "quadsim sweep: %s, %s plant, %d thread(s)\n",
                     spec.base_file.c_str(), ToString(spec.plant), threads);
      }
      const std::vector<SweepRun> runs = RunSweep(spec, threads, progress);
      console.EndProgress();
      std::size_t ok = 0;
      for (const SweepRun& r : runs) ok += r.flight.ok() ? 1 : 0;
      status = std::to_string(runs.size()) + " flights, " + std::to_string(ok) + " ok";
      files = WriteSweepOutputs(dir, spec, runs);
      if (spec.montecarlo.enabled) {
        std::printf("\nMonte-Carlo: %zu flights (%lld samples per cell, %s plant); IAE total "
                    "over the flights ok\n", runs.size(), spec.montecarlo.samples,
                    ToString(spec.plant));
        std::printf("  %-40s %8s %10s %10s %10s %10s\n", "cell", "ok", "mean", "median", "p5",
                    "p95");
        for (const MonteCarloCell& c : SummarizeMonteCarlo(spec, runs)) {
          const MonteCarloStat& st = c.stats[6];  // iae_total
          std::printf("  %-40s %7.1f%% %10.4f %10.4f %10.4f %10.4f\n", c.label.c_str(),
                      100.0 * static_cast<double>(c.ok) / static_cast<double>(c.flights),
                      st.mean, st.median, st.p5, st.p95);
        }
      } else {
        std::printf("\n%zu flights (%s plant)\n", runs.size(), ToString(spec.plant));
        std::printf("  %-4s %-48s %-9s %9s %9s %9s %9s %10s\n", "run", "label", "status", "IAE x",
                    "IAE y", "IAE z", "IAE psi", "peak w");
        for (const auto& r : runs) {
          const Flight& f = r.flight;
          std::printf("  %-4d %-48s %-9s %9.4f %9.4f %9.4f %9.4f %10.1f\n", r.index,
                      r.label.c_str(), ToString(f.status), f.iae[0], f.iae[1], f.iae[2], f.iae[5],
                      f.peak_rotor_speed);
        }
      }
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json j;
    j["file"] = o.file;
    j["base"] = spec.base_file;
    j["plant"] = ToString(spec.plant);
    j["threads"] = threads;
    j["wall_time"] = wall;
    j["envelope"] = spec.envelope.enabled;
    if (spec.montecarlo.enabled) {
      j["montecarlo"] = {{"samples", spec.montecarlo.samples}, {"seed", spec.montecarlo.seed}};
    }
    for (auto& f : files) f = out->Final(f);
    j["outputs"] = files;
    const std::string sj = (fs::path(dir) / "sweep.json").string();
    WriteJson(sj, j);
    files.push_back(out->Final(sj));
    out->Commit();
    std::printf("\n  %.1f s wall on %d thread(s)\n  outputs:\n", wall, threads);
    for (const auto& f : files) std::printf("    %s\n", f.c_str());
    std::fflush(stdout);
    char wall_text[64];
    std::snprintf(wall_text, sizeof wall_text, " in %.1f s wall", wall);
    console.Status(name + ": " + status + wall_text + "; outputs in " + out_dir);
  } catch (const ScenarioError& e) {
    console.EndProgress();
    std::fprintf(stderr, "quadsim: %s\n", e.what());
    cleanup();
    return kExitBadInput;
  } catch (const OutputConflict& e) {
    console.EndProgress();
    std::fprintf(stderr, "quadsim: %s: key '--out': %s\n", EscapeControl(o.file).c_str(),
                 EscapeControl(e.what()).c_str());
    cleanup();
    return kExitBadInput;
  } catch (const OutputError& e) {
    console.EndProgress();
    std::fprintf(stderr, "%s\n", out->FailureLine(e.what()).c_str());
    cleanup();
    return kExitInternal;
  } catch (const std::exception& e) {
    console.EndProgress();
    std::fprintf(stderr, "quadsim: internal error: %s\n", e.what());
    cleanup();
    return kExitInternal;
  }
  return kExitOk;
}

}  // namespace

void AddSweepCommand(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand(
      "sweep", "grid of flights over mass, wind, controller, actuation, seed or any scenario "
               "key, in parallel; or the load envelope by bisection (apps/studies/README.md)");
  auto opts = std::make_shared<SweepCliOptions>();
  cmd->add_option("SWEEP", opts->file, "sweep file (apps/studies/README.md)")->required();
  cmd->add_option("--out", opts->out, "output folder (default out/sweep/<file stem>)");
  cmd->add_option("--threads", opts->threads, "parallel flights (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--set", opts->sets, "override a sweep-file key, e.g. set.duration=5");
  cmd->add_flag("--quiet,-q", opts->quiet,
                "no progress output (warnings and the final status line stay)");
  AddTimeLimitOption(cmd, &opts->time_limit);
  cmd->callback([opts, exit_code] { *exit_code = RunSweepCommand(*opts); });
}

}  // namespace quadsim
