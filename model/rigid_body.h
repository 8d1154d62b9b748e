// SPDX-License-Identifier: BSD-3-Clause
// Rigid body and mass matrix (spec §2.2, §2.3): the 6×6 matrix A of the left-hand side (rigid
// body plus added mass) and the rigid-body velocity terms moved to the right-hand side.
//
// Part of the force model: definitions of Dynamics<T> members, included by model/dynamics_impl.h
// (which assembles the parts in Dynamics<T>::body_rhs). Templated on the scalar, so that double,
// ceres::Jet and the CVODES right-hand side run the same code.
#pragma once

#include "model/energy.h"

namespace subsim {

// Mass matrix A of spec §2.2 and its inverse, once per run.
template <typename T>
void Dynamics<T>::init_mass_matrix() {
  const Vehicle& v = *veh_;
  auto C = [&](const char* n) { return coef_[term_id_or_die(n)]; };
  const double m = mass_, xg = v.cg[0], yg = v.cg[1], zg = v.cg[2];
  // Mass matrix A of spec §2.2 (rigid body plus added mass; not symmetric in general).
  a_.setZero();
  a_(0, 0) = T(m) - C("XUDOT");
  a_(0, 4) = T(m * zg);
  a_(0, 5) = T(-m * yg);
  a_(1, 1) = T(m) - C("YVDOT");
  a_(1, 3) = T(-m * zg) - C("YPDOT");
  a_(1, 5) = T(m * xg) - C("YRDOT");
  a_(2, 2) = T(m) - C("ZWDOT");
  a_(2, 3) = T(m * yg);
  a_(2, 4) = T(-m * xg) - C("ZQDOT");
  a_(3, 1) = T(-m * zg) - C("KVDOT");
  a_(3, 2) = T(m * yg);
  a_(3, 3) = T(v.ixx) - C("KPDOT");
  a_(3, 4) = T(-v.ixy);
  a_(3, 5) = T(-v.ixz) - C("KRDOT");
  a_(4, 0) = T(m * zg);
  a_(4, 2) = T(-m * xg) - C("MWDOT");
  a_(4, 3) = T(-v.ixy);
  a_(4, 4) = T(v.iyy) - C("MQDOT");
  a_(4, 5) = T(-v.iyz);
  a_(5, 0) = T(-m * yg);
  a_(5, 1) = T(m * xg) - C("NVDOT");
  a_(5, 3) = T(-v.ixz) - C("NPDOT");
  a_(5, 4) = T(-v.iyz);
  a_(5, 5) = T(v.izz) - C("NRDOT");
  // Passive mode: the symmetric part of the added mass (potential flow's is symmetric; a
  // measured pair such as Z_q̇, M_ẇ is replaced by its mean). M_RB is symmetric, so this is
  // the symmetric part of A.
  if (opt_.passive) {
    for (int i = 0; i < 6; ++i)
      for (int j = i + 1; j < 6; ++j) a_(i, j) = a_(j, i) = 0.5 * (a_(i, j) + a_(j, i));
    const Eigen::Matrix<double, 6, 6> rb = rigid_body_mass_matrix(v);
    ma_ = a_;
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) ma_(i, j) -= rb(i, j);
  }
  ainv_ = a_.inverse();  // once per run (AINV)
  ainv_const_ = true;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      ainvd_(i, j) = value_of(ainv_(i, j));
      ainv_const_ = ainv_const_ && !detail::has_derivative(ainv_(i, j));
    }
}

// Kirchhoff (added-mass) forces of an ideal fluid, from the symmetric added mass M_A:
// with (p₁, p₂) = M_A ν, F = p₁ × ω, M = p₁ × v + p₂ × ω. They do no work: νᵀ K(ν) = 0.
template <typename T>
std::array<T, 6> Dynamics<T>::kirchhoff(const std::array<T, 6>& nu) const {
  std::array<T, 6> p;
  for (int i = 0; i < 6; ++i) {
    T s = ma_(i, 0) * nu[0];
    for (int j = 1; j < 6; ++j) s += ma_(i, j) * nu[j];
    p[i] = s;
  }
  const T &u = nu[0], &v = nu[1], &w = nu[2], &wp = nu[3], &wq = nu[4], &wr = nu[5];
  return {p[1] * wr - p[2] * wq,
          p[2] * wp - p[0] * wr,
          p[0] * wq - p[1] * wp,
          p[1] * w - p[2] * v + p[4] * wr - p[5] * wq,
          p[2] * u - p[0] * w + p[5] * wp - p[3] * wr,
          p[0] * v - p[1] * u + p[3] * wq - p[4] * wp};
}

// §2.3: rigid-body terms moved to the right-hand side. The full set keeps y_G and the products
// of inertia; the listing subset (full_rigid_body = false) drops them and −(I_z−I_y)qr in K.
template <typename T>
void Dynamics<T>::rigid_body(const Products<T>& P, std::array<T, 6>& f) const {
  const Vehicle& vh = *veh_;
  const double m = mass_, xg = vh.cg[0], zg = vh.cg[2];
  const double ix = vh.ixx, iy = vh.iyy, iz = vh.izz;
  const T ur_wp = P.ur - P.wp, wq_vr = P.wq - P.vr, vp_uq = P.vp - P.uq;
  f[0] = -m * (wq_vr - xg * (P.qq + P.rr) + zg * P.pr);
  f[1] = -m * (ur_wp + xg * P.pq + zg * P.qr);
  f[2] = -m * (vp_uq + xg * P.pr - zg * (P.pp + P.qq));
  f[3] = (m * zg) * ur_wp;
  f[4] = (iz - ix) * P.pr + m * (-zg * wq_vr + xg * vp_uq);
  f[5] = (ix - iy) * P.pq - (m * xg) * ur_wp;
  if (!opt_.full_rigid_body) return;
  const double yg = vh.cg[1], ixy = vh.ixy, iyz = vh.iyz, izx = vh.ixz;
  f[0] += (-m * yg) * P.pq;
  f[1] += (m * yg) * (P.rr + P.pp);
  f[2] += (-m * yg) * P.qr;
  f[3] += -(iz - iy) * P.qr - ((P.rr - P.qq) * iyz - P.pq * izx + P.pr * ixy) - (m * yg) * vp_uq;
  f[4] += -((P.pp - P.rr) * izx - P.qr * ixy + P.pq * iyz);
  f[5] += -((P.qq - P.pp) * ixy - P.pr * iyz + P.qr * izx) + (m * yg) * wq_vr;
}

}  // namespace subsim
