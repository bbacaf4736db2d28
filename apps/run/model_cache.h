// One cache of loaded models for every flight in the process (quadsim run, the studies' flights
// on both plants), with one lock: mj_loadXML is not documented as thread-safe, so every load
// runs under it. A file is loaded again when its modification time changes.
#ifndef QUADSIM_APPS_RUN_MODEL_CACHE_H_
#define QUADSIM_APPS_RUN_MODEL_CACHE_H_

#include <memory>
#include <optional>
#include <string>

#include "controller/vehicle/airframe.h"
#include "plugin/quad_model.h"

namespace quadsim {

// The model of the MJCF at `path`, shared read-only (Clone it to change it). Throws ModelError.
std::shared_ptr<const QuadModel> CachedModel(const std::string& path);

// The airframe of that model with the body mass overridden (when set) and the actuation mode
// switched, memoised: SetMass recomputes MuJoCo's constants, far slower than one analytic flight.
// Throws ModelError.
Airframe CachedAirframe(const std::string& path, std::optional<double> mass_kg,
                        ActuationMode mode);

// The model of `path` with the mass override (when set) and the actuation mode applied, shared
// read-only (Clone it to fly it): a clone of it is the model Clone + SetMass + SetMode would give,
// byte for byte, without rebuilding MuJoCo's data three times per flight (each SetMass/SetMode
// makes a 10 MB mjData). At most kPreparedPerModel combinations are kept per file (a mass sweep
// flies each mass once). Throws ModelError (not cached).
constexpr std::size_t kPreparedPerModel = 8;
std::shared_ptr<const QuadModel> CachedPreparedModel(const std::string& path,
                                                     std::optional<double> mass_kg,
                                                     ActuationMode mode);

}  // namespace quadsim

#endif  // QUADSIM_APPS_RUN_MODEL_CACHE_H_
