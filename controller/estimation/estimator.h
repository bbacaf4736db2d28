// The estimator stage of the flight engine (docs/sensors.md, "Raw sensors and estimators"):
//
//   plant --x_true(t_k)--> RawSensors --raw samples, at their arrival--> Estimator --> State
//                                                                  the law reads at control_rate
//
// It plugs into the engine's existing StateSensor hook (controller/sim/plant.h): the engine
// already calls StateSensor::Measure once per plant step k, in order, with the true state, and
// the sampled law reads what Measure returns at its own instants. EstimatedStateSensor is that
// StateSensor: at step k it samples the raw sensors (which difference the true states of
// consecutive IMU instants for the accelerometer, raw_sensors.h), hands every sample that
// arrives at k to the estimator, and returns the estimator's state at t_k. The estimator
// therefore runs at the IMU rate, the law at its control_rate, and Fly and every tool built on
// it (run, sweep, tune, compare, Python) take it the same way as today's MeasuredStateSensor.
// `truth` is no sensor at all (FlightSpec::sensor = null): every shipped output unchanged.
// The measured-state sensor (controller/sensors/, `mocap_imu`) stays a separate StateSensor
// that puts noise on the state itself; the raw rigs have their own names (raw_sensors.h).
#ifndef QUADSIM_CONTROLLER_ESTIMATION_ESTIMATOR_H_
#define QUADSIM_CONTROLLER_ESTIMATION_ESTIMATOR_H_

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "controller/estimation/raw_sensors.h"
#include "controller/sim/plant.h"
#include "controller/vehicle/state.h"

namespace quadsim {

// What an estimator is: raw samples in (in arrival order), one estimated State out.
class Estimator {
 public:
  virtual ~Estimator() = default;
  virtual std::string Name() const = 0;
  // Starts the estimate at x0 at step k0 (an exact alignment: the estimators start from the
  // true initial state; the biases at 0).
  virtual void Reset(const State& x0, long long k0) = 0;
  // One raw sample (RawSensors::Sample's order: arrival, then validity, IMU first).
  virtual void Add(const RawSample& sample) = 0;
  // The estimate at the latest IMU sample: p_W, v_W, euler (psi kept continuous) and w_B (the
  // latest gyro sample less the estimated gyro bias).
  virtual State Estimate() const = 0;
  // 1 sigma of the error state [dp_W (3), dv_W (3), dtheta_B (3), b_accel (3), b_gyro (3),
  // b_baro (1)] in SI units, NaN where the estimator keeps no covariance.
  virtual Eigen::Matrix<double, 16, 1> Sigma() const;
  // Measurements refused by the innovation gate so far.
  virtual long long gated() const { return 0; }
  // The normalised estimation error squared of [p_W, v_W, attitude] (9 degrees of freedom;
  // StateSensor's EstimateReport) against the true state `truth`; NaN without a covariance.
  virtual double Nees(const State& truth) const;
};

enum class EstimatorKind { kComplementary, kEkf };
// "complementary", "ekf" (the scenario key's values besides "truth").
const char* EstimatorName(EstimatorKind kind);

// The estimator `kind` for the sensors `sensors` (their noise parameters set the EKF's
// covariances; see ekf.h and complementary.h for the defaults).
std::unique_ptr<Estimator> MakeEstimator(EstimatorKind kind, const RawSensors& sensors);

// The StateSensor that flies an estimator on raw sensors.
class EstimatedStateSensor : public StateSensor {
 public:
  // Null (and *error, naming the channel and field) when the sensors are refused.
  static std::unique_ptr<EstimatedStateSensor> Create(const RawSensorConfig& sensors,
                                                      EstimatorKind kind, double dt,
                                                      std::string* error);

  const Estimator& estimator() const { return *estimator_; }
  const RawSensors& sensors() const { return *sensors_; }

  void Reset() override;
  // Once per step k = 0, 1, ... in order (calling again with the same k returns the same
  // value); the estimator starts from x_true at k = 0. Throws std::logic_error otherwise.
  State Measure(long long k, double t, const State& x_true) override;
  bool Report(EstimateReport* out) const override;

 private:
  EstimatedStateSensor() = default;
  std::unique_ptr<RawSensors> sensors_;
  std::unique_ptr<Estimator> estimator_;
  std::vector<RawSample> samples_;
  long long last_k_ = -1;
  State last_;
  EstimateReport report_;
};

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_ESTIMATION_ESTIMATOR_H_
