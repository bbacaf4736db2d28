// Moving air: the wind as a velocity field, acting on the vehicle only through aerodynamics
// (controller/aero/aero.h) on the air-relative velocity. This is a different model from the
// disturbance accelerations D of (3.40) (controller/wind/wind.h, the thesis mode).
//
// Contract: Velocity_W(t, p_W) returns the air velocity [m/s], world frame, at time t [s] and
// position p_W [m]. Implementations are pure functions of their arguments (any randomness is
// drawn from the seed at construction), so RK4 stages, reruns and threads agree.
#ifndef QUADSIM_CONTROLLER_WIND_AIR_H_
#define QUADSIM_CONTROLLER_WIND_AIR_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace quadsim {

class AirField {
 public:
  virtual ~AirField() = default;
  virtual Eigen::Vector3d Velocity_W(double t, const Eigen::Vector3d& p_W) const = 0;
  virtual std::string Describe() const = 0;
};

// The Dryden forms of MIL-F-8785C / MIL-HDBK-1797 for one axis, as power spectral densities
// [(m/s)^2 / (rad/s)], one-sided in the temporal frequency w >= 0 (so that the integral over
// w from 0 to infinity is sigma^2), at airspeed V [m/s] with length scale L [m]:
//   longitudinal  Phi_u(w) = sigma^2 (2L/(pi V)) / (1 + (L w / V)^2)
//   lateral and vertical
//                 Phi_v(w) = sigma^2 (L/(pi V)) (1 + 3 (L w / V)^2) / (1 + (L w / V)^2)^2
// i.e. |H(jw)|^2 of sigma sqrt(2L/(pi V)) / (1 + (L/V)s) and
// sigma sqrt(L/(pi V)) (1 + sqrt(3)(L/V)s) / (1 + (L/V)s)^2.
double DrydenPsdLongitudinal(double sigma, double length, double airspeed, double w);
double DrydenPsdLateral(double sigma, double length, double airspeed, double w);

// MIL-HDBK-1797 low-altitude (h < 1000 ft) scales, converted to SI: at height h [m] above
// ground, L_w = h, L_u = L_v = h / (0.177 + 0.000823 h_ft)^1.2, sigma_w = 0.1 W20 and
// sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h_ft)^0.4, W20 = wind speed at 20 ft [m/s].
// h is clamped to [3 ft, 1000 ft] (the form's range).
void DrydenLowAltitude(double height, double w20, Eigen::Vector3d* sigma, Eigen::Vector3d* length);

struct AirConfig {
  std::string type = "none";  // none | constant | steps | gust | dryden | csv
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  // m/s, added to every type
  // steps: piecewise-constant air velocity step_values[k] from step_times[k] on (before: mean)
  std::vector<double> step_times;                 // s, increasing
  std::vector<Eigen::Vector3d> step_values;       // m/s (absolute, mean not added)
  // gust: the 1-cosine discrete gust, V = mean + amplitude/2 (1 - cos(2 pi (t - start)/length_t))
  // for start <= t <= start + length_t, mean outside.
  Eigen::Vector3d amplitude = Eigen::Vector3d::Zero();  // m/s, the peak
  double start = 1.0;                                   // s
  double gust_duration = 2.0;                           // s
  // dryden: turbulence velocities u (along the horizontal mean wind, +x if it is zero), v
  // (horizontal, to the left of u) and w (vertical) with intensity sigma and length scale
  // `length` per axis at airspeed `airspeed`, frozen in time at the vehicle (Taylor), added to
  // the mean. Sampled at sample_dt from the exact discretisation of the shaping filters.
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();   // m/s (u, v, w)
  Eigen::Vector3d length = Eigen::Vector3d::Zero();  // m (u, v, w)
  double airspeed = 0.0;                             // m/s; 0: |mean|
  double sample_dt = 0.01;                           // s
  double duration = 60.0;                            // s, table length (held after)
  unsigned long long seed = 1;
  // csv: header t,vx,vy,vz (s, m/s), interpolated linearly, held at the ends (mean not added).
  std::string csv_path;

  // Builds the field; on bad configuration returns null and sets *error ("air.KEY: what").
  std::unique_ptr<AirField> Make(std::string* error) const;
};

// The turbulence samples alone (no mean), rows at t = k*sample_dt in the (u, v, w) axes: the
// table AirConfig::Make builds for type dryden (exposed for the spectrum tests).
std::vector<Eigen::Vector3d> DrydenSamples(const AirConfig& c, std::size_t n);

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_WIND_AIR_H_
