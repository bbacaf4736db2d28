// quadsim compare [--out DIR] [--threads N] [--plant P] [--actuation A] [--mass KG]
//                 [--heavy-mass KG] [--duration S] [--scenario FILE]
//                 [--gains-bsmc F] [--gains-smc F] [--gains-bsc F] [--zoom T0,T1] [--quiet]
//                 [--law LIB.so[,name=value...]]...
//
// BSMC vs SMC vs BSC on the thesis circle (thesis Table 5-5, Figs. 5.37-5.41).
// See apps/studies/README.md.

#include <cmath>
#include <algorithm>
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
#include "apps/study/study_compare.h"
#include "controller/sim/metrics.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;

struct CompareCliOptions {
  CompareSpec spec;
  std::string plant = "mujoco";
  std::vector<double> zoom;
  std::string out;
  int threads = 0;
  bool quiet = false;
};

int RunCompareCommand(CompareCliOptions o) {
  CompareSpec& spec = o.spec;
  if (!ParseStudyPlant(o.plant, &spec.plant)) {
    std::fprintf(stderr, "quadsim compare: key '--plant': '%s' is not one of: mujoco, analytic\n",
                 o.plant.c_str());
    return kExitBadInput;
  }
  if (!o.zoom.empty()) {
    if (o.zoom.size() != 2 || !(o.zoom[1] > o.zoom[0])) {
      std::fprintf(stderr, "quadsim compare: key '--zoom': expected T0,T1 with T1 > T0\n");
      return kExitBadInput;
    }
    spec.zoom_t0 = o.zoom[0];
    spec.zoom_t1 = o.zoom[1];
  }
  std::vector<CompareRun> runs;
  try {
    runs = PrepareCompare(spec);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "quadsim: %s\n", e.what());
    return kExitBadInput;
  }
  // The zoomed figures need a window inside the run: an explicit --zoom outside it is refused,
  // the default (10-10.1 s) moves into a shorter run (its middle, 0.1 s or less).
  const double duration = runs.front().scenario.duration;
  if (!o.zoom.empty() && (spec.zoom_t0 < 0 || spec.zoom_t1 > duration)) {
    std::fprintf(stderr,
                 "quadsim compare: key '--zoom': the window %g,%g s lies outside the run "
                 "(0 to %g s, see --duration)\n",
                 spec.zoom_t0, spec.zoom_t1, duration);
    return kExitBadInput;
  }
  if (o.zoom.empty() && spec.zoom_t1 > duration) {
    const double width = std::min(spec.zoom_t1 - spec.zoom_t0, 0.5 * duration);
    spec.zoom_t0 = 0.5 * (duration - width);
    spec.zoom_t1 = spec.zoom_t0 + width;
  }
  const std::string out_dir = o.out.empty() ? (fs::path("out") / "compare").string() : o.out;
  std::unique_ptr<StagedOutputDir> out;
  try {
    out = std::make_unique<StagedOutputDir>(out_dir, std::vector<std::string>{"compare.csv"});
  } catch (const OutputError& e) {
    std::fprintf(stderr, "quadsim compare: key '--out': %s\n", EscapeControl(e.what()).c_str());
    return kExitBadInput;
  }
  const std::string dir = out->stage();  // committed into out_dir when the flights are written
  Console console(o.quiet);
  const bool show = console.live();
  const int threads = ThreadsFor(kMaxThreads, o.threads);
  if (show) {
    std::fprintf(stderr, "quadsim compare: %zu flights of %.0f s on the %s plant, %d thread(s)\n",
                 runs.size(), runs.front().scenario.duration, ToString(spec.plant), threads);
  }
  std::vector<std::string> files;
  try {
    RunCompare(&runs, spec, threads);
    files = WriteCompareOutputs(dir, spec, runs);
    out->Commit();
    for (auto& f : files) f = out->Final(f);
  } catch (const OutputConflict& e) {
    std::fprintf(stderr, "quadsim compare: key '--out': %s\n", EscapeControl(e.what()).c_str());
    out.reset();
    return kExitBadInput;
  } catch (const OutputError& e) {
    std::fprintf(stderr, "%s\n", out->FailureLine(e.what()).c_str());
    out.reset();
    return kExitInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadsim: internal error: %s\n", EscapeControl(e.what()).c_str());
    out.reset();  // nothing left behind: the staging folder goes, and the folder if it was new
    return kExitInternal;
  }
  std::printf("\n  %-14s %6s %-9s", "controller", "mass", "status");
  for (int c = 0; c < kNumChannels; ++c) std::printf(" %8s", ChannelName(c));
  std::printf(" %9s %9s %9s %9s %9s %8s\n", "IAE sum", "chat T", "chat tphi", "chat tth",
              "chat tpsi", "peak w");
  for (const auto& r : runs) {
    const Flight& f = r.flight;
    std::printf("  %-14s %6.1f %-9s", r.name.c_str(), r.mass, ToString(f.status));
    for (int c = 0; c < kNumChannels; ++c) std::printf(" %8.4f", f.iae[c]);
    std::printf(" %9.4f %9.1f %9.3f %9.3f %9.3f %8.1f\n", f.iae_total(), f.chattering[0],
                f.chattering[1], f.chattering[2], f.chattering[3], f.peak_rotor_speed);
  }
  std::printf("\n  outputs:\n");
  for (const auto& f : files) std::printf("    %s\n", f.c_str());
  std::fflush(stdout);
  std::size_t ok = 0;
  for (const auto& r : runs) ok += r.flight.ok() ? 1 : 0;
  console.Status("compare: " + std::to_string(runs.size()) + " flights, " + std::to_string(ok) +
                 " ok; outputs in " + out_dir);
  return kExitOk;
}

}  // namespace

void AddCompareCommand(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand(
      "compare", "BSMC vs SMC vs BSC on the thesis circle (thesis Table 5-5, Figs. 5.37-5.41)");
  auto opts = std::make_shared<CompareCliOptions>();
  cmd->add_option("--out", opts->out, "output folder (default out/compare)");
  cmd->add_option("--threads", opts->threads, "parallel flights (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--plant", opts->plant, "mujoco (default) | analytic");
  cmd->add_option("--actuation", opts->spec.actuation, "ideal | bldc (default: the scenario's)")
      ->check(CLI::IsMember({"ideal", "bldc"}));
  cmd->add_option("--mass", opts->spec.mass, "kg (default 1.5)")->check(CLI::PositiveNumber);
  cmd->add_option("--heavy-mass", opts->spec.heavy_mass,
                  "kg, SMC's second flight (Fig. 5.40; default 12, 0 = none)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--duration", opts->spec.duration, "s (default: the scenario's, 50)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--scenario", opts->spec.scenario,
                  "base scenario (default apps/scenarios/circle.yaml)");
  cmd->add_option("--gains-bsmc", opts->spec.gains_bsmc, "gains file (default apps/gains/thesis.yaml)");
  cmd->add_option("--gains-smc", opts->spec.gains_smc, "gains file (default apps/gains/smc.yaml)");
  cmd->add_option("--gains-bsc", opts->spec.gains_bsc, "gains file (default apps/gains/bsc.yaml)");
  cmd->add_option("--zoom", opts->zoom, "window of the zoomed control figures, s (default 10,10.1)")
      ->delimiter(',');
  cmd->add_option("--law", opts->spec.laws,
                  "LIB.so[,name=value,...]: also fly a law loaded through the C ABI "
                  "(docs/own-law.md); repeatable");
  cmd->add_flag("!--no-hold", opts->spec.hold,
                "skip the zero-order-hold (digital controller) flights on the analytic plant");
  cmd->add_flag("--quiet,-q", opts->quiet,
                "no progress output (warnings and the final status line stay)");
  AddTimeLimitOption(cmd, &opts->spec.time_limit);
  cmd->callback([opts, exit_code] { *exit_code = RunCompareCommand(*opts); });
}

}  // namespace quadsim
