// The controller's timing in the flight engine (controller/sim/flight.h, "Timing"): stage
// evaluation, a sampled controller (control_rate) held over every integrator stage until the
// next sample, its computation delay (control_delay), the sensor hook (StateSensor), and the
// rules of CheckControlTiming. The references are closed forms: a law whose output depends on
// time only, so the command the plant must see at every stage is known without the engine.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "controller/control/flight_loop.h"
#include "controller/sim/analytic_flight_plant.h"
#include "controller/sim/flight.h"
#include "controller/sim/metrics.h"
#include "controller/trajectory/trajectories.h"

namespace quadsim {
namespace {

constexpr double kDt = 1e-3;

// A law of time only: T = m g (1 + 0.1 sin 7t), tau = (0.01 sin 5t, 0.01 cos 3t, 0.001 t).
// It records the instants and the states it was evaluated and committed at.
class TimeLaw : public Controller {
 public:
  explicit TimeLaw(const Airframe& a) : weight_(a.mass * a.gravity) {}
  std::string Name() const override { return "time"; }
  void Reset() override {
    computes.clear();
    commits.clear();
  }
  static ControlOutput At(double t, double weight) {
    ControlOutput out;
    out.valid = true;
    out.thrust = weight * (1.0 + 0.1 * std::sin(7.0 * t));
    out.torque = Eigen::Vector3d(0.01 * std::sin(5.0 * t), 0.01 * std::cos(3.0 * t), 0.001 * t);
    return out;
  }
  ControlOutput Compute(double t, const State& x, const Reference&,
                        const Eigen::Vector4d&) const override {
    computes.push_back({t, x});
    return At(t, weight_);
  }
  void CommitStep(double t, const State& x, const Reference&, const Eigen::Vector4d&) override {
    commits.push_back({t, x});
  }
  struct Call {
    double t;
    State x;
  };
  mutable std::vector<Call> computes;
  std::vector<Call> commits;

 private:
  double weight_;
};

// The analytic plant, recording the command of every stage of every step.
class RecordingPlant : public Plant {
 public:
  explicit RecordingPlant(const Airframe& a) : plant_(a) {}
  const Airframe& airframe() const override { return plant_.airframe(); }
  void Reset(const State& x, const Eigen::Vector4d& omega) override {
    plant_.Reset(x, omega);
    steps.clear();
  }
  State state() const override { return plant_.state(); }
  Eigen::Vector4d rotor_speeds() const override { return plant_.rotor_speeds(); }
  const std::vector<double>& stage_weights() const override { return plant_.stage_weights(); }
  void Step(double t, double dt, StageControl* control) override {
    struct Tap : StageControl {
      StageControl* inner;
      std::vector<Stage>* out;
      ActuatorCommand AtStage(double ts, const State& x, const Eigen::Vector4d& w) override {
        const ActuatorCommand c = inner->AtStage(ts, x, w);
        out->push_back({ts, w, c.u});
        return c;
      }
    } tap;
    steps.emplace_back();
    tap.inner = control;
    tap.out = &steps.back();
    plant_.Step(t, dt, &tap);
  }
  struct Stage {
    double t;
    Eigen::Vector4d omega;  // the stage's rotor speeds
    Eigen::Vector4d u;      // the command the plant received
  };
  std::vector<std::vector<Stage>> steps;  // per step, per stage

 private:
  AnalyticFlightPlant plant_;
};

struct Rig {
  Airframe airframe = Airframe::Thesis();
  TimeLaw* law = nullptr;
  std::unique_ptr<FlightLoop> loop;
  explicit Rig(ActuationMode mode = ActuationMode::kIdeal) {
    airframe.mode = mode;
    auto c = std::make_unique<TimeLaw>(airframe);
    law = c.get();
    std::string error;
    ActuationConfig act;
    act.mode = mode;
    loop = std::make_unique<FlightLoop>(std::move(c), MakeTrajectory("setpoint", {}, &error),
                                        airframe, act);
  }
  FlightSpec Spec(double rate, double delay, double duration = 0.2) const {
    FlightSpec spec;
    spec.duration = duration;
    spec.dt = kDt;
    spec.control_rate = rate;
    spec.control_delay = delay;
    spec.x0.p_W = Eigen::Vector3d(0, 0, 1);
    spec.omega0 = Eigen::Vector4d::Constant(airframe.HoverSpeed());
    return spec;
  }
  // The ideal command s = Allocation() [T, tau] (3.39) of the law at t (independent of the engine's loop).
  Eigen::Vector4d Squares(double t) const {
    const ControlOutput o = TimeLaw::At(t, airframe.mass * airframe.gravity);
    return airframe.Allocation() *
           Eigen::Vector4d(o.thrust, o.torque.x(), o.torque.y(), o.torque.z());
  }
};

// With a rate the plant sees, at every stage of step k, the command of the last sample instant
// j P <= k, and nothing else: exactly (a hold is a copy; no tolerance), and the law is evaluated
// and committed only at the sample instants. Also: the command does change at every sample
// instant (the law varies with t), so the check cannot pass on a constant command.
TEST(FlightTiming, ARateHoldsTheCommandOverEveryStageUntilTheNextSample) {
  Rig rig;
  RecordingPlant plant(rig.airframe);
  SampleRecorder rec;
  const FlightOutcome out = Fly(&plant, rig.loop.get(), rig.Spec(250.0, 0.0), {&rec});
  ASSERT_EQ(out.metrics.status, FlightStatus::kOk);
  const long long period = 4;  // 250 Hz at 1 kHz
  ASSERT_EQ(plant.steps.size(), 200u);
  int changes = 0;
  for (std::size_t k = 0; k < plant.steps.size(); ++k) {
    const long long j = static_cast<long long>(k) / period * period;
    const Eigen::Vector4d expect = rig.Squares(static_cast<double>(j) * kDt);
    ASSERT_EQ(plant.steps[k].size(), 4u);
    for (const auto& st : plant.steps[k]) {
      EXPECT_EQ(st.u, plant.steps[k][0].u) << "step " << k;
      EXPECT_NEAR((st.u - expect).norm(), 0.0, 1e-9 * expect.norm()) << "step " << k;
    }
    if (k > 0 && plant.steps[k][0].u != plant.steps[k - 1][0].u) {
      ++changes;
      EXPECT_EQ(static_cast<long long>(k) % period, 0) << "changed between samples at " << k;
    }
  }
  EXPECT_EQ(changes, 49);  // every sample instant after the first
  // evaluated and committed once per sample instant that starts a step (k = 0, 4, ..., 196;
  // none at k = N = 200: no step follows)
  ASSERT_EQ(rig.law->computes.size(), 50u);
  ASSERT_EQ(rig.law->commits.size(), 50u);
  for (std::size_t i = 0; i < rig.law->computes.size(); ++i) {
    EXPECT_EQ(rig.law->computes[i].t, static_cast<double>(i * period) * kDt);
  }
  // the log of every sample is the held command (what the plant received)
  ASSERT_EQ(rec.samples.size(), 201u);
  for (std::size_t k = 0; k + 1 < rec.samples.size(); ++k) {
    EXPECT_EQ(rec.samples[k].log.u, plant.steps[k][0].u) << k;
    EXPECT_EQ(rec.samples[k].log.t, static_cast<double>(k) * kDt);
  }
  // the final sample closes step 199 and holds its command, with its own time and reference
  const FlightSample& end = rec.samples.back();
  const FlightSample& before = rec.samples[199];
  EXPECT_EQ(end.log.u, before.log.u);
  EXPECT_EQ(end.log.thrust, before.log.thrust);
  EXPECT_EQ(end.log.torque, before.log.torque);
  EXPECT_EQ(end.log.omega_des, before.log.omega_des);
  EXPECT_EQ(end.omega, before.omega);
  EXPECT_EQ(end.saturated, before.saturated);
  EXPECT_EQ(end.log.t, 0.2);
  EXPECT_EQ(end.t, 0.2);
}

// A computation delay L: the command computed at sample j P applies from step j P + L; until the
// first one arrives the rotors are held at their initial speeds (u = omega0^2).
TEST(FlightTiming, ADelayAppliesEachCommandThatMuchLater) {
  Rig rig;
  RecordingPlant plant(rig.airframe);
  const long long period = 4, delay = 6;  // 250 Hz, 6 ms
  Fly(&plant, rig.loop.get(), rig.Spec(250.0, 0.006));
  const Eigen::Vector4d hover = Eigen::Vector4d::Constant(std::pow(rig.airframe.HoverSpeed(), 2));
  ASSERT_EQ(plant.steps.size(), 200u);
  for (std::size_t k = 0; k < plant.steps.size(); ++k) {
    const long long ki = static_cast<long long>(k);
    Eigen::Vector4d expect = hover;
    if (ki >= delay) expect = rig.Squares(static_cast<double>((ki - delay) / period * period) * kDt);
    for (const auto& st : plant.steps[k]) {
      EXPECT_NEAR((st.u - expect).norm(), 0.0, 1e-9 * expect.norm()) << "step " << k;
      EXPECT_EQ(st.u, plant.steps[k][0].u);
    }
  }
}

// Rate 1/dt is a controller sampled every step: the law once per step at its start, held over
// the four stages (what `quadsim compare` flies as "held").
TEST(FlightTiming, RateOneOverDtEvaluatesOncePerStepAndHolds) {
  Rig rig;
  RecordingPlant plant(rig.airframe);
  Fly(&plant, rig.loop.get(), rig.Spec(1.0 / kDt, 0.0));
  EXPECT_EQ(rig.law->computes.size(), 200u);  // none at k = N: no step follows
  for (std::size_t k = 0; k < plant.steps.size(); ++k) {
    const Eigen::Vector4d expect = rig.Squares(static_cast<double>(k) * kDt);
    for (const auto& st : plant.steps[k]) EXPECT_NEAR((st.u - expect).norm(), 0.0, 1e-9 * expect.norm());
  }
}

// Stage (the default) evaluates at every stage, on the stage's time.
TEST(FlightTiming, StageEvaluatesAtEveryIntegratorStage) {
  Rig rig;
  RecordingPlant plant(rig.airframe);
  Fly(&plant, rig.loop.get(), rig.Spec(0.0, 0.0));
  EXPECT_EQ(rig.law->computes.size(), 200u * 4u + 1u);
  for (std::size_t k = 0; k < plant.steps.size(); ++k) {
    for (const auto& st : plant.steps[k]) {
      const Eigen::Vector4d expect = rig.Squares(st.t);
      EXPECT_NEAR((st.u - expect).norm(), 0.0, 1e-9 * expect.norm());
    }
  }
}

// bldc: what is held is the law's evaluation (Omega_des); the ESC's speed loop runs at every
// stage from the stage's true rotor speeds, V = MotorVoltage(Omega_des_held, omega_stage).
// Between samples Omega_des is constant while the voltage follows the rotors.
TEST(FlightTiming, InBldcModeTheDesiredSpeedIsHeldAndTheEscRunsAtEveryStage) {
  Rig rig(ActuationMode::kBldc);
  RecordingPlant plant(rig.airframe);
  SampleRecorder rec;
  Fly(&plant, rig.loop.get(), rig.Spec(250.0, 0.0), {&rec});
  const long long period = 4;
  int varying = 0;
  for (std::size_t k = 0; k < plant.steps.size(); ++k) {
    const std::size_t j = k / period * period;
    EXPECT_EQ(rec.samples[k].log.omega_des, rec.samples[j].log.omega_des) << k;
    for (const auto& st : plant.steps[k]) {
      for (int i = 0; i < 4; ++i) {
        const double v = MotorVoltage(rig.airframe, rig.loop->actuation().k_omega,
                                      rec.samples[j].log.omega_des[i], st.omega[i]);
        EXPECT_EQ(st.u[i], v) << "step " << k << " rotor " << i;
      }
      if (st.u != plant.steps[k][0].u) ++varying;
    }
  }
  EXPECT_GT(varying, 100);  // the voltage moves with the rotor speeds within a step
}

// A sensor: Measure once per sample k = 0..N with the true state at t = k dt; the law reads
// (and commits) the measured state at its sample instants; samples carry both.
class BiasSensor : public StateSensor {
 public:
  void Reset() override {
    calls.clear();
    ++resets;
  }
  State Measure(long long k, double t, const State& x) override {
    calls.push_back({k, t, x});
    State m = x;
    m.p_W += Eigen::Vector3d(0.1, -0.2, 0.3);
    return m;
  }
  struct Call {
    long long k;
    double t;
    State x;
  };
  std::vector<Call> calls;
  int resets = 0;
};

TEST(FlightTiming, TheLawReadsTheSensorAtItsSampleInstants) {
  Rig rig;
  RecordingPlant plant(rig.airframe);
  BiasSensor sensor;
  FlightSpec spec = rig.Spec(250.0, 0.0);
  spec.sensor = &sensor;
  SampleRecorder rec;
  Fly(&plant, rig.loop.get(), spec, {&rec});
  EXPECT_EQ(sensor.resets, 1);
  ASSERT_EQ(sensor.calls.size(), 201u);
  for (std::size_t k = 0; k < sensor.calls.size(); ++k) {
    EXPECT_EQ(sensor.calls[k].k, static_cast<long long>(k));
    EXPECT_EQ(sensor.calls[k].t, static_cast<double>(k) * kDt);
    EXPECT_EQ(sensor.calls[k].x.p_W, rec.samples[k].x.p_W);
    EXPECT_EQ(rec.samples[k].measured.p_W, rec.samples[k].x.p_W + Eigen::Vector3d(0.1, -0.2, 0.3));
  }
  ASSERT_EQ(rig.law->computes.size(), 50u);  // none at k = N (no step follows)
  for (std::size_t i = 0; i < rig.law->computes.size(); ++i) {
    EXPECT_EQ(rig.law->computes[i].x.p_W, rec.samples[4 * i].measured.p_W);
  }
  for (std::size_t i = 0; i < rig.law->commits.size(); ++i) {
    EXPECT_EQ(rig.law->commits[i].x.p_W, rec.samples[4 * i].measured.p_W);
  }
  // without a sensor the measured state is the true one
  SampleRecorder plain;
  Fly(&plant, rig.loop.get(), rig.Spec(250.0, 0.0), {&plain});
  for (const FlightSample& s : plain.samples) EXPECT_EQ(s.measured.p_W, s.x.p_W);
}

TEST(FlightTiming, ASensorNeedsARate) {
  Rig rig;
  RecordingPlant plant(rig.airframe);
  BiasSensor sensor;
  FlightSpec spec = rig.Spec(0.0, 0.0);
  spec.sensor = &sensor;
  EXPECT_THROW(Fly(&plant, rig.loop.get(), spec), std::invalid_argument);
}

TEST(FlightTiming, CheckControlTimingStatesTheRules) {
  long long p = -1, l = -1;
  EXPECT_EQ(CheckControlTiming(0.0, 0.0, 1e-3, &p, &l), "");
  EXPECT_EQ(p, 0);
  EXPECT_EQ(CheckControlTiming(250.0, 0.004, 1e-3, &p, &l), "");
  EXPECT_EQ(p, 4);
  EXPECT_EQ(l, 4);
  EXPECT_EQ(CheckControlTiming(1.0 / 1e-3, 0.0, 1e-3, &p, &l), "");
  EXPECT_EQ(p, 1);
  EXPECT_EQ(CheckControlTiming(100.0, 0.0, 1e-4, &p, &l), "");
  EXPECT_EQ(p, 100);
  // not whole numbers of steps, or below one step
  for (double rate : std::vector<double>{300.0, 2000.0, 1e300, 1e-300, -1.0, NAN, INFINITY}) {
    const std::string e = CheckControlTiming(rate, 0.0, 1e-3, &p, &l);
    EXPECT_EQ(e.rfind("control_rate: ", 0), 0u) << rate << ": " << e;
  }
  EXPECT_NE(CheckControlTiming(300.0, 0.0, 1e-3, nullptr, nullptr).find("whole number"),
            std::string::npos);
  for (double delay : std::vector<double>{0.0015, -0.001, NAN, 1e300}) {
    const std::string e = CheckControlTiming(250.0, delay, 1e-3, &p, &l);
    EXPECT_EQ(e.rfind("control_delay: ", 0), 0u) << delay << ": " << e;
  }
  // a delay needs a rate
  EXPECT_EQ(CheckControlTiming(0.0, 0.002, 1e-3, &p, &l).rfind("control_delay: ", 0), 0u);
  Rig rig;
  RecordingPlant plant(rig.airframe);
  EXPECT_THROW(Fly(&plant, rig.loop.get(), rig.Spec(300.0, 0.0)), std::invalid_argument);
}

// A sample's time is k dt as a decimal (issue 20 item 7): the double nearest k dt, not the
// product k * dt, which carries float noise (9999 * 0.005 = 49.995000000000005). Given dt =
// 0.005 s (1/dt whole) and dt = 0.003 s (1/dt not whole), when a flight logs its samples, then
// sample k's t is exactly (k m) / 10^n for dt = m / 10^n (an exact numerator, one correctly
// rounded division), so it prints as the decimal; the flight's own time (the stage times the
// law sees) stays k * dt.
TEST(FlightTiming, SampleTimesAreKDtAsDecimals) {
  EXPECT_NE(9999 * 0.005, 49.995);  // the product's noise, as a 50 s flight at 5 ms logged it
  for (const auto& [dt, m, den] : std::vector<std::tuple<double, double, double>>{
           {0.005, 5.0, 1000.0}, {0.003, 3.0, 1000.0}, {1e-3, 1.0, 1000.0}, {2.5e-4, 25.0, 1e5}}) {
    SCOPED_TRACE(dt);
    Rig rig;
    RecordingPlant plant(rig.airframe);
    SampleRecorder rec;
    FlightSpec spec = rig.Spec(0.0, 0.0, 2.0);
    spec.dt = dt;
    spec.x0.p_W.z() = 100.0;  // the law of time only tilts and sinks: no ground within 2 s
    const FlightOutcome out = Fly(&plant, rig.loop.get(), spec, {&rec});
    ASSERT_EQ(out.metrics.status, FlightStatus::kOk) << out.metrics.status_reason;
    ASSERT_EQ(rec.samples.size(), static_cast<std::size_t>(std::llround(2.0 / dt)) + 1);
    int noisy = 0;  // samples where the product k * dt is not the decimal
    for (std::size_t k = 0; k < rec.samples.size(); ++k) {
      const double decimal = static_cast<double>(k) * m / den;
      ASSERT_EQ(rec.samples[k].t, decimal) << k;
      if (static_cast<double>(k) * dt != decimal) ++noisy;
      if (k < plant.steps.size()) ASSERT_EQ(plant.steps[k][0].t, static_cast<double>(k) * dt);
    }
    std::printf("[ sample time ] dt = %g s: %d of %zu products k * dt are not the decimal\n", dt,
                noisy, rec.samples.size());
    if (dt != 1e-3) EXPECT_GT(noisy, 0);
    const double end = static_cast<double>(rec.samples.size() - 1) * m / den;  // 2 s, or
    EXPECT_EQ(rec.samples.back().t, end);  // 2.001 s for 667 steps of 3 ms
    EXPECT_EQ(out.t_end, end);
  }
}

// ------------------------------------------------------------------------------------------
// Honest logs: the sample's command columns are the step's effective command.

// Stage evaluation on RK4: T, tau, u of the sample of step k are the RK4-weighted means of the
// law at its four stage times t_k, t_k + dt/2 (twice), t_k + dt: (v(t) + 4 v(t + dt/2) +
// v(t + dt)) / 6, computed here from the law's closed form; 1e-12 relative (rounding). The
// ideal rotor speeds are sqrt of the weighted mean of max(u, 0). The first-stage value differs
// by ~1e-4 relative, so the check separates the two.
TEST(FlightLogs, StageLogsAreTheStageWeightedMeanOfTheStep) {
  Rig rig;
  RecordingPlant plant(rig.airframe);
  SampleRecorder rec;
  Fly(&plant, rig.loop.get(), rig.Spec(0.0, 0.0), {&rec});
  const double w = rig.airframe.mass * rig.airframe.gravity;
  ASSERT_EQ(rec.samples.size(), 201u);
  int differs = 0;
  for (std::size_t k = 0; k + 1 < rec.samples.size(); ++k) {
    const double t = static_cast<double>(k) * kDt;
    const double ts[4] = {t, t + 0.5 * kDt, t + 0.5 * kDt, t + kDt};
    const double b[4] = {1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6};
    double thrust = 0.0;
    Eigen::Vector3d torque = Eigen::Vector3d::Zero();
    Eigen::Vector4d u = Eigen::Vector4d::Zero(), pos = Eigen::Vector4d::Zero();
    for (int s = 0; s < 4; ++s) {
      const ControlOutput o = TimeLaw::At(ts[s], w);
      thrust += b[s] * o.thrust;
      torque += b[s] * o.torque;
      const Eigen::Vector4d sq = rig.Squares(ts[s]);
      u += b[s] * sq;
      pos += b[s] * sq.cwiseMax(0.0);
    }
    const FlightLog& log = rec.samples[k].log;
    EXPECT_NEAR(log.thrust, thrust, 1e-12 * thrust) << k;
    EXPECT_NEAR((log.torque - torque).norm(), 0.0, 1e-12 * (1e-3 + torque.norm())) << k;
    EXPECT_NEAR((log.u - u).norm(), 0.0, 1e-12 * u.norm()) << k;
    EXPECT_NEAR((rec.samples[k].omega - pos.cwiseSqrt()).norm(), 0.0, 1e-12 * 1e3) << k;
    // what the plant received: the same mean of the recorded stage commands
    Eigen::Vector4d seen = Eigen::Vector4d::Zero();
    for (int s = 0; s < 4; ++s) seen += b[s] * plant.steps[k][s].u;
    EXPECT_NEAR((log.u - seen).norm(), 0.0, 1e-12 * u.norm());
    if (std::abs(log.thrust - TimeLaw::At(t, w).thrust) > 1e-6 * thrust) ++differs;
    EXPECT_EQ(rec.samples[k].log.t, t);  // the reference and time stay the sample's
  }
  EXPECT_GT(differs, 150);
  // the final sample closes step 199 and holds its command (not a fresh evaluation at t = 0.2)
  const FlightSample& end = rec.samples.back();
  EXPECT_EQ(end.log.thrust, rec.samples[199].log.thrust);
  EXPECT_EQ(end.log.torque, rec.samples[199].log.torque);
  EXPECT_EQ(end.log.u, rec.samples[199].log.u);
  EXPECT_EQ(end.omega, rec.samples[199].omega);
  EXPECT_NE(end.log.thrust, TimeLaw::At(0.2, w).thrust);
  EXPECT_EQ(end.log.t, 0.2);  // its own time and reference
  EXPECT_EQ(end.log.ref.p, rig.loop->trajectory().At(0.2).p);
}

// A plant with one stage per step (weight 1, as explicit Euler): the log is that stage's
// evaluation exactly.
class OneStagePlant : public Plant {
 public:
  explicit OneStagePlant(const Airframe& a) : a_(a) {}
  const Airframe& airframe() const override { return a_; }
  void Reset(const State& x, const Eigen::Vector4d& omega) override {
    x_ = x;
    omega_ = omega;
  }
  State state() const override { return x_; }
  Eigen::Vector4d rotor_speeds() const override { return omega_; }
  const std::vector<double>& stage_weights() const override { return EulerStageWeights(); }
  void Step(double t, double, StageControl* control) override {
    last = control->AtStage(t, x_, omega_);
  }
  ActuatorCommand last;

 private:
  Airframe a_;
  State x_;
  Eigen::Vector4d omega_ = Eigen::Vector4d::Zero();
};

TEST(FlightLogs, WithOneStageTheLogIsThatStagesCommandExactly) {
  Rig rig;
  OneStagePlant plant(rig.airframe);
  SampleRecorder rec;
  Fly(&plant, rig.loop.get(), rig.Spec(0.0, 0.0, 0.01), {&rec});
  const double w = rig.airframe.mass * rig.airframe.gravity;
  for (std::size_t k = 0; k + 1 < rec.samples.size(); ++k) {
    EXPECT_EQ(rec.samples[k].log.thrust, TimeLaw::At(static_cast<double>(k) * kDt, w).thrust);
  }
  // the final sample holds the command of the step it closes
  EXPECT_EQ(rec.samples.back().log.thrust, rec.samples[rec.samples.size() - 2].log.thrust);
}

// A law of the rotors: rotors 1 and 3 asked s_h cos(2 pi t / 0.2) (negative half the time),
// rotors 2 and 4 above Omega_max^2 always (pairs equal: no roll or pitch torque, the vehicle
// stays level). Per step the saturated fraction is the RK4 weight of the stages at which
// s_1 < 0 (computed here), and the metrics integrate it: rotor 1 about half the flight, within
// the quadrature's error (<= dt/3 per sign change, 10 changes in 1 s, plus dt for the ends),
// rotor 2 the whole flight. A law within the limits (TimeLaw) is never counted.
class RotorLaw : public Controller {
 public:
  explicit RotorLaw(const Airframe& a) : a_(a) {}
  std::string Name() const override { return "rotors"; }
  void Reset() override {}
  static Eigen::Vector4d At(double t, const Airframe& a) {
    const double h = a.HoverSpeed() * a.HoverSpeed();
    const double c = h * std::cos(2.0 * M_PI * t / 0.2), big = 1.21 * a.omega_max * a.omega_max;
    return Eigen::Vector4d(c, big, c, big);
  }
  ControlOutput Compute(double t, const State&, const Reference&,
                        const Eigen::Vector4d&) const override {
    ControlOutput out;
    out.valid = true;
    out.rotors = true;
    out.squares = At(t, a_);
    return out;
  }
  void CommitStep(double, const State&, const Reference&, const Eigen::Vector4d&) override {}

 private:
  Airframe a_;
};

TEST(FlightLogs, SaturationIsCountedPerStageAndIntegrated) {
  Airframe af = Airframe::Thesis();
  std::string error;
  FlightLoop loop(std::make_unique<RotorLaw>(af), MakeTrajectory("setpoint", {}, &error), af, {});
  AnalyticFlightPlant plant(af);
  FlightSpec spec;
  spec.duration = 1.0;
  spec.dt = kDt;
  spec.x0.p_W.z() = 100.0;
  spec.omega0 = Eigen::Vector4d::Constant(af.HoverSpeed());
  SampleRecorder rec;
  const FlightOutcome out = Fly(&plant, &loop, spec, {&rec});
  const double b[4] = {1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6};
  for (std::size_t k = 0; k + 1 < rec.samples.size(); ++k) {
    const double t = static_cast<double>(k) * kDt;
    const double ts[4] = {t, t + 0.5 * kDt, t + 0.5 * kDt, t + kDt};
    double f = 0.0;
    for (int s = 0; s < 4; ++s) f += b[s] * (RotorLaw::At(ts[s], af)[0] < 0.0 ? 1.0 : 0.0);
    EXPECT_NEAR(rec.samples[k].saturated[0], f, 1e-15) << k;
    EXPECT_EQ(rec.samples[k].saturated[1], 1.0);
    EXPECT_EQ(rec.samples[k].saturated[2], rec.samples[k].saturated[0]);
    EXPECT_EQ(rec.samples[k].saturated_any, 1.0);
  }
  const MetricsResult& m = out.metrics;
  ASSERT_EQ(m.status, FlightStatus::kOk) << m.status_reason;
  EXPECT_NEAR(m.time_saturated[0], 0.5, 10 * kDt / 3 + kDt);
  EXPECT_NEAR(m.time_saturated[1], 1.0, 1e-12);
  EXPECT_NEAR(m.saturated_fraction()[1], 1.0, 1e-12);
  EXPECT_NEAR(m.first_saturated[0], 0.05, kDt);  // cos turns negative at t = 0.05 s
  EXPECT_EQ(m.first_saturated[1], 0.0);
  EXPECT_NEAR(m.time_any_saturated, 1.0, 1e-12);
  EXPECT_EQ(m.first_any_saturated, 0.0);
  // within the limits: never counted
  Rig rig;
  RecordingPlant rp(rig.airframe);
  const FlightOutcome in = Fly(&rp, rig.loop.get(), rig.Spec(0.0, 0.0));
  EXPECT_EQ(in.metrics.time_any_saturated, 0.0);
  EXPECT_TRUE(std::isnan(in.metrics.first_any_saturated));
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(std::isnan(in.metrics.first_saturated[i]));
}

// ------------------------------------------------------------------------------------------
// The status rule of an invalid controller output (issue 20 item 7): a hover law (T = m g, no
// torque, so the vehicle flies on the fallback command either way) that flags its output
// invalid over (from, to). Invalid at every sample for 1 s (MetricsConfig::invalid_time) ends
// the flight diverged at the sample that completes the second; a shorter invalid span (the
// shipped flights have up to 0.20 s, their negative-thrust take-off) stays ok; a flight shorter
// than 1 s whose output was never valid (a sensor bias of 1e308 gave valid = 0 on every row and
// ended ok) ends diverged at its last sample.
class InvalidLaw : public Controller {
 public:
  InvalidLaw(const Airframe& a, double from, double to)
      : weight_(a.mass * a.gravity), from_(from), to_(to) {}
  std::string Name() const override { return "invalid"; }
  void Reset() override {}
  ControlOutput Compute(double t, const State&, const Reference&,
                        const Eigen::Vector4d&) const override {
    ControlOutput out;
    out.thrust = weight_;
    // invalid at the stage times inside (from, to): the samples of steps from/dt .. to/dt - 1
    out.valid = !(t > from_ + 1e-9 && t < to_ - 1e-9);
    return out;
  }
  void CommitStep(double, const State&, const Reference&, const Eigen::Vector4d&) override {}

 private:
  double weight_, from_, to_;
};

FlightOutcome FlyInvalid(double from, double to, double duration) {
  const Airframe af = Airframe::Thesis();
  std::string error;
  FlightLoop loop(std::make_unique<InvalidLaw>(af, from, to), MakeTrajectory("setpoint", {}, &error),
                  af, {});
  AnalyticFlightPlant plant(af);
  FlightSpec spec;
  spec.duration = duration;
  spec.dt = kDt;
  spec.x0.p_W.z() = 1.0;
  spec.omega0 = Eigen::Vector4d::Constant(af.HoverSpeed());
  return Fly(&plant, &loop, spec);
}

TEST(FlightStatusRules, AnOutputInvalidForOneSecondEndsDiverged) {
  // invalid from 0.5 s on: diverged at 1.5 s, the reason saying since when
  FlightOutcome out = FlyInvalid(0.5, 1e9, 3.0);
  EXPECT_EQ(out.metrics.status, FlightStatus::kDiverged);
  EXPECT_NEAR(out.metrics.status_time, 1.5, 1e-9);
  EXPECT_EQ(out.t_end, out.metrics.status_time);
  EXPECT_NE(out.metrics.status_reason.find("invalid at every sample for 1 s (since t = 0.5 s)"),
            std::string::npos)
      << out.metrics.status_reason;
  // invalid for 0.9 s, then valid again: ok
  out = FlyInvalid(0.5, 1.4, 3.0);
  EXPECT_EQ(out.metrics.status, FlightStatus::kOk) << out.metrics.status_reason;
  // never valid, a 0.5 s flight: diverged at its end
  out = FlyInvalid(0.0, 1e9, 0.5);
  EXPECT_EQ(out.metrics.status, FlightStatus::kDiverged);
  EXPECT_NEAR(out.metrics.status_time, 0.5, 1e-12);
  EXPECT_NE(out.metrics.status_reason.find("never valid"), std::string::npos)
      << out.metrics.status_reason;
  // always valid: ok
  out = FlyInvalid(1e9, 1e9, 1.5);
  EXPECT_EQ(out.metrics.status, FlightStatus::kOk) << out.metrics.status_reason;
}

}  // namespace
}  // namespace quadsim
