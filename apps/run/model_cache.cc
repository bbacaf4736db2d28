#include "apps/run/model_cache.h"

#include <pthread.h>

#include <filesystem>
#include <map>
#include <mutex>
#include <tuple>
#include <utility>

namespace quadsim {
namespace {

namespace fs = std::filesystem;

struct Entry {
  fs::file_time_type mtime;
  std::shared_ptr<const QuadModel> model;
  std::map<std::pair<double, int>, Airframe> airframes;  // (mass or -1, mode) -> airframe
  // (mass or -1, mode) -> the model with both applied, at most kPreparedPerModel
  std::map<std::pair<double, int>, std::shared_ptr<const QuadModel>> prepared;
};

std::mutex g_mutex;
std::map<std::string, Entry> g_cache;

// A study forks a child per flight of a library law (apps/study/isolated_flight.h) while other
// threads may be loading a model: the fork waits until no thread holds the cache, so the
// child, which has only the forking thread, never finds it locked for ever.
[[maybe_unused]] const bool g_fork_safe = [] {
  ::pthread_atfork([] { g_mutex.lock(); }, [] { g_mutex.unlock(); }, [] { g_mutex.unlock(); });
  return true;
}();

// The entry of `path`, loaded or reloaded as needed. Call with g_mutex held.
Entry& Lookup(const std::string& path) {
  std::error_code ec;
  const auto mtime = fs::last_write_time(path, ec);
  auto it = g_cache.find(path);
  if (it != g_cache.end() && !ec && it->second.mtime == mtime) return it->second;
  Entry e;
  e.mtime = mtime;
  e.model = std::shared_ptr<const QuadModel>(QuadModel::Load(path).release());
  return g_cache[path] = std::move(e);
}

}  // namespace

std::shared_ptr<const QuadModel> CachedModel(const std::string& path) {
  std::lock_guard<std::mutex> lock(g_mutex);
  return Lookup(path).model;
}

Airframe CachedAirframe(const std::string& path, std::optional<double> mass_kg,
                        ActuationMode mode) {
  std::lock_guard<std::mutex> lock(g_mutex);
  Entry& e = Lookup(path);
  const auto key = std::make_pair(mass_kg ? *mass_kg : -1.0, static_cast<int>(mode));
  auto it = e.airframes.find(key);
  if (it != e.airframes.end()) return it->second;
  std::unique_ptr<QuadModel> quad = e.model->Clone();
  if (mass_kg) quad->SetMass(*mass_kg);
  quad->SetMode(mode);
  return e.airframes[key] = quad->airframe();
}

}  // namespace quadsim

namespace quadsim {

std::shared_ptr<const QuadModel> CachedPreparedModel(const std::string& path,
                                                     std::optional<double> mass_kg,
                                                     ActuationMode mode) {
  const auto key = std::make_pair(mass_kg ? *mass_kg : -1.0, static_cast<int>(mode));
  std::shared_ptr<const QuadModel> base;
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    Entry& e = Lookup(path);
    auto it = e.prepared.find(key);
    if (it != e.prepared.end()) return it->second;
    base = e.model;
  }
  // Prepared outside the lock: threaded sweeps over masses prepare in parallel.
  std::unique_ptr<QuadModel> quad = base->Clone();
  if (mass_kg) quad->SetMass(*mass_kg);
  quad->SetMode(mode);
  std::shared_ptr<const QuadModel> out(quad.release());
  std::lock_guard<std::mutex> lock(g_mutex);
  Entry& e = Lookup(path);
  if (e.model != base) return out;  // the file changed meanwhile: do not keep it
  if (e.prepared.size() >= kPreparedPerModel) e.prepared.clear();
  e.prepared.emplace(key, out);
  return out;
}

}  // namespace quadsim
