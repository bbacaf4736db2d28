// Studies: many flights of one scenario family, in parallel, deterministically (thesis §4.3,
// §5.4, §5.5). The building blocks of `quadsim sweep`, `quadsim compare` and `quadsim tune`:
//
//   - ParallelFor: std::thread work sharing; every job writes its result by index, so a study
//     gives bit-identical results with any number of threads.
//   - Fly: one scenario on the MuJoCo plant (RunScenario) or on the analytic plant (the same
//     FlightLoop on AnalyticPlant::StepRK4, no MuJoCo stepping; about 3x faster), returning the
//     metrics the studies tabulate and optionally a decimated trace for overlay figures.
//   - Overlay figures (gnuplot, pngcairo) of several traces against their reference.
//
// The study files (SWEEP.yaml, TUNE.yaml) are documented in apps/studies/README.md.
#ifndef QUADSIM_APPS_STUDIES_H_
#define QUADSIM_APPS_STUDIES_H_

#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "apps/run/runner.h"
#include "controller/tune/parallel_for.h"
#include "apps/io/input_reader.h"
#include "apps/io/scenario.h"

namespace quadsim {

// ---------------------------------------------------------------------------------------------
// One flight

enum class StudyPlant {
  kMujoco,    // RunScenario: the MuJoCo plant with the plugin (the product)
  kAnalytic,  // the analytic plant (3.40)/(3.42) with the same FlightLoop (fast; no ground)
};
const char* ToString(StudyPlant plant);
bool ParseStudyPlant(const std::string& text, StudyPlant* plant);

// Columns of Flight::trace, in this order (docs/contracts.md names).
const std::vector<std::string>& TraceColumns();

// The time limit of one call into a control-law library (--time-limit, docs/own-law.md): a call
// that has not returned after this many seconds of wall time stops its flight. Time outside the
// library's calls (the plant, video, files) does not count.
constexpr double kDefaultLawCallTimeLimit = 600.0;
// "control law library 'L': quadsim_law_compute did not return within its time limit of 1 s
// wall (--time-limit), at t = 0.05 s" (t < 0 or NaN: no time).
std::string LawCallTimeLimitText(const std::string& library, const char* function, double t,
                                 double limit);

struct FlyOptions {
  StudyPlant plant = StudyPlant::kMujoco;
  // > 0: keep a trace with a row every trace_dt seconds (rounded to whole steps; trace_dt <= dt
  // keeps every step). 0: no trace.
  double trace_dt = 0.0;
  // Fraction of the duration at the end of the run over which final_error is measured.
  double final_window = 0.2;
  // Compute final_error (needs the full series from the MuJoCo runner: more memory).
  bool final_error = true;
  // The controller's timing is the scenario's (`control_rate`, `control_delay`) on both plants.
  const std::atomic<bool>* cancel = nullptr;
  // Which flights fly in a forked child process (apps/study/isolated_flight.h), so that a
  // control-law library that crashes or never returns costs its flight, not the study; the
  // results are byte-identical to a flight in the process. kLibraryLaws: the flights of a
  // scenario with a library law; kAll: every flight (a study that mixes library and built-in
  // laws: no thread of the parent then holds a lock a child needs).
  enum class Isolation { kNone, kLibraryLaws, kAll };
  Isolation isolation = Isolation::kLibraryLaws;
  // s of wall time one call into a control-law library may take before the flight is stopped
  // (0: none; LawCallWatchdog): an isolated flight then ends with status error.
  double time_limit = kDefaultLawCallTimeLimit;
};

struct Flight {
  FlightStatus status = FlightStatus::kOk;  // kError: the run failed (see error)
  double status_time = -1.0;  // s, when the status was set (-1 for ok)
  std::string status_reason;  // e.g. "Z < 0" (empty for ok)
  std::string error;          // internal error message when status == kError
  double duration = 0.0;      // s, the scenario's duration
  double t_end = 0.0;         // s, simulated time reached
  Channels iae = Channels::Zero(), ise = Channels::Zero();
  Channels itae = Channels::Zero(), itse = Channels::Zero();
  // Total variation per second of T [N/s], tau_phi, tau_theta, tau_psi [N m/s] (docs/metrics.md).
  Eigen::Vector4d chattering = Eigen::Vector4d::Zero();
  double peak_rotor_speed = 0.0;  // rad/s, max over rotors and time
  double time_saturated = 0.0;    // s, max over rotors of the time the command was infeasible
  // m, max |p - p_des| over the last final_window of the duration; NaN when the run did not
  // reach that window or it was not computed.
  double final_error = NAN;
  double wall_time = 0.0;  // s
  TimeSeries trace;        // TraceColumns(), empty unless FlyOptions::trace_dt > 0

  bool ok() const { return status == FlightStatus::kOk; }
  // Sum of the IAE of the six channels.
  double iae_total() const { return iae.sum(); }
};

// Flies `scenario` (mass, controller, gains, wind, actuation ... as resolved) on the chosen
// plant. Bad input throws ScenarioError; internal failures give status kError. Thread-safe.
// On the analytic plant the run stops at the first non-ok status, as the MuJoCo runner does,
// and starts from the scenario's initial state with the rotors at the scenario's initial
// speeds (default: hover speed), like the runner.
Flight Fly(const Scenario& scenario, const FlyOptions& options = {});

// The airframe the plant of `scenario` has (the MJCF with the scenario's mass and actuation
// mode, times its `mismatch`: the true vehicle). Cached; thread-safe. Throws ScenarioError when the model does not load.
Airframe StudyPlantAirframe(const Scenario& scenario);

// The metrics of a flight as JSON (status, status_time, iae/ise/itae/itse per channel,
// chattering, peak rotor speed, final error, t_end, wall_time).
nlohmann::json FlightJson(const Flight& f);

// ---------------------------------------------------------------------------------------------
// Figures

// One curve of an overlay figure.
struct OverlayCurve {
  std::string title;      // legend entry
  const TimeSeries* trace;  // TraceColumns() (or any series with the named columns)
};

// A panel: the column plotted for every curve, and optionally the reference column, dashed: once
// in black when every curve has the same reference, else each distinct one in the colour of the
// first curve that has it (DistinctReferences).
struct OverlayPanel {
  std::string ylabel;
  std::string column;
  std::string reference;  // "" for none
};

// The curves whose reference (the named columns, every row) an overlay draws: the first curve,
// then each curve whose reference differs from those of all the curves before it (a swept key
// that moves the reference, e.g. trajectory.z, gives one per value). Bit-for-bit comparison:
// equal references come from the same trajectory evaluated at the same times.
std::vector<std::size_t> DistinctReferences(const std::vector<OverlayCurve>& curves,
                                            const std::vector<std::string>& columns);

// Writes one PNG with one panel per row (time on the x axis), every curve in every panel.
// x_range: [t0, t1] to zoom (t1 <= t0: whole run). Throws OutputError when gnuplot fails.
void WriteOverlayFigure(const std::string& path, const std::string& title,
                        const std::vector<OverlayCurve>& curves,
                        const std::vector<OverlayPanel>& panels, double t0 = 0.0,
                        double t1 = 0.0);

// A 3D path figure (X, Y, Z) of every curve with the first curve's reference.
void WritePath3dFigure(const std::string& path, const std::string& title,
                       const std::vector<OverlayCurve>& curves);

// Runs a gnuplot script (written to a temporary file next to `anchor_path`). Throws OutputError
// naming anchor_path when gnuplot fails.
void RunGnuplot(const std::string& anchor_path, const std::string& script);

// Standard panels: X/Y/Z (thesis Figs 5.22-5.24), phi/theta/psi, and the four control inputs.
std::vector<OverlayPanel> PositionPanels();
std::vector<OverlayPanel> AttitudePanels();
std::vector<OverlayPanel> ControlPanels();

// Text helpers for tables: "%.4f"-style fixed formatting, and CSV quoting.
std::string FormatFixed(double v, int digits);
std::string CsvField(const std::string& s);

}  // namespace quadsim

#endif  // QUADSIM_APPS_STUDIES_H_
