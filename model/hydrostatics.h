// SPDX-License-Identifier: BSD-3-Clause
// Hydrostatics (spec §2.4), a part: weight and buoyancy, with their moments about the origin.
// Built from the vehicle (its weight and centre of gravity); the buoyancy in force comes with
// each evaluation (buoyancy steps change it during a run). Summed by Dynamics<T>::body_rhs.
#pragma once

#include <array>

#include "model/control_inputs.h"
#include "model/vehicle.h"

namespace subsim {

class Hydrostatics {
 public:
  Hydrostatics() = default;
  explicit Hydrostatics(const Vehicle& v) : weight_(v.weight), cg_(v.cg) {}

  // §2.4: the weight and the buoyancy b in force, added to f, with the gravity direction
  // gb = (−sθ, cθ sφ, cθ cφ) in body axes.
  template <typename T>
  void forces(const std::array<T, 3>& gb, const BuoyancyState& b, std::array<T, 6>& f) const {
    const double wmb = weight_ - b.b;
    const double ax = cg_[0] * weight_ - b.moment[0];
    const double ay = cg_[1] * weight_ - b.moment[1];
    const double az = cg_[2] * weight_ - b.moment[2];
    f[0] += wmb * gb[0];
    f[1] += wmb * gb[1];
    f[2] += wmb * gb[2];
    f[3] += ay * gb[2] - az * gb[1];  // (r_G W − Σ r_B B) × gb
    f[4] += az * gb[0] - ax * gb[2];
    f[5] += ax * gb[1] - ay * gb[0];
  }

 private:
  double weight_ = 0;
  std::array<double, 3> cg_{};
};

}  // namespace subsim
