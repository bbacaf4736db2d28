#include "controller/abi/law_library.h"

#include <dlfcn.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <exception>
#include <mutex>
#include <sstream>

#include "controller/abi/law_call.h"

namespace quadsim {
namespace {

std::string Num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

bool PlainName(const char* s, bool allow_dash) {
  if (s == nullptr || *s == '\0' || std::strlen(s) > 64) return false;
  for (const char* c = s; *c; ++c) {
    const bool ok = (*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') ||
                    (*c >= '0' && *c <= '9') || *c == '_' || (allow_dash && *c == '-');
    if (!ok) return false;
  }
  return true;
}

// Marks the calling thread as inside `function` of `lib` for the scope (ThisThreadLawCall).
class InCall {
 public:
  InCall(const LawLibrary& lib, const char* function, double t) : site_(ThisThreadLawCall()) {
    site_->t.store(t, std::memory_order_relaxed);
    site_->function.store(function, std::memory_order_relaxed);
    site_->library.store(lib.path().c_str(), std::memory_order_relaxed);
    site_->calls.fetch_add(1, std::memory_order_relaxed);
  }
  ~InCall() { site_->library.store(nullptr, std::memory_order_relaxed); }
  InCall(const InCall&) = delete;
  InCall& operator=(const InCall&) = delete;

 private:
  LawCallSite* site_;
};

// What a C++ exception that left a library function says (it must not cross the C ABI: caught
// here, at the boundary, and reported like any other failure of the law).
std::string Thrown(const char* function) {
  try {
    throw;
  } catch (const std::exception& e) {
    return std::string(function) + " threw a C++ exception: " + e.what();
  } catch (...) {
    return std::string(function) + " threw a C++ exception (not a std::exception)";
  }
}

// The adapter: one instance of the law per controller (per flight).
class PluginController : public Controller {
 public:
  PluginController(std::shared_ptr<const LawLibrary> lib, quadsim_law* law)
      : lib_(std::move(lib)), law_(law) {}
  ~PluginController() override {
    try {
      InCall in(*lib_, "quadsim_law_destroy", NAN);
      lib_->functions().destroy(law_);
    } catch (...) {
      // nothing left to report to: the flight is over
    }
  }

  std::string Name() const override { return lib_->name(); }
  void Reset() override {
    faulted_.store(false);
    fault_.clear();
    try {
      InCall in(*lib_, "quadsim_law_reset", NAN);
      lib_->functions().reset(law_);
    } catch (...) {
      Fail(0.0, Thrown("quadsim_law_reset"));
    }
  }

  ControlOutput Compute(double t, const State& x, const Reference& r,
                        const Eigen::Vector4d& omega) const override {
    ControlOutput out;
    if (faulted_.load(std::memory_order_relaxed)) return out;  // zero, invalid
    const quadsim_law_state s = ToC(t, x, omega);
    const quadsim_law_reference ref = ToC(r);
    quadsim_law_output o;
    std::memset(&o, 0, sizeof(o));
    int rc = 0;
    try {
      InCall in(*lib_, "quadsim_law_compute", t);
      rc = lib_->functions().compute(law_, &s, &ref, &o);
    } catch (...) {
      Fail(t, Thrown("quadsim_law_compute"));
      return out;
    }
    const double* u = o.kind == QUADSIM_LAW_ROTORS ? o.rotors : o.wrench;
    bool finite = true;
    for (int i = 0; i < 4; ++i) finite = finite && std::isfinite(u[i]);
    if (o.kind != QUADSIM_LAW_WRENCH && o.kind != QUADSIM_LAW_ROTORS) {
      Fail(t, "quadsim_law_compute returned output kind " + std::to_string(o.kind) +
                  " (expected QUADSIM_LAW_WRENCH 0 or QUADSIM_LAW_ROTORS 1)");
      return out;
    }
    if (!finite) {
      Fail(t, std::string("quadsim_law_compute returned a non-finite ") +
                  (o.kind == QUADSIM_LAW_ROTORS ? "rotor command" : "wrench"));
      return out;
    }
    out.valid = rc == 0;
    if (o.kind == QUADSIM_LAW_ROTORS) {
      out.rotors = true;
      out.squares = Eigen::Vector4d(o.rotors[0], o.rotors[1], o.rotors[2], o.rotors[3]);
    } else {
      out.thrust = o.wrench[0];
      out.torque = Eigen::Vector3d(o.wrench[1], o.wrench[2], o.wrench[3]);
    }
    // diagnostics: zero unless finite
    const Eigen::Vector3d e(o.euler_desired[0], o.euler_desired[1], o.euler_desired[2]);
    const Eigen::Vector3d sp(o.sliding[0], o.sliding[1], o.sliding[2]);
    const Eigen::Vector3d sa(o.sliding[3], o.sliding[4], o.sliding[5]);
    if (e.allFinite()) out.euler_des = e;
    if (sp.allFinite()) out.sliding = sp;
    if (sa.allFinite()) out.sliding_att = sa;
    return out;
  }

  void CommitStep(double t, const State& x, const Reference& r,
                  const Eigen::Vector4d& omega) override {
    if (faulted_.load(std::memory_order_relaxed)) return;
    const quadsim_law_state s = ToC(t, x, omega);
    const quadsim_law_reference ref = ToC(r);
    try {
      InCall in(*lib_, "quadsim_law_commit", t);
      lib_->functions().commit(law_, &s, &ref);
    } catch (...) {
      Fail(t, Thrown("quadsim_law_commit"));
    }
  }

  bool Fault(std::string* reason) const override {
    if (!faulted_.load()) return false;
    std::lock_guard<std::mutex> lock(mutex_);
    if (reason != nullptr) *reason = fault_;
    return true;
  }

 private:
  static quadsim_law_state ToC(double t, const State& x, const Eigen::Vector4d& omega) {
    quadsim_law_state s;
    s.t = t;
    for (int i = 0; i < 3; ++i) {
      s.position[i] = x.p_W[i];
      s.velocity[i] = x.v_W[i];
      s.euler[i] = x.euler[i];
      s.body_rates[i] = x.w_B[i];
    }
    for (int i = 0; i < 4; ++i) s.rotor_speeds[i] = omega[i];
    return s;
  }
  static quadsim_law_reference ToC(const Reference& r) {
    quadsim_law_reference c;
    for (int i = 0; i < 3; ++i) {
      c.position[i] = r.p[i];
      c.velocity[i] = r.v[i];
      c.acceleration[i] = r.a[i];
    }
    c.yaw = r.psi;
    c.yaw_rate = r.psi_dot;
    c.yaw_acceleration = r.psi_ddot;
    return c;
  }
  void Fail(double t, const std::string& what) const {
    std::lock_guard<std::mutex> lock(mutex_);
    if (faulted_.load()) return;
    fault_ = "control law library '" + lib_->path() + "': " + what + " at t = " + Num(t) + " s";
    faulted_.store(true);
  }

  std::shared_ptr<const LawLibrary> lib_;
  quadsim_law* law_;
  mutable std::mutex mutex_;
  mutable std::atomic<bool> faulted_{false};
  mutable std::string fault_;
};

}  // namespace

LawCallSite* ThisThreadLawCall() {
  static thread_local LawCallSite site;
  return &site;
}

LawCallWatchdog::LawCallWatchdog(double limit, const LawCallSite* site, OnStall on_stall)
    : limit_(limit), site_(site), on_stall_(std::move(on_stall)) {
  if (limit_ > 0 && site_ != nullptr) thread_ = std::thread([this] { Watch(); });
}

LawCallWatchdog::~LawCallWatchdog() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void LawCallWatchdog::Watch() {
  using Clock = std::chrono::steady_clock;
  const auto poll = std::chrono::duration<double>(std::min(std::max(limit_ / 8.0, 1e-3), 1.0));
  std::uint64_t seen = site_->calls.load(std::memory_order_relaxed);
  auto since = Clock::now();  // when the call `seen` was first observed in progress
  std::unique_lock<std::mutex> lock(mutex_);
  while (!cv_.wait_for(lock, poll, [this] { return done_; })) {
    const std::uint64_t calls = site_->calls.load(std::memory_order_relaxed);
    if (calls != seen || site_->library.load(std::memory_order_relaxed) == nullptr) {
      seen = calls;  // another call, or none in progress: the clock starts again
      since = Clock::now();
      continue;
    }
    if (std::chrono::duration<double>(Clock::now() - since).count() >= limit_) {
      on_stall_(site_->function.load(std::memory_order_relaxed),
                site_->t.load(std::memory_order_relaxed));
      return;
    }
  }
}

quadsim_law_vehicle LawVehicle(const Airframe& a) {
  quadsim_law_vehicle v;
  std::memset(&v, 0, sizeof(v));
  v.mass = a.mass;
  v.gravity = a.gravity;
  for (int i = 0; i < 3; ++i) v.inertia[i] = a.inertia[i];
  v.arm_length = a.arm_length;
  v.k_t = a.k_t;
  v.k_d = a.k_d;
  v.j_r = a.j_r;
  v.omega_max = a.omega_max;
  const Eigen::Matrix4d m = a.Mixer();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) v.mixer[4 * i + j] = m(i, j);
  }
  v.thrust_max = a.ThrustMax();
  v.torque_max[0] = a.RollPitchTorqueMax();
  v.torque_max[1] = a.RollPitchTorqueMax();
  v.torque_max[2] = a.YawTorqueMax();
  return v;
}

std::shared_ptr<const LawLibrary> LawLibrary::FromFunctions(const LawFunctions& f,
                                                           const std::string& label,
                                                           std::string* error) {
  const std::string lib = "control law library '" + label + "': ";
  int version = 0;
  const char* name = nullptr;
  size_t count = 0;
  const quadsim_law_param* p = nullptr;
  try {
    version = f.abi_version();
  } catch (...) {
    *error = lib + Thrown("quadsim_law_abi_version");
    return nullptr;
  }
  if (version != QUADSIM_LAW_ABI_VERSION) {
    *error = lib + "quadsim_law_abi_version() returned " + std::to_string(version) +
             ", this quadsim speaks version " + std::to_string(QUADSIM_LAW_ABI_VERSION) +
             " (rebuild the law against this quadsim's quadsim_law.h)";
    return nullptr;
  }
  std::shared_ptr<LawLibrary> out(new LawLibrary());
  out->path_ = label;
  out->f_ = f;
  try {
    name = f.name();
  } catch (...) {
    *error = lib + Thrown("quadsim_law_name");
    return nullptr;
  }
  if (!PlainName(name, true)) {
    *error = lib + "quadsim_law_name() must return 1 to 64 letters, digits, '_' or '-'";
    return nullptr;
  }
  out->name_ = name;
  try {
    p = f.params(&count);
  } catch (...) {
    *error = lib + Thrown("quadsim_law_params");
    return nullptr;
  }
  if (count > 1000 || (count > 0 && p == nullptr)) {
    *error = lib + "quadsim_law_params() returned " + std::to_string(count) +
             " parameters" + (p == nullptr ? " and a null list" : " (at most 1000)");
    return nullptr;
  }
  for (size_t i = 0; i < count; ++i) {
    LawParam q;
    if (!PlainName(p[i].name, false)) {
      *error = lib + "quadsim_law_params(): parameter " + std::to_string(i) +
               " needs a name of 1 to 64 letters, digits or '_'";
      return nullptr;
    }
    q.name = p[i].name;
    q.default_value = p[i].default_value;
    q.lower = p[i].lower;
    q.upper = p[i].upper;
    if (p[i].description != nullptr) q.description = p[i].description;
    if (!std::isfinite(q.lower) || !std::isfinite(q.upper) || !std::isfinite(q.default_value) ||
        !(q.lower <= q.default_value && q.default_value <= q.upper)) {
      *error = lib + "quadsim_law_params(): parameter '" + q.name +
               "' needs finite bounds with lower <= default <= upper, got default " +
               Num(q.default_value) + " in [" + Num(q.lower) + ", " + Num(q.upper) + "]";
      return nullptr;
    }
    if (out->Find(q.name) >= 0) {
      *error = lib + "quadsim_law_params(): parameter '" + q.name + "' is declared twice";
      return nullptr;
    }
    out->params_.push_back(q);
  }
  return out;
}

std::shared_ptr<const LawLibrary> LawLibrary::Load(const std::string& path, std::string* error) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const LawLibrary>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(path);
  if (it != cache.end()) return it->second;
  const std::string lib = "control law library '" + path + "': ";
  // RTLD_LOCAL: two laws may export the same names; RTLD_NOW: a missing dependency fails here.
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* e = dlerror();
    *error = lib + "cannot load: " + (e ? e : "dlopen failed");
    return nullptr;
  }
  LawFunctions f;
  const char* missing = nullptr;
  auto sym = [&](const char* name) -> void* {
    void* s = dlsym(handle, name);
    if (s == nullptr && missing == nullptr) missing = name;
    return s;
  };
  f.abi_version = reinterpret_cast<int (*)(void)>(sym("quadsim_law_abi_version"));
  f.name = reinterpret_cast<const char* (*)(void)>(sym("quadsim_law_name"));
  f.params = reinterpret_cast<const quadsim_law_param* (*)(size_t*)>(sym("quadsim_law_params"));
  f.create = reinterpret_cast<decltype(f.create)>(sym("quadsim_law_create"));
  f.reset = reinterpret_cast<decltype(f.reset)>(sym("quadsim_law_reset"));
  f.commit = reinterpret_cast<decltype(f.commit)>(sym("quadsim_law_commit"));
  f.compute = reinterpret_cast<decltype(f.compute)>(sym("quadsim_law_compute"));
  f.destroy = reinterpret_cast<decltype(f.destroy)>(sym("quadsim_law_destroy"));
  if (missing != nullptr) {
    *error = lib + "missing symbol '" + missing + "' (every function of quadsim_law.h, with C "
             "linkage: extern \"C\" in C++)";
    dlclose(handle);
    return nullptr;
  }
  std::shared_ptr<const LawLibrary> out = FromFunctions(f, path, error);
  if (!out) {
    dlclose(handle);
    return nullptr;
  }
  cache[path] = out;  // never closed: controllers may hold its functions until exit
  return out;
}

int LawLibrary::Find(const std::string& param) const {
  for (std::size_t i = 0; i < params_.size(); ++i) {
    if (params_[i].name == param) return static_cast<int>(i);
  }
  return -1;
}

bool LawLibrary::Resolve(const std::map<std::string, double>& given, std::vector<double>* values,
                         std::string* error) const {
  values->clear();
  for (const LawParam& p : params_) values->push_back(p.default_value);
  for (const auto& [k, v] : given) {
    const int i = Find(k);
    if (i < 0) {
      std::string list;
      for (const LawParam& p : params_) list += (list.empty() ? "" : ", ") + p.name;
      *error = "'" + k + "' is not a parameter of law '" + name_ + "' (" + path_ +
               "); it declares: " + (list.empty() ? "none" : list);
      return false;
    }
    const LawParam& p = params_[i];
    if (!std::isfinite(v) || v < p.lower || v > p.upper) {
      *error = "'" + k + "' = " + Num(v) + " is outside the bounds [" + Num(p.lower) + ", " +
               Num(p.upper) + "] that law '" + name_ + "' declares";
      return false;
    }
    (*values)[i] = v;
  }
  return true;
}

std::unique_ptr<Controller> LawLibrary::MakeController(
    const Airframe& airframe, const std::map<std::string, double>& given,
    std::string* error) const {
  std::vector<double> values;
  if (!Resolve(given, &values, error)) return nullptr;
  std::vector<const char*> names;
  for (const LawParam& p : params_) names.push_back(p.name.c_str());
  const quadsim_law_vehicle vehicle = LawVehicle(airframe);
  char message[512];
  message[0] = '\0';
  quadsim_law* law = nullptr;
  try {
    InCall in(*this, "quadsim_law_create", NAN);
    law = f_.create(&vehicle, names.data(), values.data(), values.size(), message,
                    sizeof(message));
  } catch (...) {
    *error = "control law library '" + path_ + "': " + Thrown("quadsim_law_create");
    return nullptr;
  }
  message[sizeof(message) - 1] = '\0';
  if (law == nullptr) {
    *error = "control law library '" + path_ + "': quadsim_law_create refused: " +
             (message[0] ? std::string(message) : std::string("(no message)"));
    return nullptr;
  }
  return std::make_unique<PluginController>(shared_from_this(), law);
}

}  // namespace quadsim
