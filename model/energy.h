// SPDX-License-Identifier: BSD-3-Clause
// Mechanical energy of the vehicle and the fluid it carries (docs/model.md, "Passivity"):
//   E = ½ νᵀ M ν + U,
// with M the rigid-body mass matrix plus the symmetric part of the added mass, and U the
// potential of weight and buoyancy, U = −(W − B) z − gb·(W r_G − Σ r_i B_i), z down and
// gb = Rᵀ e_z the gravity direction in body axes. With the propulsor stopped, the controls at
// zero, no star (constant) terms and no sail vortex, the consistent mode dissipates: E never
// increases along a trajectory beyond the integrator's error.
#pragma once

#include <Eigen/Dense>
#include <array>

#include "model/vehicle.h"

namespace subsim {

struct BuoyancyState;

// M_RB + ½(M_A + M_Aᵀ) from the vehicle's mass, inertia, CG and dimensional added masses.
Eigen::Matrix<double, 6, 6> energy_mass_matrix(const Vehicle& v);
// The rigid-body part M_RB alone (symmetric).
Eigen::Matrix<double, 6, 6> rigid_body_mass_matrix(const Vehicle& v);
// The added-mass matrix M_A = −[X_u̇ ...] as the vehicle gives it (not symmetric in general).
Eigen::Matrix<double, 6, 6> added_mass_matrix(const Vehicle& v);

// E for the body velocities nu = (u, v, w, p, q, r), depth z and Euler angles (φ, θ) with
// buoyancy `b` (B and Σ r_i B_i).
double mechanical_energy(const Vehicle& v, const std::array<double, 6>& nu, double z, double phi, double theta,
                         double buoyancy, const std::array<double, 3>& moment);

}  // namespace subsim
