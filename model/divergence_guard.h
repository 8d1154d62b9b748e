// SPDX-License-Identifier: BSD-3-Clause
// The check after every step: a non-finite state, a speed over 100 lengths per second or a rate
// over 100 rad/s ends the run with a DivergenceError that names the state; an interrupt
// (Ctrl-C) is polled every 256 steps.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "model/interrupt.h"
#include "model/math.h"
#include "model/trajectory.h"

namespace subsim {
namespace detail {

inline std::string format_state(const std::vector<std::pair<const char*, double>>& kv) {
  std::ostringstream o;
  o.precision(6);
  for (size_t i = 0; i < kv.size(); ++i) o << (i ? ", " : "") << kv[i].first << "=" << kv[i].second;
  return o.str();
}

class DivergenceGuard {
 public:
  DivergenceGuard(double vehicle_length, std::function<bool()> interrupted)
      : speed_limit_(100.0 * std::max(1.0, vehicle_length)), interrupted_(std::move(interrupted)) {}

  // s: u, v, w, p, q, r, x, y, z, φ, θ, ψ (rad).
  void check(double t, const std::array<double, 12>& s) const {
    if (interrupted_ && (++polls_ & 255u) == 0 && interrupted_()) throw Interrupted();
    bool bad = false;
    for (double x : s) bad |= !std::isfinite(x);
    const double speed = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
    const double rate = std::max({std::abs(s[3]), std::abs(s[4]), std::abs(s[5])});
    std::string why;
    if (bad)
      why = "a state became non-finite";
    else if (speed > speed_limit_)
      why = "speed exceeds 100 vehicle lengths per second";
    else if (rate > 100.0)
      why = "an angular rate exceeds 100 rad/s";
    if (why.empty()) return;
    throw DivergenceError(t, "the run diverged at t = " + std::to_string(t) + " s: " + why + " (" +
                                 format_state({{"u", s[0]},
                                               {"v", s[1]},
                                               {"w", s[2]},
                                               {"p", s[3]},
                                               {"q", s[4]},
                                               {"r", s[5]},
                                               {"x", s[6]},
                                               {"y", s[7]},
                                               {"z", s[8]},
                                               {"phi_deg", s[9] * kRadToDeg},
                                               {"theta_deg", s[10] * kRadToDeg},
                                               {"psi_deg", s[11] * kRadToDeg}}) +
                                 ")");
  }

  // The same on a quaternion state.
  template <typename T>
  void check_state(double t, const State<T>& x) const {
    Eigen::Matrix<double, 3, 3> R;
    rotation_from_quaternion(value_of(x[kQ0]), value_of(x[kQ1]), value_of(x[kQ2]), value_of(x[kQ3]), R);
    const auto e = euler_from_rotation(R);
    check(t, {value_of(x[kU]), value_of(x[kV]), value_of(x[kW]), value_of(x[kP]), value_of(x[kQ]), value_of(x[kR]),
              value_of(x[kXe]), value_of(x[kYe]), value_of(x[kZe]), e[0], e[1], e[2]});
  }

 private:
  double speed_limit_;
  std::function<bool()> interrupted_;
  mutable unsigned polls_ = 0;
};

}  // namespace detail
}  // namespace subsim
