// A control law compiled against the C ABI of controller/abi/quadsim_law.h, loaded from a shared
// library (dlopen) or from functions linked into the program, and adapted to the Controller
// interface so that it flies wherever a built-in law flies (docs/own-law.md).
#ifndef QUADSIM_CONTROLLER_ABI_LAW_LIBRARY_H_
#define QUADSIM_CONTROLLER_ABI_LAW_LIBRARY_H_

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "controller/abi/quadsim_law.h"
#include "controller/control/controller.h"
#include "controller/vehicle/airframe.h"

namespace quadsim {

// The entry points of one law (the symbols of quadsim_law.h).
struct LawFunctions {
  int (*abi_version)(void) = nullptr;
  const char* (*name)(void) = nullptr;
  const quadsim_law_param* (*params)(size_t*) = nullptr;
  quadsim_law* (*create)(const quadsim_law_vehicle*, const char* const*, const double*, size_t,
                         char*, size_t) = nullptr;
  void (*reset)(quadsim_law*) = nullptr;
  void (*commit)(quadsim_law*, const quadsim_law_state*, const quadsim_law_reference*) = nullptr;
  int (*compute)(const quadsim_law*, const quadsim_law_state*, const quadsim_law_reference*,
                 quadsim_law_output*) = nullptr;
  void (*destroy)(quadsim_law*) = nullptr;
};

// A declared parameter (copied out of the library).
struct LawParam {
  std::string name;
  double default_value = 0.0;
  double lower = 0.0;
  double upper = 0.0;
  std::string description;
};

class LawLibrary : public std::enable_shared_from_this<LawLibrary> {
 public:
  // Loads the shared library at `path` (once per process: later calls return the same object;
  // it stays loaded until exit) and checks it: every symbol present, the ABI version, the name
  // and the parameter list. Returns null and sets *error to a message naming the library and
  // the symbol or what is wrong.
  static std::shared_ptr<const LawLibrary> Load(const std::string& path, std::string* error);
  // The same checks on functions linked into the program; `label` stands for the path.
  static std::shared_ptr<const LawLibrary> FromFunctions(const LawFunctions& functions,
                                                         const std::string& label,
                                                         std::string* error);

  const std::string& path() const { return path_; }  // as loaded (or the label)
  const std::string& name() const { return name_; }  // quadsim_law_name()
  const std::vector<LawParam>& params() const { return params_; }
  // Index of a declared parameter, or -1.
  int Find(const std::string& param) const;

  // Every declared parameter's value in declaration order: `given` on top of the defaults.
  // Returns false and sets *error naming the key for an undeclared name, a non-finite value or
  // one outside [lower, upper].
  bool Resolve(const std::map<std::string, double>& given, std::vector<double>* values,
               std::string* error) const;

  // A controller flying this law with those parameters (Resolve first) for the vehicle the
  // controller believes. Returns null and sets *error when quadsim_law_create refuses.
  std::unique_ptr<Controller> MakeController(const Airframe& airframe,
                                             const std::map<std::string, double>& given,
                                             std::string* error) const;

  const LawFunctions& functions() const { return f_; }

 private:
  LawLibrary() = default;
  std::string path_;
  std::string name_;
  std::vector<LawParam> params_;
  LawFunctions f_;
};

// The vehicle description handed to quadsim_law_create.
quadsim_law_vehicle LawVehicle(const Airframe& airframe);

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_ABI_LAW_LIBRARY_H_
