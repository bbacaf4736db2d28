// Runs one scenario: the MuJoCo plant (QuadModel + callbacks) with the flight loop evaluated in
// mjcb_control at every integrator stage, logging, metrics, optional video.
//
// Thread safety: RunScenario may be called from many threads at once; each call owns its model
// copy, mjData, controller and disturbance, and the results equal those of serial calls exactly.
#ifndef QUADSIM_APPS_RUNNER_H_
#define QUADSIM_APPS_RUNNER_H_

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "apps/io/scenario.h"
#include "controller/control/flight_loop.h"
#include "controller/sim/flight.h"
#include "controller/sim/metrics.h"

namespace quadsim {

// The logged time series, row-major: rows() rows of columns.size() values.
struct TimeSeries {
  std::vector<std::string> columns;  // docs/contracts.md names: t, x, y, z, phi, ..., w1..w4, ...
  std::vector<double> data;          // row-major
  std::size_t rows() const { return columns.empty() ? 0 : data.size() / columns.size(); }
  // Column index by name, or -1.
  int Index(const std::string& name) const;
  double At(std::size_t row, int col) const { return data[row * columns.size() + col]; }
  // A whole column by name (empty when absent).
  std::vector<double> Column(const std::string& name) const;
};

// Progress of a run, reported about every 1 % of simulated time and at the end.
struct Progress {
  double t = 0.0;         // s, simulated time reached
  double duration = 0.0;  // s
  int frames = 0;         // video frames written so far
  int frames_total = 0;   // expected frames (0 without video)
  double wall = 0.0;      // s since the start of the run
};

// The optional column groups (controller/sim/columns.h) of the scenario's time series: its rows
// are TimeSeriesColumns(TimeSeriesGroups(s)), the base columns when there are none.
std::vector<std::string> TimeSeriesGroups(const Scenario& s);

// Receives the logged rows of a run as the flight produces them (the order of
// TimeSeriesColumnNames(TimeSeriesGroups(s)), log.rate rows plus the last one), so that no whole
// series has to be held: quadsim run streams them to timeseries.csv and keeps a decimated trace
// for the figures (apps/io/outputs.h).
class RowSink {
 public:
  virtual ~RowSink() = default;
  virtual void Row(const double* values, std::size_t n) = 0;
};

struct RunOptions {
  // true: RunResult::timeseries holds every logged row (tests, small tools; its memory grows with
  // the duration). quadsim run and the studies leave it false and use `rows` or `observer`.
  bool keep_timeseries = true;
  // Every logged row goes here too as the flight runs (may be null; called from the run's thread).
  RowSink* rows = nullptr;
  // Video: when non-empty (and the scenario's video.enabled), an MP4 is written here
  // (via a temporary file and rename) and the last frame as PNG to last_frame_path.
  std::string video_path;
  std::string last_frame_path;
  std::function<void(const Progress&)> progress;  // may be empty; called from the run's thread
  const std::atomic<bool>* cancel = nullptr;       // when set to true the run stops early
  // Sees every sample of the flight too (may be null; called from the run's thread).
  FlightObserver* observer = nullptr;
};

// Per-channel values in the order x, y, z, phi, theta, psi.
using Channels = Eigen::Matrix<double, 6, 1>;

struct RunResult {
  FlightStatus status = FlightStatus::kOk;  // kError when the run failed (docs/metrics.md)
  double status_time = -1.0;  // s, when the status was set (-1 for ok)
  std::string error;          // internal error message when status == kError
  bool output_error = false;  // kError because an output could not be written (the video on a
                              // full disk, say): `error` names the file and why
  double t_end = 0.0;         // s, simulated time reached
  Channels iae = Channels::Zero(), ise = Channels::Zero();
  Channels itae = Channels::Zero(), itse = Channels::Zero();
  double peak_rotor_speed = 0.0;  // rad/s, max over rotors and time
  double wall_time = 0.0;         // s, the whole call (setup, flight, video)
  double setup_time = 0.0;        // s, of wall_time: model (load on first use, clone), mjData,
                                  // controller and video set-up, before the first step
  double real_time_factor = 0.0;  // simulated s per wall s of the flight (wall - setup)
  int frames = 0;                 // video frames written
  std::vector<std::string> warnings;  // MuJoCo's warnings during the run, oldest first
  MetricsResult flight;  // the typed metrics of the flight (status with every rule applied)
  // The full metrics.json content (docs/contracts.md), including the scenario echo.
  nlohmann::json metrics;
  TimeSeries timeseries;  // empty when !keep_timeseries
};

// Checks that everything the scenario references loads (model, gains, wind, trajectory,
// controller) without running it. Throws ScenarioError on bad input.
void ValidateScenario(const Scenario& scenario);
// ValidateScenario for many scenarios (a study's grid points) on `threads` threads (<= 0: all
// cores): the model stage once per distinct model (file, mass, actuation, mismatch), the rest
// per scenario. Throws the ScenarioError of the first scenario in order that fails (the same
// on any thread count); `on_error(i, e)`, when given, is called with it first and may throw a
// message of its own instead (a study names the grid point). Returns the number of model
// stages built (the distinct models).
std::size_t ValidateScenarios(const std::vector<const Scenario*>& scenarios, int threads,
                              const std::function<void(int, const ScenarioError&)>& on_error = {});

// What the run reports about its airframe before the flight (issue 14), in the run summary and
// metrics.json (`airframe_warnings`, `overrides`, each present only when not empty): warnings
// (the vehicle cannot hover; the trajectory needs more thrust than the rotors give) and every
// model value the scenario or --set overrides, with the model's and the flown value.
struct AirframeReport {
  std::vector<std::string> warnings;
  // What the numbers of the flight inherit from how it is flown (not the airframe): today a
  // switching law at stage timing (StageSwitchingWarning). metrics.json `warnings` lists these
  // after the airframe's.
  std::vector<std::string> flight_warnings;
  nlohmann::json overrides = nlohmann::json::object();  // key -> {model, flown}
  // One line per warning (the airframe's, then the flight's) and override, for the run summary;
  // the first WarningCount() lines are the warnings.
  std::vector<std::string> Lines() const;
  // The notes of the overridden model values: "the scenario overrides the model's mass: 1.5 in
  // the model, 3 flown" (the lines after the warnings).
  std::vector<std::string> OverrideNotes() const;
  std::size_t WarningCount() const { return warnings.size() + flight_warnings.size(); }
};
// "" unless a built-in law with sign() in some loop (bsmc, smc) flies at control_rate: stage on
// RK4; then the warning that the law switches between the integrator's stages, which biases the
// logged body rates (docs/control.md, "Stage timing and sign()"). A loaded or Python law is not
// inspected.
std::string StageSwitchingWarning(const Scenario& scenario);
// The report of a scenario (builds its model and flight loop; throws ScenarioError like
// ValidateScenario).
AirframeReport CheckAirframe(const Scenario& scenario);

// Flies the scenario. Bad input throws ScenarioError; a MuJoCo error or other internal failure
// gives status kError with the message (the process is never killed). Flight outcomes
// (diverged, crashed) are results, not errors.
RunResult RunScenario(const Scenario& scenario, const RunOptions& options = {});

// A scenario's MuJoCo plant for step-wise use (the Python environment, apps/python): the model
// as a run flies it (headless), its wind, and the plant on them, with the run's initial state.
// Throws ScenarioError on bad input.
class QuadModel;
class Disturbance;
class MujocoPlant;
struct ScenarioPlant {
  std::unique_ptr<QuadModel> quad;
  std::unique_ptr<Disturbance> wind;
  std::unique_ptr<RotorFaults> faults;  // the scenario's `faults` (may be empty)
  std::unique_ptr<MujocoPlant> plant;
  Airframe nominal;  // what the controller is told (quad->airframe() with no `mismatch`)
  State x0;
  Eigen::Vector4d omega0 = Eigen::Vector4d::Zero();
  ScenarioPlant();
  ~ScenarioPlant();
};
std::unique_ptr<ScenarioPlant> MakeScenarioPlant(const Scenario& scenario);

// The closed loop (controller, trajectory, allocation) of a scenario whose controller is told
// the airframe `plant`: the nominal one, before the scenario's `mismatch` (and `controller_mass`
// on top when the scenario sets it). RunScenario and
// the studies' analytic flights both build it here, so both plants see the same control.
// Throws ScenarioError on bad controller settings.
std::unique_ptr<FlightLoop> MakeFlightLoop(const Scenario& scenario, const Airframe& plant);
// The scenario's sensor (controller/sensors/), for FlightSpec::sensor: null for the perfect
// sensor (the true state). One per flight (it holds the flight's draws).
std::unique_ptr<StateSensor> MakeSensor(const Scenario& scenario);

}  // namespace quadsim

#endif  // QUADSIM_APPS_RUNNER_H_
