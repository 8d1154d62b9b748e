// SPDX-License-Identifier: BSD-3-Clause
// The power limit's switch as an event part (passive mode): the limited force has a kink where
// the hull's power P crosses 0, and RK4 keeps its order only on a smooth right-hand side, so each
// step holds one branch (on while P > 0) and the runner stops where P crosses 0 against it.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "model/step_inputs.h"

namespace subsim {
namespace detail {

class PowerLimitEvent {
 public:
  // Whether P has left the side of 0 that the step's branch assumed: by the step's end
  // (Once), or only in between (Unresolved: a stage on the wrong side, the end back on the
  // right one).
  enum class Crossing { None, Once, Unresolved };

  // On when the run is passive with the power limit; the branch from P at the start.
  template <typename PowerAtStart>
  void start(bool enabled, const PowerAtStart& p0) {
    on_ = enabled;
    if (on_) branch_on_ = p0() > 0.0;
  }
  bool on() const { return on_; }
  // The branch a step holds: 1 on, 0 off.
  int branch() const { return branch_on_ ? 1 : 0; }
  void set_branch(bool on) { branch_on_ = on; }
  void switch_branch() { branch_on_ = !branch_on_; }

  // Where each right-hand side writes P (Dynamics::limit_power), and its value last written.
  double* sink() const { return &power_; }
  double last() const { return power_; }
  // After stage i of an RK4 step.
  void note_stage(int i) const { stage_[i] = power_; }

  // The crossing over a step, from its stages' P (free with the step): P at the step's end
  // (p_end()) is evaluated only when a stage is on the wrong side or P ends within one step's
  // change of 0.
  template <typename PowerAtEnd>
  Crossing crossing(const PowerAtEnd& p_end) const {
    const double s = branch_on_ ? 1.0 : -1.0;
    bool wrong = false;
    for (double v : stage_) wrong |= s * v < 0.0;
    if (!wrong && !(s * stage_[3] < std::abs(stage_[3] - stage_[0]))) return Crossing::None;
    if (s * p_end() < 0.0) return Crossing::Once;
    return wrong ? Crossing::Unresolved : Crossing::None;
  }

  // Where in (0, h] P crosses 0 against the branch: Illinois regula falsi on the step length
  // (as for the zig-zag), to a bracket of 1e-12 s; the right end, where the new branch holds.
  // p_start(): P at the step's start; p_after(c): P after a step of length c from it.
  template <typename PowerAtStart, typename PowerAfter>
  double locate(double t, double h, const PowerAtStart& p_start, const PowerAfter& p_after) const {
    const double s = branch_on_ ? -1.0 : 1.0;  // g = s·P rises through 0
    const double fa = s * p_start(), fb = s * p_after(h);
    if (!(fa < 0.0)) return std::min(h, 1e-12 * std::max(1.0, t));  // already across at the start
    return illinois_root([&](double c) { return s * p_after(c); }, fa, h, fb, t, 80, 0.0);
  }

 private:
  bool on_ = false, branch_on_ = false;
  mutable double power_ = 0;
  mutable std::array<double, 4> stage_{};
};

}  // namespace detail
}  // namespace subsim
