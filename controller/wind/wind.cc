// Shipped disturbance models (controller/wind/wind.h). Each is immutable after construction, so
// Accel_W is a pure function of (t, p_W): RK4 stages, reruns and threads see the same wind.
#include "controller/wind/wind.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace quadsim {
namespace {

std::string Vec(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return os.str();
}

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

class NoWind : public Disturbance {
 public:
  Eigen::Vector3d Accel_W(double, const Eigen::Vector3d&) const override {
    return Eigen::Vector3d::Zero();
  }
  std::string Describe() const override { return "no wind"; }
};

class ConstantWind : public Disturbance {
 public:
  explicit ConstantWind(const Eigen::Vector3d& d) : d_(d) {}
  Eigen::Vector3d Accel_W(double, const Eigen::Vector3d&) const override { return d_; }
  std::string Describe() const override { return "constant D = " + Vec(d_) + " m/s^2"; }

 private:
  Eigen::Vector3d d_;  // m/s^2
};

// D_i = A_i sin(omega t + phase_i) (docs/reproduction.md thesis gust with omega = 0.1 rad/s).
class GustWind : public Disturbance {
 public:
  GustWind(const Eigen::Vector3d& a, double omega, const Eigen::Vector3d& phase)
      : a_(a), omega_(omega), phase_(phase) {}
  Eigen::Vector3d Accel_W(double t, const Eigen::Vector3d&) const override {
    return Eigen::Vector3d(a_.x() * std::sin(omega_ * t + phase_.x()),
                           a_.y() * std::sin(omega_ * t + phase_.y()),
                           a_.z() * std::sin(omega_ * t + phase_.z()));
  }
  std::string Describe() const override {
    std::ostringstream os;
    os << "gust D = A sin(" << omega_ << " t + phase), |D| <= " << Vec(a_.cwiseAbs())
       << " m/s^2";
    return os.str();
  }

 private:
  Eigen::Vector3d a_;      // m/s^2
  double omega_;           // rad/s
  Eigen::Vector3d phase_;  // rad
};

class StepsWind : public Disturbance {
 public:
  StepsWind(std::vector<double> t, std::vector<Eigen::Vector3d> v)
      : t_(std::move(t)), v_(std::move(v)) {}
  Eigen::Vector3d Accel_W(double t, const Eigen::Vector3d&) const override {
    // last k with t_[k] <= t
    const auto it = std::upper_bound(t_.begin(), t_.end(), t);
    if (it == t_.begin()) return Eigen::Vector3d::Zero();
    return v_[static_cast<size_t>(it - t_.begin()) - 1];
  }
  std::string Describe() const override {
    std::ostringstream os;
    os << "steps (" << t_.size() << " levels from t = " << t_.front() << " s)";
    return os.str();
  }

 private:
  std::vector<double> t_;            // s, strictly increasing
  std::vector<Eigen::Vector3d> v_;   // m/s^2
};

// A table of samples at t_k = t0 + k*dt, interpolated linearly and held at both ends.
class TableWind : public Disturbance {
 public:
  TableWind(std::vector<double> t, std::vector<Eigen::Vector3d> v, std::string description)
      : t_(std::move(t)), v_(std::move(v)), description_(std::move(description)) {}
  Eigen::Vector3d Accel_W(double t, const Eigen::Vector3d&) const override {
    return InterpolateSamples(t_, v_, t);
  }
  std::string Describe() const override { return description_; }

 private:
  std::vector<double> t_;           // s, strictly increasing
  std::vector<Eigen::Vector3d> v_;  // m/s^2
  std::string description_;
};

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(Trim(cell));
  return out;
}

}  // namespace

Eigen::Vector3d InterpolateSamples(const std::vector<double>& t,
                                   const std::vector<Eigen::Vector3d>& v, double time) {
  if (time <= t.front()) return v.front();
  if (time >= t.back()) return v.back();
  const size_t k = static_cast<size_t>(std::upper_bound(t.begin(), t.end(), time) - t.begin());
  const double s = (time - t[k - 1]) / (t[k] - t[k - 1]);
  return (1.0 - s) * v[k - 1] + s * v[k];
}

bool ReadSampleCsv(const std::string& path, const std::string& key,
                   const std::array<std::string, 3>& columns, std::vector<double>* t,
                   std::vector<Eigen::Vector3d>* v, std::string* error) {
  auto fail = [error](const std::string& msg) {
    if (error != nullptr) *error = msg;
    return false;
  };
  const std::string names = "t," + columns[0] + "," + columns[1] + "," + columns[2];
  if (path.empty()) return fail(key + ": empty path");
  // A regular file of bounded size: a named pipe would block the open, a huge file the run.
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return fail(key + ": file not found: " + path);
  if (!std::filesystem::is_regular_file(path, ec)) {
    return fail(key + ": not a regular file: " + path);
  }
  const auto bytes = std::filesystem::file_size(path, ec);
  if (ec || bytes > kMaxWindCsvBytes) {
    return fail(key + ": '" + path + "' is larger than the limit of " +
                std::to_string(kMaxWindCsvBytes >> 20) + " MB");
  }
  std::ifstream in(path);
  if (!in) return fail(key + ": cannot open '" + path + "'");
  std::string line;
  if (!std::getline(in, line)) return fail(key + ": '" + path + "' is empty");
  const std::vector<std::string> header = SplitCsv(line);
  if (header != std::vector<std::string>{"t", columns[0], columns[1], columns[2]}) {
    return fail(key + ": '" + path + "' line 1: header must be " + names);
  }
  t->clear();
  v->clear();
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (Trim(line).empty()) continue;
    const std::vector<std::string> cells = SplitCsv(line);
    double num[4];
    bool ok = cells.size() == 4;
    for (int k = 0; ok && k < 4; ++k) {
      char* end = nullptr;
      num[k] = std::strtod(cells[k].c_str(), &end);
      ok = !cells[k].empty() && end != nullptr && *end == '\0' && std::isfinite(num[k]);
    }
    const std::string where = key + ": '" + path + "' line " + std::to_string(line_no);
    if (!ok) return fail(where + ": expected 4 finite numbers " + names);
    if (!t->empty() && !(num[0] > t->back())) return fail(where + ": t must increase strictly");
    if (t->size() >= kMaxWindSamples) {
      return fail(where + ": more than the limit of " + std::to_string(kMaxWindSamples) +
                  " rows");
    }
    t->push_back(num[0]);
    v->emplace_back(num[1], num[2], num[3]);
  }
  if (t->empty()) return fail(key + ": '" + path + "' has no data rows");
  return true;
}

std::unique_ptr<Disturbance> WindConfig::Make(std::string* error) const {
  auto fail = [error](const std::string& msg) -> std::unique_ptr<Disturbance> {
    if (error != nullptr) *error = msg;
    return nullptr;
  };
  if (type == "none") return std::make_unique<NoWind>();
  if (type == "constant") {
    if (!Finite(amplitude)) return fail("wind.amplitude: must be finite");
    return std::make_unique<ConstantWind>(amplitude);
  }
  if (type == "gust") {
    if (!Finite(amplitude)) return fail("wind.amplitude: must be finite");
    if (!std::isfinite(omega)) return fail("wind.omega: must be finite (rad/s)");
    if (!Finite(phase)) return fail("wind.phase: must be finite (rad)");
    return std::make_unique<GustWind>(amplitude, omega, phase);
  }
  if (type == "steps") {
    if (step_times.empty()) return fail("wind.step_times: needs at least one time");
    if (step_times.size() != step_values.size()) {
      std::ostringstream os;
      os << "wind.step_values: " << step_values.size() << " values for " << step_times.size()
         << " step_times";
      return fail(os.str());
    }
    for (size_t k = 0; k < step_times.size(); ++k) {
      if (!std::isfinite(step_times[k])) return fail("wind.step_times: must be finite");
      if (k > 0 && !(step_times[k] > step_times[k - 1])) {
        return fail("wind.step_times: must be strictly increasing (entry " + std::to_string(k) +
                    ")");
      }
      if (!Finite(step_values[k])) {
        return fail("wind.step_values: entry " + std::to_string(k) + " is not finite");
      }
    }
    return std::make_unique<StepsWind>(step_times, step_values);
  }
  if (type == "dryden") {
    return fail("wind.type: 'dryden' is no longer a disturbance type: the first-order random "
                "acceleration it named is 'gauss_markov'; Dryden turbulence (gust velocities "
                "acting through drag) is air: {type: dryden, ...}");
  }
  if (type == "gauss_markov") {
    if (!Finite(sigma) || (sigma.array() < 0.0).any()) {
      return fail("wind.sigma: must be finite and >= 0 (m/s^2)");
    }
    if (!Finite(amplitude)) return fail("wind.amplitude: must be finite (the mean, m/s^2)");
    if (!(tau > 0.0) || !std::isfinite(tau)) return fail("wind.tau: must be > 0 (s)");
    if (!(sample_dt > 0.0) || !std::isfinite(sample_dt)) {
      return fail("wind.sample_dt: must be > 0 (s)");
    }
    if (!(duration > 0.0) || !std::isfinite(duration)) return fail("wind.duration: must be > 0 (s)");
    const double n_real = std::ceil(duration / sample_dt);
    if (n_real + 1 > static_cast<double>(kMaxWindSamples)) {
      std::ostringstream os;
      os << "wind.sample_dt: the turbulence table would hold " << n_real + 1
         << " samples (table duration " << duration << " s / sample_dt " << sample_dt
         << " s), above the limit of " << kMaxWindSamples;
      return fail(os.str());
    }
    const size_t n = static_cast<size_t>(n_real) + 1;
    // First-order Gauss-Markov per axis, exact discretisation: stationary std sigma,
    // autocorrelation exp(-|dt|/tau); the first sample is drawn from the stationary law.
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    const double a = std::exp(-sample_dt / tau);
    const double b = std::sqrt(1.0 - a * a);
    std::vector<double> t(n);
    std::vector<Eigen::Vector3d> v(n);
    Eigen::Vector3d x(sigma.x() * normal(rng), sigma.y() * normal(rng), sigma.z() * normal(rng));
    for (size_t k = 0; k < n; ++k) {
      t[k] = static_cast<double>(k) * sample_dt;
      v[k] = amplitude + x;
      const Eigen::Vector3d w(normal(rng), normal(rng), normal(rng));
      x = a * x + b * sigma.cwiseProduct(w);
    }
    std::ostringstream os;
    os << "Gauss-Markov random acceleration, mean " << Vec(amplitude) << " sigma " << Vec(sigma)
       << " m/s^2, tau " << tau << " s, seed " << seed;
    return std::make_unique<TableWind>(std::move(t), std::move(v), os.str());
  }
  if (type == "csv") {
    std::vector<double> t;
    std::vector<Eigen::Vector3d> v;
    std::string why;
    if (!ReadSampleCsv(csv_path, "wind.csv", {"dx", "dy", "dz"}, &t, &v, &why)) return fail(why);
    const std::string description = "csv " + csv_path + " (" + std::to_string(t.size()) + " rows)";
    return std::make_unique<TableWind>(std::move(t), std::move(v), description);
  }
  return fail("wind.type: unknown '" + type + "' (none|constant|gust|steps|gauss_markov|csv)");
}

}  // namespace quadsim
