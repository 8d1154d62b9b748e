// SPDX-License-Identifier: BSD-3-Clause
// What the simulator holds fixed over one step: the pieces of the schedules in force, the
// buoyancy, the actuators' phases and the power limit's branch; and the root finder that both
// located events (the zig-zag flip, the power-limit switch) use on a step's length.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "model/dynamics.h"
#include "model/maneuver.h"
#include "model/vehicle.h"

namespace subsim {
namespace detail {

// The pieces of every schedule in force over one step, and the buoyancy then.
struct StepInputs {
  int dr = -1, dss = -1, dsp = -1, db = -1, cmd = -1;
  int power_branch = -1;  // the power limit held off (0) or on (1) over the step; −1 by P's sign
  BuoyancyState buoyancy;
  std::array<int, 5> actuator_phase{};  // per actuated channel, the phase of its segment
};

inline StepInputs step_inputs(const Vehicle& v, const Maneuver& m, double t) {
  StepInputs s;
  s.dr = m.rudder.piece(t);
  s.dss = m.stern_starboard.piece(t);
  s.dsp = m.stern_port.piece(t);
  s.db = m.bow.piece(t);
  s.cmd = m.command.piece(t);
  s.buoyancy.b = v.buoyancy;
  for (int i = 0; i < 3; ++i) s.buoyancy.moment[i] = v.cb[i] * v.buoyancy;
  for (const auto& b : m.buoyancy_steps) {
    if (b.t <= t) {
      s.buoyancy.b += b.delta;
      for (int i = 0; i < 3; ++i) s.buoyancy.moment[i] += b.at[i] * b.delta;
    }
  }
  return s;
}

// Where g rises through 0 in (0, h], g(0) = fa < 0 ≤ g(h) = fb: Illinois-modified regula falsi on
// the step length. Stops at |g| < tol_g (the point found) or on a bracket narrower than
// 1e-12·max(1, t) s (its right end, where g ≥ 0), or after max_it iterations.
template <typename G>
double illinois_root(const G& g, double fa, double h, double fb, double t, int max_it, double tol_g) {
  double a = 0.0, b = h, root = h;
  int side = 0;
  for (int it = 0; it < max_it && b - a > 1e-12 * std::max(1.0, t); ++it) {
    const double c = b - fb * (b - a) / (fb - fa);
    const double fc = g(c);
    root = b;
    if (std::abs(fc) < tol_g) {
      root = c;
      break;
    }
    if (fc >= 0.0) {
      b = c, fb = fc, root = b;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = c, fa = fc;
      if (side == +1) fb *= 0.5;
      side = +1;
    }
  }
  return root;
}

}  // namespace detail
}  // namespace subsim
