// Scenario files: the YAML a user writes to describe one flight (apps/scenarios/README.md lists
// every key with its unit, default and an example).
//
// LoadScenario parses a file, applies `--set key=value` overrides, checks every key (unknown keys,
// wrong types, out-of-range values, missing files) and resolves relative paths against the
// scenario's own folder. Errors throw ScenarioError with a message of the form
//   FILE:LINE: key 'wind.amplitude': expected a list of 3 numbers
// so that the command line can print it and exit with status 2.
#ifndef QUADSIM_APPS_SCENARIO_H_
#define QUADSIM_APPS_SCENARIO_H_

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "controller/airframe.h"
#include "controller/wind.h"

namespace quadsim {

// Bad user input (scenario file, override, referenced file). what() is the full message.
struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Switching function of one sliding-mode loop (SPEC §5): sign(δ), sat(δ/Φ) or tanh(δ/Φ).
struct SwitchingSpec {
  std::string function = "sat";  // sign | sat | tanh
  double boundary = 0.1;         // Φ, boundary-layer width (units of δ); > 0
};

// The reference trajectory. Which fields apply depends on `type`; defaults are the thesis's
// §5.3 trajectories (see the README for each type's parameters).
struct TrajectorySpec {
  std::string type = "setpoint";  // setpoint | circle | eight | helix | waypoints
  // setpoint: target [m]. circle/eight/helix: centre (helix: start of the axis) [m].
  Eigen::Vector3d position = Eigen::Vector3d(2, 2, 4);
  double psi = 0.0;        // rad, desired yaw (constant)
  double radius = 0.5;     // m, circle radius
  double omega = 0.0;      // rad/s, angular rate (circle π/20, eight 1, helix 0.05)
  Eigen::Vector2d amplitude = Eigen::Vector2d(1.0, 0.5);  // m, eight: X and Y amplitudes
  double climb_rate = 0.3;  // m/s, helix: dZ/dt
  // waypoints: points [m] reached at times [s] (first time 0), minimum-jerk segments.
  std::vector<Eigen::Vector3d> points;
  std::vector<double> times;
};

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

struct Scenario {
  std::string file;        // the scenario file as given ("" for scenarios built in code)
  std::string dir;         // its folder, for relative paths ("." when built in code)
  std::string name;        // `name`, default the file's stem
  std::string description;

  std::string model;        // absolute or cwd-relative path of the MJCF
  std::optional<double> mass;             // kg, overrides the airframe body mass
  std::optional<double> controller_mass;  // kg, mass the controller believes (default: true)
  std::string controller = "bsmc";        // bsmc | smc | bsc
  std::string gains_file;                 // path of a flat key: value gains file
  std::map<std::string, double> gains_override;  // inline gain overrides
  // Switching functions per loop: x, y, z (position/height) and attitude (φ, θ, ψ).
  SwitchingSpec switching_x, switching_y, switching_z;
  SwitchingSpec switching_attitude{"sign", 0.1};
  TrajectorySpec trajectory;
  WindConfig wind;
  ActuationMode actuation = ActuationMode::kIdeal;
  double duration = 20.0;         // s
  double dt = 1e-3;               // s
  std::string integrator = "rk4";  // rk4 | euler
  InitialSpec initial;
  VideoSpec video;
  bool figures = true;
  unsigned long long seed = 1;   // seeds every random element (Dryden wind unless wind.seed)

  // The effective scenario (file plus overrides) as YAML text, echoed into metrics.json.
  std::string resolved_yaml;
};

// The shipped default model (models/quadrotor.xml in the source tree).
std::string DefaultModelPath();
// The shipped default gains (apps/gains/thesis.yaml in the source tree).
std::string DefaultGainsPath();
// The folder of the shipped scenarios (apps/scenarios).
std::string ScenarioDir();

// Parses `path` and applies `overrides` ("key=value", key dotted like "video.fps", value a YAML
// scalar, list or map). Throws ScenarioError on bad input.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});
// Same, from YAML text; relative paths resolve against `dir`, messages name `file`.
Scenario ParseScenario(const std::string& yaml_text, const std::string& file,
                       const std::string& dir, const std::vector<std::string>& overrides = {});

// Reads a flat "key: number" gains file; throws ScenarioError naming the file, line and key.
std::map<std::string, double> ReadGainsFile(const std::string& path);

}  // namespace quadsim

#endif  // QUADSIM_APPS_SCENARIO_H_
