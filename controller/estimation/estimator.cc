#include "controller/estimation/estimator.h"

#include <cmath>
#include <stdexcept>

#include "controller/estimation/complementary.h"
#include "controller/estimation/ekf.h"

namespace quadsim {

Eigen::Matrix<double, 16, 1> Estimator::Sigma() const {
  return Eigen::Matrix<double, 16, 1>::Constant(NAN);
}

double Estimator::Nees(const State& truth) const {
  (void)truth;
  return NAN;
}

const char* EstimatorName(EstimatorKind kind) {
  return kind == EstimatorKind::kEkf ? "ekf" : "complementary";
}

std::unique_ptr<Estimator> MakeEstimator(EstimatorKind kind, const RawSensors& sensors) {
  if (kind == EstimatorKind::kEkf) return std::make_unique<Ekf>(EkfConfigFor(sensors));
  return std::make_unique<ComplementaryFilter>(ComplementaryConfigFor(sensors));
}

std::unique_ptr<EstimatedStateSensor> EstimatedStateSensor::Create(
    const RawSensorConfig& sensors, EstimatorKind kind, double dt, std::string* error) {
  std::unique_ptr<RawSensors> raw = RawSensors::Create(sensors, dt, error);
  if (!raw) return nullptr;
  std::unique_ptr<EstimatedStateSensor> s(new EstimatedStateSensor());
  s->estimator_ = MakeEstimator(kind, *raw);
  s->sensors_ = std::move(raw);
  return s;
}

void EstimatedStateSensor::Reset() {
  sensors_->Reset();
  last_k_ = -1;
  report_ = EstimateReport();
}

State EstimatedStateSensor::Measure(long long k, double t, const State& x_true) {
  (void)t;  // the step index k times dt
  if (k == last_k_) return last_;
  if (k != last_k_ + 1) {
    throw std::logic_error("EstimatedStateSensor::Measure: step " + std::to_string(k) +
                           " after step " + std::to_string(last_k_) +
                           " (steps must come in order from 0)");
  }
  last_k_ = k;
  if (k == 0) estimator_->Reset(x_true, 0);
  samples_.clear();
  sensors_->Sample(k, x_true, &samples_);
  for (const RawSample& s : samples_) estimator_->Add(s);
  last_ = estimator_->Estimate();
  report_.sigma = estimator_->Sigma().head<9>();
  report_.nees = estimator_->Nees(x_true);
  report_.gated = estimator_->gated();
  return last_;
}

bool EstimatedStateSensor::Report(EstimateReport* out) const {
  if (last_k_ < 0) return false;
  *out = report_;
  return true;
}

}  // namespace quadsim
