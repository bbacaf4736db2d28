// The one column schema of a flight's time series: name, unit and accessor of every column of
// timeseries.csv (docs/contracts.md), in file order. The runner's CSV rows, the studies' traces
// (a subset, by name) and the figures all read it.
//
// The base columns are always there. Optional column groups (the measured state when a sensor is
// on, ...) come after them, each only when the run turns it on, in the order of
// OptionalColumnGroups(); a run without any has exactly the base columns.
#ifndef QUADSIM_CONTROLLER_SIM_COLUMNS_H_
#define QUADSIM_CONTROLLER_SIM_COLUMNS_H_

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "controller/control/flight_loop.h"
#include "controller/vehicle/battery.h"

namespace quadsim {

// One sample as logged: the flight sample, the disturbance acceleration acting on it and the
// battery's supply (the "battery" group; default when the run has none).
struct LogRow {
  const FlightSample& sample;
  Eigen::Vector3d disturbance_W;  // m/s^2, world frame (zero without wind)
  SupplyPoint battery{};          // SoC, terminal voltage [V], pack current [A]
};

struct Column {
  const char* name;  // CSV header
  const char* unit;  // SI unit ("" for dimensionless, "-" for flags)
  double (*get)(const LogRow& row);
};

// A named set of columns a run adds when a feature is on.
struct ColumnGroup {
  // "measured": the state the controller read (a sensor is on); "estimate": an estimator's
  // sigmas and NEES (raw sensors and an estimator are on); "battery": the supply (a battery is
  // on)
  const char* name;
  std::vector<Column> columns;
};

// Every base column of timeseries.csv, in file order.
const std::vector<Column>& TimeSeriesColumns();
// Their names, in that order.
const std::vector<std::string>& TimeSeriesColumnNames();
// Every optional group, in the order their columns follow the base ones.
const std::vector<ColumnGroup>& OptionalColumnGroups();
// The columns of a run with the groups `groups` on (names of OptionalColumnGroups(), any order,
// each at most once): the base columns, then each group's in OptionalColumnGroups() order.
// Throws std::invalid_argument for an unknown or repeated group.
std::vector<Column> TimeSeriesColumns(const std::vector<std::string>& groups);
std::vector<std::string> TimeSeriesColumnNames(const std::vector<std::string>& groups);
// The indices into TimeSeriesColumns() of `names`; throws std::invalid_argument for an unknown
// name.
std::vector<int> ColumnIndices(const std::vector<std::string>& names);
// Appends the values of the columns `indices` (all base columns when empty) of `row` to *out.
void AppendColumns(const LogRow& row, const std::vector<int>& indices, std::vector<double>* out);
// Appends the values of `columns` (e.g. TimeSeriesColumns(groups)) of `row` to *out.
void AppendRow(const LogRow& row, const std::vector<Column>& columns, std::vector<double>* out);

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_SIM_COLUMNS_H_
