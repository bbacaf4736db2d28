// Output files of a run (docs/contracts.md): timeseries.csv, metrics.json and PNG figures (gnuplot,
// pngcairo). Every file is written to a temporary name in the same folder and renamed when
// complete, so a reader never sees a half-written file.
#ifndef QUADSIM_APPS_OUTPUTS_H_
#define QUADSIM_APPS_OUTPUTS_H_

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/run/runner.h"

namespace quadsim {

// Thrown when an output cannot be written (the message names the file).
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Writes `path` through `path.tmp.<pid>.<n>` and rename. Throws OutputError (the temporary file
// is removed).
void WriteFileAtomic(const std::string& path, const std::function<void(std::ostream&)>& write);

// Creates `dir` (and parents) if needed and checks it is writable. Throws OutputError naming the
// folder. Returns true when the folder was created by this call.
bool PrepareOutputDir(const std::string& dir);

// timeseries.csv: a header row of column names, then one row per sample (SI, radians).
void WriteTimeSeriesCsv(const std::string& path, const TimeSeries& ts);
// metrics.json, pretty-printed.
void WriteJson(const std::string& path, const nlohmann::json& j);

// The PNG figures of a run in `dir` (position, attitude, controls, rotors, path3d, and wind when
// the scenario has wind). `note` (e.g. "diverged at t = 0.084 s") is added to every title.
// Returns the paths written. Throws OutputError when gnuplot fails.
std::vector<std::string> WriteFigures(const std::string& dir, const TimeSeries& ts,
                                      const Scenario& scenario, const std::string& note = "");

}  // namespace quadsim

#endif  // QUADSIM_APPS_OUTPUTS_H_
