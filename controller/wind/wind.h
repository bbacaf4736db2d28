// Disturbance (wind) models shared by the analytic plant and the MuJoCo plugin.
//
// Contract: Accel_W(t, p_W) returns the disturbance acceleration D = (D_x, D_y, D_z) of (3.40) in
// m/s^2, world frame, at time t [s] and COM position p_W [m]. The plant applies the world force
// m*D at the centre of mass. Implementations are pure functions of their arguments (any
// randomness is drawn from the seed at construction), so RK4 stages, reruns and threads agree.
#ifndef QUADSIM_CONTROLLER_WIND_H_
#define QUADSIM_CONTROLLER_WIND_H_

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace quadsim {

class Disturbance {
 public:
  virtual ~Disturbance() = default;
  virtual Eigen::Vector3d Accel_W(double t, const Eigen::Vector3d& p_W) const = 0;
  // One line for logs and the HUD, e.g. "thesis gust |D| <= (2, 3, 5) m/s^2".
  virtual std::string Describe() const = 0;
};

// Limits of the tabulated models (apps/scenarios/README.md): samples of a turbulence table or
// rows of a CSV (24 + 8 bytes each, so at most 128 MB), and the size of a CSV file.
constexpr std::size_t kMaxWindSamples = 4000000;
constexpr std::size_t kMaxWindCsvBytes = std::size_t{256} << 20;  // 256 MB

// A 3-vector signal sampled at strictly increasing times t (at least one sample): linear in
// between, held at both ends. The tabulated wind (csv, gauss_markov) and air (csv, dryden) fields.
Eigen::Vector3d InterpolateSamples(const std::vector<double>& t,
                                   const std::vector<Eigen::Vector3d>& v, double time);

// Reads samples from a CSV with the header `t,<columns>` (three value columns): a regular file
// of at most kMaxWindCsvBytes, finite numbers, t strictly increasing, at most kMaxWindSamples
// rows, blank lines skipped. `key` names the scenario key in the messages ("wind.csv",
// "air.csv"). On a fault returns false and sets *error (the file and line).
bool ReadSampleCsv(const std::string& path, const std::string& key,
                   const std::array<std::string, 3>& columns, std::vector<double>* t,
                   std::vector<Eigen::Vector3d>* v, std::string* error);

// Configuration of every shipped disturbance model; see WindConfig::Make.
struct WindConfig {
  // gauss_markov was called "dryden" before issue 12; it is not the Dryden spectra (those are
  // gust velocities: controller/wind/air.h), and "dryden" is refused here with that message.
  std::string type = "none";  // none | constant | gust | steps | gauss_markov | csv
  // constant: D = amplitude. gust (thesis, docs/reproduction.md): D_i = amplitude_i * sin(2*pi*f*t... see below)
  Eigen::Vector3d amplitude = Eigen::Vector3d::Zero();  // m/s^2
  // gust: D_i = amplitude_i * sin(omega * t + phase_i), omega in rad/s (thesis gust: 0.1).
  double omega = 0.1;                                   // rad/s
  Eigen::Vector3d phase = Eigen::Vector3d::Zero();      // rad
  // steps: piecewise-constant D, step_values[k] from step_times[k] on (before the first: zero).
  std::vector<double> step_times;                       // s, increasing
  std::vector<Eigen::Vector3d> step_values;             // m/s^2
  // gauss_markov: a seeded first-order random acceleration, filtered white noise with standard deviation sigma per axis and
  // correlation time tau, sampled at sample_dt and interpolated linearly; mean = amplitude.
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();      // m/s^2
  double tau = 1.0;                                     // s
  double sample_dt = 0.01;                              // s
  double duration = 60.0;                               // s, table length (held after)
  unsigned long long seed = 1;
  // csv: a file with header t,dx,dy,dz (s, m/s^2), interpolated linearly, held at the ends.
  std::string csv_path;

  // Builds the model; on bad configuration returns null and sets *error (names the field).
  std::unique_ptr<Disturbance> Make(std::string* error) const;
};

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_WIND_H_
