#include "apps/run/model_cache.h"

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
};

std::mutex g_mutex;
std::map<std::string, Entry> g_cache;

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
