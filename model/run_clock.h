// SPDX-License-Identifier: BSD-3-Clause
// When a run stops: the integration grid n·dt, the output times, the schedules' breakpoints and
// the end; and when a stop is an output row.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "model/maneuver.h"
#include "model/trajectory.h"

namespace subsim {
namespace detail {

class RunClock {
 public:
  RunClock(const Maneuver& m, const SimSettings& s)
      : dt_(s.dt.value_or(m.dt)),
        out_dt_(s.output_dt.value_or(m.output_dt)),
        duration_(s.duration.value_or(m.duration)),
        out_times_(s.output_times) {}

  double dt() const { return dt_; }
  double output_dt() const { return out_dt_; }
  double duration() const { return duration_; }
  // The schedules' breakpoints; the actuated channels add their tables' times.
  std::vector<double>& breakpoints() { return breaks_; }
  const std::vector<double>& breakpoints() const { return breaks_; }

  size_t expected_rows() const {
    if (!out_times_.empty()) return out_times_.size() + 1;
    return static_cast<size_t>(std::ceil(duration_ / out_dt_ - 1e-9)) + 2;
  }

  // Whether the run goes on from t.
  bool before_end(double t) const { return t < duration_ - 1e-9 * dt_; }

  // Next stop after t: the next grid point n·dt, breakpoint, output time, the next stop the
  // actuators and the autopilot need (dynamic, ∞ if none) or the end.
  double next_stop(double t, double dynamic) const {
    const double eps = 1e-9 * dt_;
    double nxt = (std::floor(t / dt_ + 1e-9) + 1.0) * dt_;
    double nout = (std::floor(t / out_dt_ + 1e-9) + 1.0) * out_dt_;
    if (!out_times_.empty()) {
      auto o = std::upper_bound(out_times_.begin(), out_times_.end(), t + eps);
      nout = o == out_times_.end() ? duration_ : *o;
    }
    nxt = std::min(nxt, nout);
    auto it = std::upper_bound(breaks_.begin(), breaks_.end(), t + eps);
    if (it != breaks_.end()) nxt = std::min(nxt, *it);
    nxt = std::min(nxt, dynamic);
    return std::min(nxt, duration_);
  }

  bool is_output_time(double t) const {
    if (!out_times_.empty()) {
      auto o = std::lower_bound(out_times_.begin(), out_times_.end(), t - 1e-9 * std::max(1.0, t));
      return o != out_times_.end() && std::abs(*o - t) <= 1e-9 * std::max(1.0, t);
    }
    const double k = std::round(t / out_dt_);
    return std::abs(t - k * out_dt_) <= 1e-9 * std::max(1.0, t) || std::abs(t - duration_) < 1e-12;
  }

 private:
  double dt_, out_dt_, duration_;
  std::vector<double> out_times_;
  std::vector<double> breaks_;
};

}  // namespace detail
}  // namespace subsim
