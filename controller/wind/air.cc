// Air velocity fields (controller/wind/air.h). Each is immutable after construction, so
// Velocity_W is a pure function of (t, p_W).
#include "controller/wind/air.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "controller/wind/wind.h"

namespace quadsim {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string Vec(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return os.str();
}

class ConstantAir : public AirField {
 public:
  explicit ConstantAir(const Eigen::Vector3d& v) : v_(v) {}
  Eigen::Vector3d Velocity_W(double, const Eigen::Vector3d&) const override { return v_; }
  std::string Describe() const override { return "air " + Vec(v_) + " m/s"; }

 private:
  Eigen::Vector3d v_;
};

class StepsAir : public AirField {
 public:
  StepsAir(const Eigen::Vector3d& mean, std::vector<double> t, std::vector<Eigen::Vector3d> v)
      : mean_(mean), t_(std::move(t)), v_(std::move(v)) {}
  Eigen::Vector3d Velocity_W(double t, const Eigen::Vector3d&) const override {
    const auto it = std::upper_bound(t_.begin(), t_.end(), t);
    if (it == t_.begin()) return mean_;
    return v_[static_cast<size_t>(it - t_.begin()) - 1];
  }
  std::string Describe() const override {
    return "air steps (" + std::to_string(t_.size()) + " levels)";
  }

 private:
  Eigen::Vector3d mean_;
  std::vector<double> t_;
  std::vector<Eigen::Vector3d> v_;
};

class OneMinusCosineGust : public AirField {
 public:
  OneMinusCosineGust(const Eigen::Vector3d& mean, const Eigen::Vector3d& a, double start,
                     double length)
      : mean_(mean), a_(a), start_(start), length_(length) {}
  Eigen::Vector3d Velocity_W(double t, const Eigen::Vector3d&) const override {
    if (t < start_ || t > start_ + length_) return mean_;
    return mean_ + 0.5 * (1.0 - std::cos(2.0 * kPi * (t - start_) / length_)) * a_;
  }
  std::string Describe() const override {
    std::ostringstream os;
    os << "air 1-cos gust " << Vec(a_) << " m/s at " << start_ << " s for " << length_ << " s";
    return os.str();
  }

 private:
  Eigen::Vector3d mean_, a_;
  double start_, length_;
};

// Samples at t_k = t_0 + k dt (strictly increasing t), linear in between, held at the ends.
class TableAir : public AirField {
 public:
  TableAir(std::vector<double> t, std::vector<Eigen::Vector3d> v, std::string d)
      : t_(std::move(t)), v_(std::move(v)), d_(std::move(d)) {}
  Eigen::Vector3d Velocity_W(double t, const Eigen::Vector3d&) const override {
    return InterpolateSamples(t_, v_, t);
  }
  std::string Describe() const override { return d_; }

 private:
  std::vector<double> t_;
  std::vector<Eigen::Vector3d> v_;
  std::string d_;
};


double Airspeed(const AirConfig& c) { return c.airspeed > 0.0 ? c.airspeed : c.mean.norm(); }

}  // namespace

double DrydenPsdLongitudinal(double sigma, double length, double airspeed, double w) {
  const double x = length * w / airspeed;
  return sigma * sigma * 2.0 * length / (kPi * airspeed) / (1.0 + x * x);
}

double DrydenPsdLateral(double sigma, double length, double airspeed, double w) {
  const double x2 = length * w / airspeed * (length * w / airspeed);
  return sigma * sigma * length / (kPi * airspeed) * (1.0 + 3.0 * x2) / ((1.0 + x2) * (1.0 + x2));
}

void DrydenLowAltitude(double height, double w20, Eigen::Vector3d* sigma,
                       Eigen::Vector3d* length) {
  constexpr double kFt = 0.3048;
  const double h_ft = std::clamp(height / kFt, 3.0, 1000.0);
  const double k = 0.177 + 0.000823 * h_ft;
  const double l_uv = h_ft / std::pow(k, 1.2) * kFt;
  *length = Eigen::Vector3d(l_uv, l_uv, h_ft * kFt);
  const double s_w = 0.1 * w20;
  const double s_uv = s_w / std::pow(k, 0.4);
  *sigma = Eigen::Vector3d(s_uv, s_uv, s_w);
}

// Exact discretisation of each shaping filter driven by white noise: the samples have exactly
// the autocovariance of the continuous process at lags k*dt (stationary from the first one).
// Longitudinal (T = L/V): first order, x' = -x/T + noise, autocovariance sigma^2 exp(-|tau|/T).
// Lateral/vertical: x1'' + (2/T) x1' + x1/T^2 = w (unit intensity: stationary covariance
// diag(T^3/4, T/4)), y = (x1 + sqrt(3) T x1') sigma / sqrt(T^3), which has |H|^2 = Phi_v above
// and variance sigma^2. Discrete: x_{k+1} = F x_k + e_k, F = exp(A dt) = e^{-dt/T}(I + dt(A + I/T))
// (double eigenvalue -1/T), cov(e) = P - F P F^T.
std::vector<Eigen::Vector3d> DrydenSamples(const AirConfig& c, std::size_t n) {
  const double v_air = Airspeed(c);
  std::mt19937_64 rng(c.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::Vector3d> out(n, Eigen::Vector3d::Zero());
  const double dt = c.sample_dt;
  // u: first order
  {
    const double T = c.length.x() / v_air;
    const double a = std::exp(-dt / T), b = std::sqrt(1.0 - a * a);
    double x = normal(rng);
    for (std::size_t k = 0; k < n; ++k) {
      out[k].x() = c.sigma.x() * x;
      x = a * x + b * normal(rng);
    }
  }
  // v, w: second order
  for (int axis = 1; axis < 3; ++axis) {
    const double T = c.length[axis] / v_air;
    Eigen::Matrix2d A;
    A << 0.0, 1.0, -1.0 / (T * T), -2.0 / T;
    const Eigen::Matrix2d F =
        std::exp(-dt / T) * (Eigen::Matrix2d::Identity() + dt * (A + Eigen::Matrix2d::Identity() / T));
    const Eigen::Matrix2d P = Eigen::Vector2d(T * T * T / 4.0, T / 4.0).asDiagonal();
    const Eigen::Matrix2d Q = P - F * P * F.transpose();
    const double l11 = std::sqrt(std::max(Q(0, 0), 0.0));
    const double l21 = l11 > 0.0 ? Q(1, 0) / l11 : 0.0;
    const double l22 = std::sqrt(std::max(Q(1, 1) - l21 * l21, 0.0));
    const double scale = c.sigma[axis] / std::sqrt(T * T * T);
    Eigen::Vector2d x(std::sqrt(P(0, 0)) * normal(rng), std::sqrt(P(1, 1)) * normal(rng));
    for (std::size_t k = 0; k < n; ++k) {
      out[k][axis] = scale * (x(0) + std::sqrt(3.0) * T * x(1));
      const double n1 = normal(rng), n2 = normal(rng);
      x = F * x + Eigen::Vector2d(l11 * n1, l21 * n1 + l22 * n2);
    }
  }
  return out;
}

std::unique_ptr<AirField> AirConfig::Make(std::string* error) const {
  auto fail = [error](const std::string& msg) -> std::unique_ptr<AirField> {
    if (error != nullptr) *error = msg;
    return nullptr;
  };
  if (!mean.allFinite()) return fail("air.mean: must be finite (m/s)");
  if (type == "none") return std::make_unique<ConstantAir>(Eigen::Vector3d::Zero());
  if (type == "constant") return std::make_unique<ConstantAir>(mean);
  if (type == "steps") {
    if (step_times.empty()) return fail("air.steps: needs at least one step");
    if (step_times.size() != step_values.size()) return fail("air.steps: times and values differ");
    for (size_t k = 0; k < step_times.size(); ++k) {
      if (!std::isfinite(step_times[k]) || (k > 0 && !(step_times[k] > step_times[k - 1]))) {
        return fail("air.steps: times must be finite and strictly increasing");
      }
      if (!step_values[k].allFinite()) return fail("air.steps: values must be finite");
    }
    return std::make_unique<StepsAir>(mean, step_times, step_values);
  }
  if (type == "gust") {
    if (!amplitude.allFinite()) return fail("air.amplitude: must be finite (m/s)");
    if (!std::isfinite(start)) return fail("air.start: must be finite (s)");
    if (!(gust_duration > 0.0) || !std::isfinite(gust_duration)) {
      return fail("air.duration: must be > 0 (s)");
    }
    return std::make_unique<OneMinusCosineGust>(mean, amplitude, start, gust_duration);
  }
  if (type == "dryden") {
    if (!sigma.allFinite() || (sigma.array() < 0.0).any()) {
      return fail("air.sigma: must be finite and >= 0 (m/s)");
    }
    if (!length.allFinite() || (length.array() <= 0.0).any()) {
      return fail("air.length: three length scales > 0 (m) are needed (or altitude)");
    }
    const double v_air = Airspeed(*this);
    if (!(v_air > 0.0) || !std::isfinite(v_air)) {
      return fail("air.airspeed: must be > 0 (m/s), or give a nonzero mean");
    }
    if (!(sample_dt > 0.0) || !std::isfinite(sample_dt)) return fail("air.sample_dt: must be > 0 (s)");
    if (!(duration > 0.0) || !std::isfinite(duration)) return fail("air.duration: must be > 0 (s)");
    const double n_real = std::ceil(duration / sample_dt) + 1;
    if (n_real > static_cast<double>(kMaxWindSamples)) {
      std::ostringstream os;
      os << "air.sample_dt: the turbulence table would hold " << n_real << " samples, above the limit of "
         << kMaxWindSamples;
      return fail(os.str());
    }
    const size_t n = static_cast<size_t>(n_real);
    const std::vector<Eigen::Vector3d> uvw = DrydenSamples(*this, n);
    Eigen::Vector3d e_u(mean.x(), mean.y(), 0.0);
    if (e_u.norm() > 0.0) {
      e_u.normalize();
    } else {
      e_u = Eigen::Vector3d::UnitX();
    }
    const Eigen::Vector3d e_v = Eigen::Vector3d::UnitZ().cross(e_u);
    std::vector<double> t(n);
    std::vector<Eigen::Vector3d> v(n);
    for (size_t k = 0; k < n; ++k) {
      t[k] = static_cast<double>(k) * sample_dt;
      v[k] = mean + uvw[k].x() * e_u + uvw[k].y() * e_v + uvw[k].z() * Eigen::Vector3d::UnitZ();
    }
    std::ostringstream os;
    os << "Dryden turbulence, mean " << Vec(mean) << " m/s, sigma " << Vec(sigma) << " m/s, L "
       << Vec(length) << " m at " << v_air << " m/s, seed " << seed;
    return std::make_unique<TableAir>(std::move(t), std::move(v), os.str());
  }
  if (type == "csv") {
    std::vector<double> t;
    std::vector<Eigen::Vector3d> v;
    std::string why;
    if (!ReadSampleCsv(csv_path, "air.csv", {"vx", "vy", "vz"}, &t, &v, &why)) return fail(why);
    const std::string d = "air csv " + csv_path + " (" + std::to_string(t.size()) + " rows)";
    return std::make_unique<TableAir>(std::move(t), std::move(v), d);
  }
  return fail("air.type: unknown '" + type + "' (none|constant|steps|gust|dryden|csv)");
}

}  // namespace quadsim
