// SPDX-License-Identifier: BSD-3-Clause
#include "model/simulator.h"

#include <cmath>
#include <string>

namespace subsim {

template Trajectory<double> simulate<double>(const Vehicle&, const Maneuver&, const SimSettings&,
                                             const std::vector<double>&);

const std::array<const char*, kColumnCount>& column_names() {
  static const std::array<const char*, kColumnCount> names = {
      "t",       "x",       "y",       "z",       "phi",   "theta", "psi",        "u",      "v",      "w",
      "p",       "q",       "r",       "rpm",     "dr",    "dss",   "dsp",        "db",     "alpha",  "beta",
      "speed",   "thrust",  "drag",    "fxp",     "qprop", "eta",   "eta_factor", "lofrac", "upfrac", "w_minus_b",
      "cross_y", "cross_z", "cross_m", "cross_n", "rhs_z", "rhs_m", "c_r",        "c_s",    "c_r0",   "c_s0",
      "u_ainf",  "dre",     "dsse",    "dspe",    "gv",    "gh",    "quat_norm"};
  return names;
}

const std::array<const char*, kColumnCount>& column_units(Units u) {
  static const std::array<const char*, kColumnCount> fss = {
      "s",      "ft",   "ft",   "ft",   "deg",  "deg", "deg", "ft/s", "ft/s",   "ft/s",   "deg/s", "deg/s",
      "deg/s",  "rpm",  "deg",  "deg",  "deg",  "deg", "deg", "deg",  "ft/s",   "lbf",    "lbf",   "lbf",
      "ft*lbf", "-",    "-",    "-",    "-",    "lbf", "lbf", "lbf",  "ft*lbf", "ft*lbf", "lbf",   "ft*lbf",
      "ft/s",   "ft/s", "ft/s", "ft/s", "ft/s", "deg", "deg", "deg",  "-",      "-",      "-"};
  static const std::array<const char*, kColumnCount> si = {
      "s",     "m",   "m",   "m",   "deg", "deg", "deg", "m/s", "m/s", "m/s", "deg/s", "deg/s",
      "deg/s", "rpm", "deg", "deg", "deg", "deg", "deg", "deg", "m/s", "N",   "N",     "N",
      "N*m",   "-",   "-",   "-",   "-",   "N",   "N",   "N",   "N*m", "N*m", "N",     "N*m",
      "m/s",   "m/s", "m/s", "m/s", "m/s", "deg", "deg", "deg", "-",   "-",   "-"};
  return u == Units::SI ? si : fss;
}

namespace {
std::string g(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}
}  // namespace

void check_run(const Maneuver& m, const SimSettings& s) {
  ErrorList e;
  auto finite_positive = [&](const char* what, double x) {
    if (!(x > 0) || !std::isfinite(x))
      e.add(std::string(what) + ": expected a finite positive number of seconds, got " + g(x));
  };
  const double dt = s.dt.value_or(m.dt), out_dt = s.output_dt.value_or(m.output_dt),
               T = s.duration.value_or(m.duration);
  finite_positive("dt", dt);
  finite_positive("output_dt", out_dt);
  finite_positive("duration", T);
  e.throw_if_any();
  const double rows =
      s.output_times.empty() ? std::ceil(T / out_dt) + 2 : static_cast<double>(s.output_times.size() + 1);
  if (rows > static_cast<double>(s.max_rows))
    e.add("the run asks for " + std::to_string(static_cast<long long>(rows)) + " output rows (duration " + g(T) +
          " s every " + g(out_dt) + " s), above the limit of " + std::to_string(s.max_rows) +
          " (--max-rows raises it; each row holds 47 numbers)");
  const double steps = T / std::min(dt, T);
  if (steps > s.max_steps)
    e.add("the run asks for " + std::to_string(static_cast<long long>(steps)) + " RK4 steps (duration " + g(T) +
          " s at dt " + g(dt) + " s), above the limit of " + std::to_string(static_cast<long long>(s.max_steps)));
  e.throw_if_any();
}

Trajectory<double> simulate(const Vehicle& v, const Maneuver& m, const SimSettings& s) {
  return simulate<double>(v, m, s, v.dimensional);
}

}  // namespace subsim
