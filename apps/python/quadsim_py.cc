// The Python module quadsim._quadsim (pybind11): scenarios, runs, studies, a step-wise
// environment and Python control laws. The pure-Python package apps/python/quadsim/ wraps it
// (docs/own-law.md, apps/python/README.md).
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/io/input_error.h"
#include "apps/io/scenario.h"
#include "apps/run/runner.h"
#include "apps/study/studies.h"
#include "apps/study/study_sweep.h"
#include "controller/control/controller.h"
#include "controller/control/flight_loop.h"
#include "controller/sim/columns.h"
#include "controller/trajectory/trajectories.h"
#include "plugin/mujoco_plant.h"

namespace py = pybind11;

namespace quadsim {
namespace {

py::object Json(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

py::array_t<double> Vec(const double* p, int n) {
  py::array_t<double> a(n);
  for (int i = 0; i < n; ++i) a.mutable_at(i) = p[i];
  return a;
}

py::dict StateDict(double t, const State& x, const Eigen::Vector4d& omega) {
  py::dict d;
  d["t"] = t;
  d["position"] = Vec(x.p_W.data(), 3);
  d["velocity"] = Vec(x.v_W.data(), 3);
  d["euler"] = Vec(x.euler.data(), 3);
  d["body_rates"] = Vec(x.w_B.data(), 3);
  d["rotor_speeds"] = Vec(omega.data(), 4);
  return d;
}

py::dict ReferenceDict(const Reference& r) {
  py::dict d;
  d["position"] = Vec(r.p.data(), 3);
  d["velocity"] = Vec(r.v.data(), 3);
  d["acceleration"] = Vec(r.a.data(), 3);
  d["yaw"] = r.psi;
  d["yaw_rate"] = r.psi_dot;
  d["yaw_acceleration"] = r.psi_ddot;
  return d;
}

py::dict VehicleDict(const Airframe& a) {
  py::dict d;
  d["mass"] = a.mass;
  d["gravity"] = a.gravity;
  d["inertia"] = Vec(a.inertia.data(), 3);
  d["arm_length"] = a.arm_length;
  d["k_t"] = a.k_t;
  d["k_d"] = a.k_d;
  d["j_r"] = a.j_r;
  d["omega_max"] = a.omega_max;
  d["thrust_max"] = a.ThrustMax();
  return d;
}

// A Python object as a control law: law.compute(state, reference) returns four numbers, the
// wrench [T, tau_phi, tau_theta, tau_psi] (law.output == "wrench", the default) or the squared
// rotor speeds (law.output == "rotors"); optional law.reset() and law.commit(state, reference)
// (once per step). Runs in the calling thread with the GIL held. A non-finite number in the
// command ends the flight `diverged`, the reason naming the law (Fault), as for a law loaded
// through the C ABI (controller/abi/quadsim_law.h, docs/own-law.md).
//
// A KeyboardInterrupt or SystemExit raised in the law is not a flight result: it is kept in
// *stop (when given) and the flight ends; quadsim.run raises it again (PythonStop). Any other
// exception ends the flight with status "error", its message in Run.error.
using PythonStop = std::shared_ptr<std::shared_ptr<py::error_already_set>>;

class PythonController : public Controller {
 public:
  explicit PythonController(py::object law, PythonStop stop = nullptr)
      : law_(std::move(law)), stop_(std::move(stop)) {
    rotors_ = py::hasattr(law_, "output") && py::str(law_.attr("output")).cast<std::string>() ==
                                                   "rotors";
  }
  std::string Name() const override {
    return py::hasattr(law_, "name") ? py::str(law_.attr("name")).cast<std::string>()
                                     : std::string("python");
  }
  void Reset() override {
    fault_.clear();
    Call([&] {
      if (py::hasattr(law_, "reset")) law_.attr("reset")();
    });
  }
  bool Fault(std::string* reason) const override {
    if (fault_.empty()) return false;
    if (reason != nullptr) *reason = fault_;
    return true;
  }
  ControlOutput Compute(double t, const State& x, const Reference& r,
                        const Eigen::Vector4d& omega) const override {
    py::object u;
    Call([&] { u = law_.attr("compute")(StateDict(t, x, omega), ReferenceDict(r)); });
    ControlOutput out;
    if (py::isinstance<py::dict>(u)) {  // {"command": [4], "euler_desired": [3] (optional)}
      const py::dict d = u.cast<py::dict>();
      if (d.contains("euler_desired")) {
        const std::vector<double> e = d["euler_desired"].cast<std::vector<double>>();
        if (e.size() == 3 && std::isfinite(e[0]) && std::isfinite(e[1]) && std::isfinite(e[2])) {
          out.euler_des = Eigen::Vector3d(e[0], e[1], e[2]);
        }
      }
      u = d["command"];
    }
    const std::vector<double> v = u.cast<std::vector<double>>();
    if (v.size() != 4) throw std::runtime_error("a Python law's compute must return 4 numbers");
    out.valid = true;
    for (double e : v) out.valid = out.valid && std::isfinite(e);
    if (!out.valid) {  // zero and invalid: the loop never passes NaN to the plant
      if (fault_.empty()) {
        std::ostringstream os;
        os.precision(10);
        os << "Python law '" << Name() << "': compute returned a non-finite "
           << (rotors_ ? "rotor command" : "wrench") << " [" << v[0] << ", " << v[1] << ", "
           << v[2] << ", " << v[3] << "] at t = " << t << " s";
        fault_ = os.str();
      }
      return out;
    }
    if (rotors_) {
      out.rotors = true;
      out.squares = Eigen::Vector4d(v[0], v[1], v[2], v[3]);
    } else {
      out.thrust = v[0];
      out.torque = Eigen::Vector3d(v[1], v[2], v[3]);
    }
    return out;
  }
  void CommitStep(double t, const State& x, const Reference& r,
                  const Eigen::Vector4d& omega) override {
    Call([&] {
      if (py::hasattr(law_, "commit")) {
        law_.attr("commit")(StateDict(t, x, omega), ReferenceDict(r));
      }
    });
  }

 private:
  // Runs f; a KeyboardInterrupt or SystemExit is kept for quadsim.run to raise again.
  template <class F>
  void Call(F&& f) const {
    try {
      f();
    } catch (py::error_already_set& e) {
      if (stop_ != nullptr && !*stop_ &&
          (e.matches(PyExc_KeyboardInterrupt) || e.matches(PyExc_SystemExit))) {
        *stop_ = std::make_shared<py::error_already_set>(e);
      }
      throw;
    }
  }

  py::object law_;
  PythonStop stop_;
  bool rotors_ = false;
  mutable std::string fault_;  // the first non-finite command (empty: none); Reset clears it
};

// The action of the step-wise environment as a controller: the wrench or rotor squares it was
// last given, held over the step.
class ActionController : public Controller {
 public:
  std::string Name() const override { return "action"; }
  void Reset() override {}
  ControlOutput Compute(double, const State&, const Reference&,
                        const Eigen::Vector4d&) const override {
    return out_;
  }
  void CommitStep(double, const State&, const Reference&, const Eigen::Vector4d&) override {}
  void Set(const ControlOutput& out) { out_ = out; }

 private:
  ControlOutput out_;
};

class Stages : public StageControl {
 public:
  Stages(const FlightLoop* loop, FlightLog* log) : loop_(loop), log_(log) {}
  ActuatorCommand AtStage(double t, const State& x, const Eigen::Vector4d& omega) override {
    return loop_->Compute(t, x, omega, stage_++ == 0 ? log_ : nullptr);
  }

 private:
  const FlightLoop* loop_;
  FlightLog* log_;
  int stage_ = 0;
};

// The step-wise environment (Gymnasium conventions, apps/python/quadsim/__init__.py): one
// MuJoCo step of the scenario's dt per call, the action held over it.
class StepEnv {
 public:
  StepEnv(const Scenario& s, const std::string& action) : s_(s), rotors_(action == "rotors") {
    if (action != "rotors" && action != "wrench") {
      throw ScenarioError("Env: action must be 'wrench' or 'rotors', got '" + action + "'");
    }
    sp_ = MakeScenarioPlant(s_);
    law_ = MakeFlightLoop(s_, sp_->nominal);
    std::string error;
    auto controller = std::make_unique<ActionController>();
    action_ = controller.get();
    Airframe believed = sp_->nominal;
    if (s_.controller_mass) believed.mass = *s_.controller_mass;
    loop_ = std::make_unique<FlightLoop>(
        std::move(controller), MakeTrajectory(s_.trajectory, s_.trajectory_params, &error),
        believed, law_->actuation());
  }

  // Puts the vehicle at the scenario's initial state; t = 0.
  void Reset() {
    sp_->plant->Reset(sp_->x0, sp_->omega0);
    law_->Reset();
    k_ = 0;
  }
  double t() const { return static_cast<double>(k_) * s_.dt; }
  long long steps() const { return std::llround(s_.duration / s_.dt); }
  State state() const { return sp_->plant->state(); }
  Eigen::Vector4d omega() const { return sp_->plant->rotor_speeds(); }
  Reference reference() const { return law_->trajectory().At(t()); }

  // The scenario's own law at the current state (its memory advanced once, as a flight would):
  // the wrench it commands (or, with action "rotors", its squared rotor speeds).
  std::vector<double> LawAction() {
    const State x = state();
    const Eigen::Vector4d w = omega();
    law_->CommitStep(t(), x, w);
    FlightLog log;
    law_->Compute(t(), x, w, &log);
    if (rotors_) return {log.squares[0], log.squares[1], log.squares[2], log.squares[3]};
    return {log.thrust, log.torque[0], log.torque[1], log.torque[2]};
  }

  // One step with the action held; returns false when the plant reports itself unstable.
  bool Step(const std::vector<double>& a, std::string* reason) {
    if (a.size() != 4) throw std::invalid_argument("the action must hold 4 numbers");
    ControlOutput out;
    out.valid = true;
    if (rotors_) {
      out.rotors = true;
      out.squares = Eigen::Vector4d(a[0], a[1], a[2], a[3]);
    } else {
      out.thrust = a[0];
      out.torque = Eigen::Vector3d(a[1], a[2], a[3]);
    }
    action_->Set(out);
    FlightLog log;
    Stages stages(loop_.get(), &log);
    sp_->plant->Step(t(), s_.dt, &stages);
    ++k_;
    return !sp_->plant->Unstable(reason);
  }
  const Scenario& scenario() const { return s_; }
  const Airframe& airframe() const { return sp_->plant->airframe(); }

 private:
  Scenario s_;
  bool rotors_;
  std::unique_ptr<ScenarioPlant> sp_;
  std::unique_ptr<FlightLoop> law_;   // the scenario's own law (LawAction)
  std::unique_ptr<FlightLoop> loop_;  // the action's allocation, as any law's
  ActionController* action_ = nullptr;
  long long k_ = 0;
};

py::dict RunDict(const RunResult& r) {
  py::dict d;
  d["status"] = std::string(ToString(r.status));
  d["error"] = r.error;
  d["metrics"] = Json(r.metrics);
  py::dict ts;
  const std::size_t rows = r.timeseries.rows(), cols = r.timeseries.columns.size();
  for (std::size_t c = 0; c < cols; ++c) {
    py::array_t<double> a(rows);
    for (std::size_t i = 0; i < rows; ++i) a.mutable_at(i) = r.timeseries.data[i * cols + c];
    ts[py::str(r.timeseries.columns[c])] = a;
  }
  d["timeseries"] = ts;
  return d;
}

}  // namespace
}  // namespace quadsim

PYBIND11_MODULE(_quadsim, m) {
  using namespace quadsim;
  m.doc() = "quadsim: quadrotor simulation (MuJoCo), control laws, studies";
  // Bad input (file, line, key in the message) as a ValueError subclass.
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);

  py::class_<Scenario>(m, "Scenario")
      .def_readonly("name", &Scenario::name)
      .def_readonly("file", &Scenario::file)
      .def_readonly("controller", &Scenario::controller)
      .def_readonly("trajectory", &Scenario::trajectory)
      .def_readonly("duration", &Scenario::duration)
      .def_readonly("dt", &Scenario::dt)
      .def_readonly("integrator", &Scenario::integrator)
      .def_readonly("seed", &Scenario::seed);

  m.def("load_scenario", &LoadScenario, py::arg("path"),
        py::arg("overrides") = std::vector<std::string>{},
        "A scenario file with `--set`-style overrides ['key=value', ...]; bad input raises "
        "InputError naming the file, line and key.");

  m.def(
      "_run",
      [](const Scenario& s, py::object law) {
        Scenario run = s;
        PythonStop stop = std::make_shared<std::shared_ptr<py::error_already_set>>();
        if (!law.is_none()) {
          run.make_controller = [law, stop](const Airframe&) -> std::unique_ptr<Controller> {
            return std::make_unique<PythonController>(law, stop);
          };
          run.controller = PythonController(law).Name();
        }
        RunOptions o;  // no video; the time series kept
        RunResult r = RunScenario(run, o);
        // Ctrl-C or sys.exit() inside the law ends the call, not just the flight
        if (*stop) throw **stop;
        return RunDict(r);
      },
      py::arg("scenario"), py::arg("law") = py::none());

  m.def(
      "_sweep",
      [](const std::string& path, const std::vector<std::string>& overrides, int threads) {
        // as the command line's --threads (a non-negative number; 0 = all cores)
        if (threads < 0) {
          throw InputError(path + ": key 'threads': must be >= 0 (0 = all cores), got " +
                           std::to_string(threads));
        }
        const SweepSpec spec = LoadSweepSpec(path, overrides);
        std::vector<SweepRun> runs;
        {
          py::gil_scoped_release release;  // the flights run in C++ threads
          runs = RunSweep(spec, threads);
        }
        py::list out;
        for (const SweepRun& r : runs) {
          py::dict d = Json(FlightJson(r.flight)).cast<py::dict>();
          d["label"] = r.label;
          d["mass"] = r.mass;
          d["controller"] = r.scenario.controller;
          out.append(d);
        }
        return py::make_tuple(out, SweepCsv(spec, runs));
      },
      py::arg("path"), py::arg("overrides") = std::vector<std::string>{}, py::arg("threads") = 0);

  py::class_<StepEnv>(m, "_StepEnv")
      .def(py::init<const Scenario&, const std::string&>())
      .def("reset", &StepEnv::Reset)
      .def_property_readonly("t", &StepEnv::t)
      .def_property_readonly("steps", &StepEnv::steps)
      .def("state",
           [](const StepEnv& e) { return StateDict(e.t(), e.state(), e.omega()); })
      .def("reference", [](const StepEnv& e) { return ReferenceDict(e.reference()); })
      .def("vehicle", [](const StepEnv& e) { return VehicleDict(e.airframe()); })
      .def("law_action", &StepEnv::LawAction)
      .def("step", [](StepEnv& e, const std::vector<double>& a) {
        std::string reason;
        const bool ok = e.Step(a, &reason);
        return py::make_tuple(ok, reason);
      });

  m.def("_reseed", [](const Scenario& s, unsigned long long seed) {
    Scenario out = s;
    out.seed = seed;
    out.wind.seed = seed;
    return out;
  });

  m.attr("TIMESERIES_COLUMNS") = TimeSeriesColumnNames();
}
