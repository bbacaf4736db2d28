#include "controller/sim/columns.h"

#include <algorithm>
#include <stdexcept>

namespace quadsim {

const std::vector<Column>& TimeSeriesColumns() {
  // Rotor speeds w1..w4: in ideal mode the step's effective ones, sqrt of the stage-weighted
  // mean of max(u_i, 0) (controller/sim/flight.h); T, tau, w*_des, u*: the step's effective command.
  // u1..u4: rad^2/s^2 in ideal mode, V in bldc mode. delta_*: the sliding variables (their unit
  // is the loop's velocity unit).
  static const std::vector<Column> kColumns = {
      {"t", "s", [](const LogRow& r) { return r.sample.t; }},
      {"x", "m", [](const LogRow& r) { return r.sample.x.p_W.x(); }},
      {"y", "m", [](const LogRow& r) { return r.sample.x.p_W.y(); }},
      {"z", "m", [](const LogRow& r) { return r.sample.x.p_W.z(); }},
      {"phi", "rad", [](const LogRow& r) { return r.sample.x.euler.x(); }},
      {"theta", "rad", [](const LogRow& r) { return r.sample.x.euler.y(); }},
      {"psi", "rad", [](const LogRow& r) { return r.sample.x.euler.z(); }},
      {"vx", "m/s", [](const LogRow& r) { return r.sample.x.v_W.x(); }},
      {"vy", "m/s", [](const LogRow& r) { return r.sample.x.v_W.y(); }},
      {"vz", "m/s", [](const LogRow& r) { return r.sample.x.v_W.z(); }},
      {"p", "rad/s", [](const LogRow& r) { return r.sample.x.w_B.x(); }},
      {"q", "rad/s", [](const LogRow& r) { return r.sample.x.w_B.y(); }},
      {"r", "rad/s", [](const LogRow& r) { return r.sample.x.w_B.z(); }},
      {"x_des", "m", [](const LogRow& r) { return r.sample.log.ref.p.x(); }},
      {"y_des", "m", [](const LogRow& r) { return r.sample.log.ref.p.y(); }},
      {"z_des", "m", [](const LogRow& r) { return r.sample.log.ref.p.z(); }},
      {"phi_des", "rad", [](const LogRow& r) { return r.sample.log.euler_des.x(); }},
      {"theta_des", "rad", [](const LogRow& r) { return r.sample.log.euler_des.y(); }},
      {"psi_des", "rad", [](const LogRow& r) { return r.sample.log.euler_des.z(); }},
      {"vx_des", "m/s", [](const LogRow& r) { return r.sample.log.ref.v.x(); }},
      {"vy_des", "m/s", [](const LogRow& r) { return r.sample.log.ref.v.y(); }},
      {"vz_des", "m/s", [](const LogRow& r) { return r.sample.log.ref.v.z(); }},
      {"T", "N", [](const LogRow& r) { return r.sample.log.thrust; }},
      {"tau_phi", "N m", [](const LogRow& r) { return r.sample.log.torque.x(); }},
      {"tau_theta", "N m", [](const LogRow& r) { return r.sample.log.torque.y(); }},
      {"tau_psi", "N m", [](const LogRow& r) { return r.sample.log.torque.z(); }},
      {"w1", "rad/s", [](const LogRow& r) { return r.sample.omega[0]; }},
      {"w2", "rad/s", [](const LogRow& r) { return r.sample.omega[1]; }},
      {"w3", "rad/s", [](const LogRow& r) { return r.sample.omega[2]; }},
      {"w4", "rad/s", [](const LogRow& r) { return r.sample.omega[3]; }},
      {"w1_des", "rad/s", [](const LogRow& r) { return r.sample.log.omega_des[0]; }},
      {"w2_des", "rad/s", [](const LogRow& r) { return r.sample.log.omega_des[1]; }},
      {"w3_des", "rad/s", [](const LogRow& r) { return r.sample.log.omega_des[2]; }},
      {"w4_des", "rad/s", [](const LogRow& r) { return r.sample.log.omega_des[3]; }},
      {"u1", "rad^2/s^2 or V", [](const LogRow& r) { return r.sample.log.u[0]; }},
      {"u2", "rad^2/s^2 or V", [](const LogRow& r) { return r.sample.log.u[1]; }},
      {"u3", "rad^2/s^2 or V", [](const LogRow& r) { return r.sample.log.u[2]; }},
      {"u4", "rad^2/s^2 or V", [](const LogRow& r) { return r.sample.log.u[3]; }},
      {"dx", "m/s^2", [](const LogRow& r) { return r.disturbance_W.x(); }},
      {"dy", "m/s^2", [](const LogRow& r) { return r.disturbance_W.y(); }},
      {"dz", "m/s^2", [](const LogRow& r) { return r.disturbance_W.z(); }},
      {"delta_x", "m/s", [](const LogRow& r) { return r.sample.log.sliding.x(); }},
      {"delta_y", "m/s", [](const LogRow& r) { return r.sample.log.sliding.y(); }},
      {"delta_z", "m/s", [](const LogRow& r) { return r.sample.log.sliding.z(); }},
      {"delta_phi", "rad/s", [](const LogRow& r) { return r.sample.log.sliding_att.x(); }},
      {"delta_theta", "rad/s", [](const LogRow& r) { return r.sample.log.sliding_att.y(); }},
      {"delta_psi", "rad/s", [](const LogRow& r) { return r.sample.log.sliding_att.z(); }},
      {"valid", "-", [](const LogRow& r) { return r.sample.log.valid ? 1.0 : 0.0; }},
  };
  return kColumns;
}

const std::vector<std::string>& TimeSeriesColumnNames() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> names;
    for (const Column& c : TimeSeriesColumns()) names.emplace_back(c.name);
    return names;
  }();
  return kNames;
}

const std::vector<ColumnGroup>& OptionalColumnGroups() {
  // measured: the state the controller read (FlightSample::measured), beside the true state of
  // the base columns x .. r, in their order.
  static const std::vector<ColumnGroup> kGroups = {
      {"measured",
       {
           {"x_meas", "m", [](const LogRow& r) { return r.sample.measured.p_W.x(); }},
           {"y_meas", "m", [](const LogRow& r) { return r.sample.measured.p_W.y(); }},
           {"z_meas", "m", [](const LogRow& r) { return r.sample.measured.p_W.z(); }},
           {"phi_meas", "rad", [](const LogRow& r) { return r.sample.measured.euler.x(); }},
           {"theta_meas", "rad", [](const LogRow& r) { return r.sample.measured.euler.y(); }},
           {"psi_meas", "rad", [](const LogRow& r) { return r.sample.measured.euler.z(); }},
           {"vx_meas", "m/s", [](const LogRow& r) { return r.sample.measured.v_W.x(); }},
           {"vy_meas", "m/s", [](const LogRow& r) { return r.sample.measured.v_W.y(); }},
           {"vz_meas", "m/s", [](const LogRow& r) { return r.sample.measured.v_W.z(); }},
           {"p_meas", "rad/s", [](const LogRow& r) { return r.sample.measured.w_B.x(); }},
           {"q_meas", "rad/s", [](const LogRow& r) { return r.sample.measured.w_B.y(); }},
           {"r_meas", "rad/s", [](const LogRow& r) { return r.sample.measured.w_B.z(); }},
       }},
      // estimate: the error of the estimate the law read (the "measured" group) against the true
      // state, and what the estimator reports of it: 1 sigma of that error and the NEES
      // (StateSensor::Report)
      {"estimate",
       {
           {"err_x", "m", [](const LogRow& r) { return r.sample.measured.p_W.x() - r.sample.x.p_W.x(); }},
           {"err_y", "m", [](const LogRow& r) { return r.sample.measured.p_W.y() - r.sample.x.p_W.y(); }},
           {"err_z", "m", [](const LogRow& r) { return r.sample.measured.p_W.z() - r.sample.x.p_W.z(); }},
           {"err_vx", "m/s", [](const LogRow& r) { return r.sample.measured.v_W.x() - r.sample.x.v_W.x(); }},
           {"err_vy", "m/s", [](const LogRow& r) { return r.sample.measured.v_W.y() - r.sample.x.v_W.y(); }},
           {"err_vz", "m/s", [](const LogRow& r) { return r.sample.measured.v_W.z() - r.sample.x.v_W.z(); }},
           {"sigma_x", "m", [](const LogRow& r) { return r.sample.estimate.sigma[0]; }},
           {"sigma_y", "m", [](const LogRow& r) { return r.sample.estimate.sigma[1]; }},
           {"sigma_z", "m", [](const LogRow& r) { return r.sample.estimate.sigma[2]; }},
           {"sigma_vx", "m/s", [](const LogRow& r) { return r.sample.estimate.sigma[3]; }},
           {"sigma_vy", "m/s", [](const LogRow& r) { return r.sample.estimate.sigma[4]; }},
           {"sigma_vz", "m/s", [](const LogRow& r) { return r.sample.estimate.sigma[5]; }},
           {"sigma_att_x", "rad", [](const LogRow& r) { return r.sample.estimate.sigma[6]; }},
           {"sigma_att_y", "rad", [](const LogRow& r) { return r.sample.estimate.sigma[7]; }},
           {"sigma_att_z", "rad", [](const LogRow& r) { return r.sample.estimate.sigma[8]; }},
           {"nees", "1", [](const LogRow& r) { return r.sample.estimate.nees; }},
       }},
      // battery: the supply at the step's start (controller/vehicle/battery.h)
      {"battery",
       {
           {"soc", "1", [](const LogRow& r) { return r.battery.soc; }},  // fraction of capacity
           {"battery_v", "V", [](const LogRow& r) { return r.battery.voltage; }},
           {"battery_i", "A", [](const LogRow& r) { return r.battery.current; }},
       }},
  };
  return kGroups;
}

std::vector<Column> TimeSeriesColumns(const std::vector<std::string>& groups) {
  const std::vector<ColumnGroup>& all = OptionalColumnGroups();
  for (std::size_t i = 0; i < groups.size(); ++i) {
    bool known = false;
    for (const ColumnGroup& g : all) known = known || groups[i] == g.name;
    if (!known) throw std::invalid_argument("no time-series column group '" + groups[i] + "'");
    for (std::size_t j = 0; j < i; ++j) {
      if (groups[j] == groups[i]) {
        throw std::invalid_argument("time-series column group '" + groups[i] + "' twice");
      }
    }
  }
  std::vector<Column> out = TimeSeriesColumns();
  for (const ColumnGroup& g : all) {
    if (std::find(groups.begin(), groups.end(), g.name) != groups.end()) {
      out.insert(out.end(), g.columns.begin(), g.columns.end());
    }
  }
  return out;
}

std::vector<std::string> TimeSeriesColumnNames(const std::vector<std::string>& groups) {
  std::vector<std::string> names;
  for (const Column& c : TimeSeriesColumns(groups)) names.emplace_back(c.name);
  return names;
}

std::vector<int> ColumnIndices(const std::vector<std::string>& names) {
  const std::vector<std::string>& all = TimeSeriesColumnNames();
  std::vector<int> out;
  for (const std::string& n : names) {
    int found = -1;
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (all[i] == n) found = static_cast<int>(i);
    }
    if (found < 0) throw std::invalid_argument("no time-series column '" + n + "'");
    out.push_back(found);
  }
  return out;
}

void AppendColumns(const LogRow& row, const std::vector<int>& indices, std::vector<double>* out) {
  const std::vector<Column>& cols = TimeSeriesColumns();
  if (indices.empty()) {
    for (const Column& c : cols) out->push_back(c.get(row));
  } else {
    for (int i : indices) out->push_back(cols[i].get(row));
  }
}

void AppendRow(const LogRow& row, const std::vector<Column>& columns, std::vector<double>* out) {
  for (const Column& c : columns) out->push_back(c.get(row));
}

}  // namespace quadsim
