// Scenario files: the YAML a user writes to describe one flight (apps/scenarios/README.md lists
// every key with its unit, default and an example).
//
// LoadScenario parses a file, applies `--set key=value` overrides, checks every key (unknown keys,
// wrong types, out-of-range values, missing files) and resolves relative paths against the
// scenario's own folder. Errors throw ScenarioError (apps/io/input_error.h) with a message of the form
//   FILE:LINE: key 'wind.amplitude': expected a list of 3 numbers
// so that the command line can print it and exit with status 2.
#ifndef QUADSIM_APPS_SCENARIO_H_
#define QUADSIM_APPS_SCENARIO_H_

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <yaml-cpp/yaml.h>

#include "apps/io/input_error.h"  // ScenarioError
#include "controller/abi/law_library.h"
#include "controller/vehicle/airframe.h"
#include "controller/vehicle/battery.h"
#include "controller/vehicle/mismatch.h"
#include "controller/vehicle/faults.h"
#include "controller/control/gains.h"
#include "controller/sensors/sensors.h"
#include "controller/wind/air.h"
#include "controller/wind/wind.h"

namespace quadsim {


// Video options (the render engineer's VideoWriter/Renderer consume them).
struct VideoSpec {
  bool enabled = true;
  int width = 640;             // px
  int height = 480;            // px
  int fps = 30;                // frames per second of simulated time
  std::string camera = "chase";  // chase | fixed | top
  int crf = 23;                // H.264 constant rate factor, 0 (lossless) .. 51 (worst)
};

// Initial state: at rest at `position` with ZYX Euler angles `euler`.
struct InitialSpec {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();       // m
  Eigen::Vector3d euler = Eigen::Vector3d(0.0, 0.0, 0.5);   // rad, phi, theta, psi (ψ0 = 0.5)
  std::optional<Eigen::Vector4d> rotor_speeds;              // rad/s; default: hover speed
};

// At most this many rows of timeseries.csv per run (streamed: a file of several GB).
constexpr double kMaxLoggedRows = 5.0e6;

struct Scenario {
  std::string file;        // the scenario file as given ("" for scenarios built in code)
  std::string dir;         // its folder, for relative paths ("." when built in code)
  std::string name;        // `name`, default the file's stem
  std::string description;

  std::string model;        // absolute or cwd-relative path of the MJCF
  std::optional<double> mass;             // kg, overrides the airframe body mass
  std::optional<double> controller_mass;  // kg, mass the controller believes (default: true)
  // `mismatch`: factors on the TRUE vehicle (mass, inertia, K_T, K_D, motor constants); the
  // controller keeps the nominal model (the MJCF with `mass`, `actuation`). Default: none.
  PlantMismatch mismatch;
  std::string controller = "bsmc";        // bsmc | smc | bsc, or the loaded law's name
  // `controller: {plugin: LIB.so, params: {...}}`: a law loaded through the C ABI
  // (controller/abi/quadsim_law.h) flies instead of `gains`; null for the built-in laws.
  std::shared_ptr<const LawLibrary> law;
  std::map<std::string, double> law_params;  // the scenario's params (checked; defaults apart)
  // A law built in code (e.g. a Python class, apps/python): flies instead of law and gains.
  std::function<std::unique_ptr<Controller>(const Airframe&)> make_controller;
  std::string gains_file;                 // gains file used ("" = the law's built-in defaults)
  // The resolved gains: the law's defaults (thesis Table 5-2 for bsmc), then the gains file,
  // then `switching`, then `gains_override`. Studies may edit them before RunScenario.
  Gains gains = Gains::BsmcThesis();
  std::string trajectory = "setpoint";    // setpoint | circle | eight | helix | waypoints
  // Parameters for MakeTrajectory (controller/trajectory/trajectories.h), as text; unset keep the
  // thesis's defaults.
  std::map<std::string, std::string> trajectory_params;
  WindConfig wind;
  // `air`: moving air acting through aerodynamics (controller/aero/aero.h) with the model's
  // coefficients. Absent (the thesis scenarios): no aerodynamics at all.
  bool air_enabled = false;
  AirConfig air;
  // `battery`: the pack that supplies the bldc motors (controller/vehicle/battery.h; bldc only).
  // Absent: the ideal supply, the model's constant V_max.
  std::optional<BatteryConfig> battery;
  ActuationMode actuation = ActuationMode::kIdeal;
  // `faults`: rotor faults both plants apply (controller/vehicle/faults.h); none by default.
  std::vector<RotorFault> faults;
  double duration = 20.0;         // s
  double dt = 1e-3;               // s
  std::string integrator = "rk4";  // rk4 | euler
  // `control_rate: stage | HZ`, `control_delay: S` (controller/sim/flight.h, "Timing"): the law
  // at every integrator stage (0, the thesis setting) or sampled at HZ and held, its output
  // applied S seconds after each sample (both whole numbers of steps).
  double control_rate = 0.0;   // Hz, 0 = stage
  double control_delay = 0.0;  // s
  // `sensors`: what the controller reads (controller/sensors/, docs/sensors.md); perfect (the
  // true state) by default. Anything else needs a control_rate.
  SensorConfig sensors;
  // `sensors: pose_imu | gnss_imu` (a raw-sensor rig, controller/estimation/raw_sensors.h) with
  // `estimator: complementary | ekf`: the law reads the estimator's state. Empty rig = none
  // (`estimator: truth`, the default). Needs a control_rate.
  std::string rig;
  std::string estimator = "truth";  // truth | complementary | ekf
  InitialSpec initial;
  VideoSpec video;
  bool figures = true;
  double log_rate = 1000.0;      // Hz, rows of timeseries.csv (every step when >= 1/dt)
  unsigned long long seed = 1;   // seeds every random element (Dryden wind unless wind.seed)

  // The effective scenario (file plus overrides) as YAML text, echoed into metrics.json.
  std::string resolved_yaml;
  // Where the keys that a later stage can still refuse (model, mismatch, controller,
  // controller.plugin, battery, wind, air, sensors) were given, as the reader's message prefix
  // "FILE:LINE: key 'k': " (or "FILE: --set k=v: key 'k': "): see Where().
  std::map<std::string, std::string> where;
};

// The message prefix of a refusal of `key` found after reading (the model does not load, the
// true airframe is no rigid body, a law's first output is not finite): where the key was given,
// else the line of the file's first key.
std::string Where(const Scenario& s, const std::string& key);

// `controller: {plugin: LIB.so, params: {name: number, ...}}` at node n of parent (the map
// holding `controller`): the library loaded (path relative to the file) and checked, the params
// checked against its declared list. Throws ScenarioError naming the key and the library.
struct LawChoice {
  std::shared_ptr<const LawLibrary> law;
  std::map<std::string, double> params;
  std::string where;  // the message prefix at the `plugin` key (InputReader::Where)
};
class InputReader;
LawChoice ReadLawChoice(InputReader& parent, const YAML::Node& n);
// The same choice as a `--set controller=...` value (absolute path, full precision).
std::string LawChoiceYaml(const LawLibrary& law, const std::map<std::string, double>& params);
// `text` as a YAML single-quoted scalar ('it''s'), for paths written into YAML files.
std::string YamlQuoted(const std::string& text);

// The shipped default model, gains and scenario folder: models/quadrotor.xml,
// apps/gains/thesis.yaml and apps/scenarios of the data folder (DataDir(), apps/io/data_dir.h:
// $QUADSIM_DATA_DIR, the installed share/quadsim, or the source tree of a build folder).
std::string DefaultModelPath();
std::string DefaultGainsPath();
std::string ScenarioDir();

// Parses `path` and applies `overrides` ("key=value", key dotted like "video.fps", value a YAML
// scalar, list or map). Throws ScenarioError on bad input. Relative paths of the file resolve
// against its folder, those of `overrides` (typed on the command line) against the working
// folder.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});
// Same, the paths of `overrides` resolving against the scenario's folder like its own: a
// study's `set:` values, written for the scenario (apps/studies/README.md).
Scenario LoadScenarioFileRelative(const std::string& path,
                                  const std::vector<std::string>& overrides);
// Same, from YAML text; relative paths resolve against `dir` (those of `overrides` against
// `set_dir`, "" = the working folder), messages name `file`.
Scenario ParseScenario(const std::string& yaml_text, const std::string& file,
                       const std::string& dir, const std::vector<std::string>& overrides = {},
                       const std::string& set_dir = "");

}  // namespace quadsim

#endif  // QUADSIM_APPS_SCENARIO_H_
