// The one column schema of a flight's time series: name, unit and accessor of every column of
// timeseries.csv (docs/contracts.md), in file order. The runner's CSV rows, the studies' traces
// (a subset, by name) and the figures all read it.
#ifndef QUADSIM_CONTROLLER_SIM_COLUMNS_H_
#define QUADSIM_CONTROLLER_SIM_COLUMNS_H_

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "controller/control/flight_loop.h"

namespace quadsim {

// One sample as logged: the flight sample and the disturbance acceleration acting on it.
struct LogRow {
  const FlightSample& sample;
  Eigen::Vector3d disturbance_W;  // m/s^2, world frame (zero without wind)
};

struct Column {
  const char* name;  // CSV header
  const char* unit;  // SI unit ("" for dimensionless, "-" for flags)
  double (*get)(const LogRow& row);
};

// Every column of timeseries.csv, in file order.
const std::vector<Column>& TimeSeriesColumns();
// Their names, in that order.
const std::vector<std::string>& TimeSeriesColumnNames();
// The indices into TimeSeriesColumns() of `names`; throws std::invalid_argument for an unknown
// name.
std::vector<int> ColumnIndices(const std::vector<std::string>& names);
// Appends the values of the columns `indices` (all columns when empty) of `row` to *out.
void AppendColumns(const LogRow& row, const std::vector<int>& indices, std::vector<double>* out);

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_SIM_COLUMNS_H_
