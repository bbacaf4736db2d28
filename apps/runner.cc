#include "apps/runner.h"

#include <stdexcept>

namespace quadsim {

int TimeSeries::Index(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<double> TimeSeries::Column(const std::string& name) const {
  std::vector<double> out;
  const int c = Index(name);
  if (c < 0) return out;
  out.reserve(rows());
  for (std::size_t r = 0; r < rows(); ++r) out.push_back(At(r, c));
  return out;
}

void ValidateScenario(const Scenario&) {}

RunResult RunScenario(const Scenario&, const RunOptions&) {
  RunResult r;
  r.status = "error";
  r.error = "RunScenario: not implemented yet";
  return r;
}

}  // namespace quadsim
