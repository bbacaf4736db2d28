// quadsim run SCENARIO.yaml [--out DIR] [--no-video] [--set key=value ...] [--quiet]

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "apps/cli/cli.h"
#include "apps/cli/console.h"
#include "apps/cli/guard.h"
#include "apps/cli/out_dir.h"
#include "apps/io/input_error.h"
#include "apps/io/outputs.h"
#include "apps/run/runner.h"
#include "apps/io/scenario.h"
#include "apps/study/studies.h"
#include "controller/abi/law_call.h"
#include "controller/sim/columns.h"
#include "controller/sim/metrics.h"

namespace quadsim {
namespace {

// The rows of a run to the CSV stream and, with figures, to the figures' trace.
class RunRows : public RowSink {
 public:
  RunRows(CsvStream* csv, FigureTrace* trace) : csv_(csv), trace_(trace) {}
  void Row(const double* values, std::size_t n) override {
    csv_->Row(values, n);
    if (trace_ != nullptr) trace_->Row(values, n);
  }

 private:
  CsvStream* csv_;
  FigureTrace* trace_;
};

namespace fs = std::filesystem;

struct RunCliOptions {
  std::string scenario;
  std::string out;
  bool no_video = false;
  bool quiet = false;
  double time_limit = kDefaultLawCallTimeLimit;
  std::vector<std::string> sets;
};

std::string ProgressText(const std::string& name, const Progress& p, bool live) {
  const double frac = p.duration > 0 ? p.t / p.duration : 1.0;
  const double eta = frac > 1e-6 ? p.wall * (1.0 - frac) / frac : 0.0;
  char buf[200];
  if (live) {
    if (p.frames_total > 0) {
      std::snprintf(buf, sizeof buf, "  sim %7.2f / %.2f s  %3.0f%%  frames %d/%d  ETA %5.1f s",
                    p.t, p.duration, 100 * frac, p.frames, p.frames_total, eta);
    } else {
      std::snprintf(buf, sizeof buf, "  sim %7.2f / %.2f s  %3.0f%%  ETA %5.1f s", p.t,
                    p.duration, 100 * frac, eta);
    }
    return buf;
  }
  std::snprintf(buf, sizeof buf, "%s: sim %.2f / %.2f s (%.0f %%), %.1f s wall, ETA %.1f s",
                name.c_str(), p.t, p.duration, 100 * frac, p.wall, eta);
  std::string text = buf;
  if (p.frames_total > 0) {
    std::snprintf(buf, sizeof buf, ", frames %d/%d", p.frames, p.frames_total);
    text += buf;
  }
  return text;
}

// The run summary's line on the rotor commands that cannot be flown (docs/metrics.md).
std::string InfeasibleLine(const Scenario& s, const MetricsResult& m) {
  char buf[320];
  if (std::isnan(m.first_any_saturated)) {
    return "infeasible rotor commands: none (every rotor asked for 0 <= Omega <= Omega_max)";
  }
  std::string rotors;
  for (int i = 0; i < 4; ++i) {
    if (std::isnan(m.first_saturated[i])) continue;
    std::snprintf(buf, sizeof buf, "%s%d", rotors.empty() ? "" : ",", i + 1);
    rotors += buf;
  }
  std::snprintf(buf, sizeof buf,
                "infeasible rotor commands: rotors %s asked for Omega^2 < 0 or Omega > Omega_max "
                "during %.3f s (%.1f %% of the flight), first at t = %.3f s; %s",
                rotors.c_str(), m.time_any_saturated, 100.0 * m.any_saturated_fraction(),
                m.first_any_saturated,
                s.actuation == ActuationMode::kIdeal
                    ? "ideal actuation applied them anyway: not a physical flight"
                    : "the allocation and the motors limited them");
  return buf;
}

// The end-of-run table on stderr (terminal only): status, IAE, rise/settling, rotors, outputs.
void PrintSummary(const Scenario& s, const RunResult& r, const std::vector<std::string>& files) {
  std::fprintf(stderr, "\n%s: %s", s.name.c_str(), ToString(r.status));
  if (r.status_time >= 0) {
    std::fprintf(stderr, " at t = %.3f s (%s)", r.status_time,
                r.metrics.value("status_reason", std::string()).c_str());
  }
  std::fprintf(stderr, "\n\n  %-10s", "");
  for (int c = 0; c < kNumChannels; ++c) std::fprintf(stderr, "%10s", ChannelName(c));
  std::fprintf(stderr, "\n  %-10s", "IAE");
  for (int c = 0; c < kNumChannels; ++c) std::fprintf(stderr, "%10.4f", r.iae[c]);
  const auto& rise = r.metrics["rise_time"];
  const auto& settle = r.metrics["settling_time"];
  if (!rise.empty()) {
    std::fprintf(stderr, "\n  %-10s", "rise [s]");
    for (int c = 0; c < kNumChannels; ++c) {
      const std::string ch = ChannelName(c);
      if (rise.contains(ch)) {
        std::fprintf(stderr, "%10.4f", rise[ch].get<double>());
      } else {
        std::fprintf(stderr, "%10s", "-");
      }
    }
  }
  if (!settle.empty()) {
    std::fprintf(stderr, "\n  %-10s", "settle [s]");
    for (int c = 0; c < kNumChannels; ++c) {
      const std::string ch = ChannelName(c);
      if (settle.contains(ch)) {
        std::fprintf(stderr, "%10.4f", settle[ch].get<double>());
      } else {
        std::fprintf(stderr, "%10s", "-");
      }
    }
  }
  std::fprintf(stderr, "\n\n  peak rotor speed  %.1f rad/s (limit %.1f)\n", r.peak_rotor_speed,
              r.metrics["rotor"].value("omega_max", 0.0));
  std::fprintf(stderr, "  %s\n", InfeasibleLine(s, r.flight).c_str());
  std::fprintf(stderr, "  simulated %.2f s in %.2f s wall (%.*fx real time; set-up %.2f s)\n",
               r.t_end, r.wall_time - r.setup_time, r.real_time_factor < 10 ? 2 : 0,
               r.real_time_factor, r.setup_time);
  std::fprintf(stderr, "\n  outputs:\n");
  for (const auto& f : files) std::fprintf(stderr, "    %s\n", f.c_str());
}

// The final one-line status (always printed, apps/cli/console.h).
std::string StatusLine(const Scenario& s, const RunResult& r, const std::string& out_dir) {
  char buf[160];
  std::string line = s.name + ": " + ToString(r.status);
  if (r.status_time >= 0) {
    std::snprintf(buf, sizeof buf, " at t = %.3f s", r.status_time);
    line += buf;
    line += " (" + r.metrics.value("status_reason", std::string()) + ")";
  }
  double total = 0.0;
  for (int c = 0; c < kNumChannels; ++c) total += r.iae[c];
  std::snprintf(buf, sizeof buf, ", IAE total %.4f, %.2f s simulated in %.2f s wall", total,
                r.t_end, r.wall_time);
  return line + buf + "; outputs in " + out_dir;
}

int RunCommand(const RunCliOptions& o) {
  Console console(o.quiet);
  // 1. Everything the run needs is checked before any output exists.
  Scenario s;
  try {
    s = LoadScenario(o.scenario, o.sets);
    ValidateScenario(s);
    // Up front: what the airframe cannot do (always, like MuJoCo's warnings) and, unless -q,
    // which model values the scenario overrides (both are in metrics.json too).
    const AirframeReport report = CheckAirframe(s);
    for (const std::string& w : report.warnings) console.Warning(s.name, w);
    for (const std::string& w : report.flight_warnings) console.Warning(s.name, w);
    for (const std::string& n : report.OverrideNotes()) console.Note(s.name + ": " + n);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "quadsim: %s\n", e.what());
    return kExitBadInput;
  }
  const std::string out_dir = o.out.empty() ? (fs::path("out") / s.name).string() : o.out;
  std::unique_ptr<StagedOutputDir> out;
  try {
    out = std::make_unique<StagedOutputDir>(out_dir,
                                            std::vector<std::string>{"metrics.json",
                                                                     "timeseries.csv"});
  } catch (const OutputError& e) {
    std::fprintf(stderr, "quadsim: %s: key '--out': %s\n", EscapeControl(o.scenario).c_str(),
                 EscapeControl(e.what()).c_str());
    return kExitBadInput;
  }
  // The run writes into the staging folder; Commit() puts the files in place (apps/cli/out_dir.h).
  const std::string dir = out->stage();
  std::function<void()> cleanup = [&] { out.reset(); };

  const bool show = console.live();
  const bool video = !o.no_video && s.video.enabled;
  RunOptions ro;
  if (video) {
    ro.video_path = (fs::path(dir) / "video.mp4").string();
    ro.last_frame_path = (fs::path(dir) / "last_frame.png").string();
  }
  if (show) {
    std::fprintf(stderr, "quadsim: %s (%s, %s, %.1f s)\n", s.name.c_str(), s.controller.c_str(),
                 ToString(s.actuation), s.duration);
  }
  if (!o.quiet) {
    const std::string name = s.name;
    ro.progress = [&console, name, show](const Progress& p) {
      console.Progress(ProgressText(name, p, show));
    };
  }
  // timeseries.csv is written as the flight runs (under a temporary name until Commit), and the
  // figures are drawn from a bounded trace: no whole series is held, whatever the duration.
  const std::string csv_path = (fs::path(dir) / "timeseries.csv").string();
  std::unique_ptr<CsvStream> csv;
  try {
    csv = std::make_unique<CsvStream>(csv_path, TimeSeriesColumnNames(TimeSeriesGroups(s)),
                                      /*background=*/true);
  } catch (const OutputError& e) {
    const std::string line = out->FailureLine(e.what());
    cleanup();
    std::fprintf(stderr, "%s\n", line.c_str());
    return kExitInternal;
  }
  std::unique_ptr<FigureTrace> trace;
  if (s.figures) {
    trace = std::make_unique<FigureTrace>(TimeSeriesColumnNames(TimeSeriesGroups(s)));
  }
  RunRows rows(csv.get(), trace.get());
  ro.keep_timeseries = false;
  ro.rows = &rows;
  cleanup = [&] {
    csv.reset();  // removes its temporary file
    out.reset();
  };
  RunResult r;
  try {
    // a call into a library law has a time limit: one that never returns stops the process
    // naming the library, the call and the flight time (apps/cli/guard.h: the staging goes)
    const std::string library = s.law ? s.law->path() : std::string();
    LawCallWatchdog watchdog(s.law ? o.time_limit : 0.0, ThisThreadLawCall(),
                             [&](const char* function, double t) {
                               StopProcess(LawCallTimeLimitText(library, function, t,
                                                                o.time_limit),
                                           kExitInternal);
                             });
    r = RunScenario(s, ro);
  } catch (const ScenarioError& e) {
    cleanup();
    console.EndProgress();
    std::fprintf(stderr, "quadsim: %s\n", e.what());
    return kExitBadInput;
  }
  console.EndProgress();
  for (const std::string& w : r.warnings) console.Warning(s.name, "MuJoCo: " + w);
  if (r.status == FlightStatus::kError) {
    const std::string line = r.output_error ? out->FailureLine(r.error)
                                            : "quadsim: internal error: " + r.error;
    cleanup();
    std::fprintf(stderr, "%s\n", line.c_str());
    return kExitInternal;
  }
  // the summary says it on a terminal; elsewhere a flight that is not physical is a warning
  if (!show && s.actuation == ActuationMode::kIdeal && !std::isnan(r.flight.first_any_saturated)) {
    console.Warning(s.name, InfeasibleLine(s, r.flight));
  }

  std::vector<std::string> files;
  if (show) std::fprintf(stderr, "quadsim: writing outputs to %s\n", out_dir.c_str());
  try {
    if (video && r.frames > 0) {
      files.push_back(ro.video_path);
      files.push_back(ro.last_frame_path);
    }
    csv->Commit();
    files.push_back(csv_path);
    const std::string json = (fs::path(dir) / "metrics.json").string();
    WriteJson(json, r.metrics);
    files.push_back(json);
    if (s.figures) {
      std::string note;
      if (r.status != FlightStatus::kOk) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%s at t = %.3f s", ToString(r.status), r.status_time);
        note = buf;
      }
      for (const auto& f : WriteFigures(dir, *trace, s, note)) files.push_back(f);
    }
    out->Commit();
    for (auto& f : files) f = out->Final(f);
  } catch (const OutputConflict& e) {
    // a file of the user's where an output would go: refused, nothing written
    cleanup();
    std::fprintf(stderr, "quadsim: %s: key '--out': %s\n", EscapeControl(o.scenario).c_str(),
                 EscapeControl(e.what()).c_str());
    return kExitBadInput;
  } catch (const OutputError& e) {
    // an output that cannot be written (a full disk): the file and why; nothing is left
    const std::string line = out->FailureLine(e.what());
    cleanup();
    std::fprintf(stderr, "%s\n", line.c_str());
    return kExitInternal;
  } catch (const std::exception& e) {
    // No half-written output: the staging folder goes (the folder too if this run made it).
    cleanup();
    std::fprintf(stderr, "quadsim: internal error: %s\n", e.what());
    return kExitInternal;
  }
  if (show) {
    PrintSummary(s, r, files);
  } else {
    console.Status(StatusLine(s, r, out_dir));
  }
  return kExitOk;
}

}  // namespace

void AddTimeLimitOption(CLI::App* cmd, double* seconds) {
  cmd->add_option("--time-limit", *seconds,
                  "wall-clock seconds one call into a control-law library may take before its "
                  "flight is stopped (0: none; docs/own-law.md)")
      ->check(CLI::Range(0.0, 1e7))  // up to 115 days: std::chrono's nanoseconds stay in range
      ->capture_default_str();
}

void AddRunCommand(CLI::App& app, int* exit_code) {
  auto opts = std::make_shared<RunCliOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Fly one scenario and write CSV, JSON, figures, video");
  cmd->add_option("scenario", opts->scenario, "scenario YAML file (apps/scenarios/*.yaml)")
      ->required();
  cmd->add_option("--out", opts->out, "output folder (default out/<scenario name>)");
  cmd->add_flag("--no-video", opts->no_video, "skip video.mp4 and last_frame.png");
  cmd->add_option("--set", opts->sets,
                  "override a scenario key, e.g. --set mass=10 --set wind.amplitude=[1,2,3]")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  cmd->add_flag("--quiet,-q", opts->quiet,
                "no progress, notes or summary (warnings and the final status line stay)");
  AddTimeLimitOption(cmd, &opts->time_limit);
  cmd->callback([opts, exit_code] { *exit_code = RunCommand(*opts); });
}

}  // namespace quadsim
