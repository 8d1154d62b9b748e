// SPDX-License-Identifier: BSD-3-Clause
// The inputs of one right-hand-side evaluation besides the state: the controls (deflections, the
// motor command, the power limit's branch) and the buoyancy in force.
#pragma once

#include <array>

namespace subsim {

template <typename T>
struct ControlInputs {
  T dr{0.0}, dss{0.0}, dsp{0.0}, db{0.0};  // rad
  T command{0.0};                          // per MotorCommand
  // The passive mode's power limit (Dynamics::limit_power): −1 applies it where the hull's power
  // P > 0; 0 and 1 hold it off or on whatever the sign of P, for an integrator that locates the
  // switches itself (the limited force is then smooth over a step). If set, P (its value part)
  // is written to *hull_power.
  int power_branch = -1;
  double* hull_power = nullptr;
};

// Buoyancy in force at a time: B and the buoyancy moment arm sum Σ r_i B_i (piecewise constant).
struct BuoyancyState {
  double b = 0;
  std::array<double, 3> moment{};  // Σ r_i B_i
};

}  // namespace subsim
