// SPDX-License-Identifier: BSD-3-Clause
// Hydrostatics (spec §2.4): weight and buoyancy, with their moments about the origin.
//
// Part of the force model: definitions of Dynamics<T> members, included by model/dynamics_impl.h
// (which assembles the parts in Dynamics<T>::body_rhs). Templated on the scalar, so that double,
// ceres::Jet and the CVODES right-hand side run the same code.
#pragma once

namespace subsim {

// §2.4: hydrostatics, with the gravity direction gb = (−sθ, cθ sφ, cθ cφ) in body axes.
template <typename T>
void Dynamics<T>::hydrostatics(const std::array<T, 3>& gb, const BuoyancyState& b, std::array<T, 6>& f) const {
  const Vehicle& v = *veh_;
  const double wmb = v.weight - b.b;
  const double ax = v.cg[0] * v.weight - b.moment[0];
  const double ay = v.cg[1] * v.weight - b.moment[1];
  const double az = v.cg[2] * v.weight - b.moment[2];
  f[0] += wmb * gb[0];
  f[1] += wmb * gb[1];
  f[2] += wmb * gb[2];
  f[3] += ay * gb[2] - az * gb[1];  // (r_G W − Σ r_B B) × gb
  f[4] += az * gb[0] - ax * gb[2];
  f[5] += ax * gb[1] - ay * gb[0];
}

}  // namespace subsim
