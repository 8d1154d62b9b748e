#include "model/simulator.h"

#include <cstdio>
#include <string>

#include "model/atomic_file.h"

namespace subsim {

template Trajectory<double> simulate<double>(const Vehicle&, const Maneuver&, const SimSettings&,
                                             const std::vector<double>&);

const std::array<const char*, kColumnCount>& column_names() {
  static const std::array<const char*, kColumnCount> names = {
      "t",      "x",          "y",      "z",       "phi",    "theta",   "psi",    "u",
      "v",      "w",          "p",      "q",       "r",      "rpm",     "dr",     "dss",
      "dsp",    "db",         "alpha",  "beta",    "speed",  "thrust",  "drag",   "fxp",
      "qprop",  "eta",        "eta_factor", "lofrac", "upfrac", "w_minus_b", "cross_y",
      "cross_z", "cross_m",   "cross_n", "rhs_z",  "rhs_m",  "c_r", "c_s", "c_r0", "c_s0",
      "u_ainf", "dre", "dsse", "dspe", "gv", "gh", "quat_norm"};
  return names;
}

const std::array<const char*, kColumnCount>& column_units(Units u) {
  static const std::array<const char*, kColumnCount> fss = {
      "s",  "ft",    "ft",    "ft",    "deg",   "deg",   "deg",  "ft/s", "ft/s", "ft/s",
      "deg/s", "deg/s", "deg/s", "rpm", "deg", "deg", "deg", "deg", "deg", "deg",
      "ft/s", "lbf", "lbf", "lbf", "ft*lbf", "-", "-", "-", "-", "lbf", "lbf", "lbf",
      "ft*lbf", "ft*lbf", "lbf", "ft*lbf", "ft/s", "ft/s", "ft/s", "ft/s", "ft/s", "deg", "deg",
      "deg", "-", "-", "-"};
  static const std::array<const char*, kColumnCount> si = {
      "s",  "m",     "m",     "m",     "deg",   "deg",   "deg",  "m/s",  "m/s",  "m/s",
      "deg/s", "deg/s", "deg/s", "rpm", "deg", "deg", "deg", "deg", "deg", "deg",
      "m/s", "N", "N", "N", "N*m", "-", "-", "-", "-", "N", "N", "N",
      "N*m", "N*m", "N", "N*m", "m/s", "m/s", "m/s", "m/s", "m/s", "deg", "deg", "deg", "-", "-",
      "-"};
  return u == Units::SI ? si : fss;
}

Trajectory<double> simulate(const Vehicle& v, const Maneuver& m, const SimSettings& s) {
  return simulate<double>(v, m, s, v.dimensional);
}

std::string csv_text(const Trajectory<double>& tr) {
  std::string out;
  const auto& names = column_names();
  for (int i = 0; i < kColumnCount; ++i) out += std::string(i ? "," : "") + names[i];
  out += "\n";
  char buf[64];
  for (const auto& row : tr.rows) {
    for (int i = 0; i < kColumnCount; ++i) {
      std::snprintf(buf, sizeof buf, i == 0 ? "%.6f" : "%.9g", row[i]);
      if (i) out += ",";
      out += buf;
    }
    out += "\n";
  }
  return out;
}

void write_csv(const std::string& path, const Trajectory<double>& tr) {
  write_file_atomic(path, csv_text(tr));
}

}  // namespace subsim
