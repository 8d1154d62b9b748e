// SPDX-License-Identifier: BSD-3-Clause
// The rigid body and its mass matrix (spec §2.2, §2.3), a part that owns its data: the 6×6 matrix
// A of the left-hand side (rigid body plus added mass) and its inverse, built once per run from
// the vehicle and the coefficients (added masses may be free, as Jets); the rigid-body velocity
// terms moved to the right-hand side; the accelerations A⁻¹·RHS; and, in the passive mode, the
// symmetric added mass M_A and its Kirchhoff forces. Summed by Dynamics<T>::body_rhs.
#pragma once

#include <Eigen/Dense>
#include <array>
#include <vector>

#include "model/energy.h"
#include "model/math.h"
#include "model/products.h"
#include "model/terms.h"
#include "model/vehicle.h"

namespace subsim {

template <typename T>
class RigidBody {
 public:
  RigidBody() = default;
  RigidBody(const Vehicle& v, const ModelOptions& opt, const std::vector<T>& coef);

  // §2.3: rigid-body terms moved to the right-hand side, into f. The full set keeps y_G and the
  // products of inertia; the listing subset (full_rigid_body = false) drops them and
  // −(I_z−I_y)qr in K.
  void forces(const Products<T>& P, std::array<T, 6>& f) const;
  // Kirchhoff (added-mass) forces of an ideal fluid, from the symmetric added mass M_A (passive
  // mode): with (p₁, p₂) = M_A ν, F = p₁ × ω, M = p₁ × v + p₂ × ω. They do no work: νᵀ K(ν) = 0.
  std::array<T, 6> kirchhoff(const std::array<T, 6>& nu) const;
  // acc = A⁻¹ rhs.
  void accelerations(const std::array<T, 6>& rhs, std::array<T, 6>& acc) const;
  // The mass matrix A (in the passive mode its symmetric part).
  const Eigen::Matrix<T, 6, 6>& mass_matrix() const { return a_; }

 private:
  double m_ = 0, xg_ = 0, yg_ = 0, zg_ = 0;
  double ix_ = 0, iy_ = 0, iz_ = 0, ixy_ = 0, iyz_ = 0, izx_ = 0;
  bool full_ = true;
  Eigen::Matrix<T, 6, 6> a_, ainv_, ma_;  // ma_: symmetric added mass (passive mode)
  Eigen::Matrix<double, 6, 6> ainvd_;
  bool ainv_const_ = true;
};

// Mass matrix A of spec §2.2 and its inverse, once per run.
template <typename T>
RigidBody<T>::RigidBody(const Vehicle& v, const ModelOptions& opt, const std::vector<T>& coef)
    : m_(v.mass()),
      xg_(v.cg[0]),
      yg_(v.cg[1]),
      zg_(v.cg[2]),
      ix_(v.ixx),
      iy_(v.iyy),
      iz_(v.izz),
      ixy_(v.ixy),
      iyz_(v.iyz),
      izx_(v.ixz),
      full_(opt.full_rigid_body) {
  auto C = [&](const char* n) { return coef[term_id_or_die(n)]; };
  const double m = m_, xg = xg_, yg = yg_, zg = zg_;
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
  if (opt.passive) {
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

template <typename T>
std::array<T, 6> RigidBody<T>::kirchhoff(const std::array<T, 6>& nu) const {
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

template <typename T>
void RigidBody<T>::forces(const Products<T>& P, std::array<T, 6>& f) const {
  const double m = m_, xg = xg_, zg = zg_;
  const double ix = ix_, iy = iy_, iz = iz_;
  const T ur_wp = P.ur - P.wp, wq_vr = P.wq - P.vr, vp_uq = P.vp - P.uq;
  f[0] = -m * (wq_vr - xg * (P.qq + P.rr) + zg * P.pr);
  f[1] = -m * (ur_wp + xg * P.pq + zg * P.qr);
  f[2] = -m * (vp_uq + xg * P.pr - zg * (P.pp + P.qq));
  f[3] = (m * zg) * ur_wp;
  f[4] = (iz - ix) * P.pr + m * (-zg * wq_vr + xg * vp_uq);
  f[5] = (ix - iy) * P.pq - (m * xg) * ur_wp;
  if (!full_) return;
  const double yg = yg_, ixy = ixy_, iyz = iyz_, izx = izx_;
  f[0] += (-m * yg) * P.pq;
  f[1] += (m * yg) * (P.rr + P.pp);
  f[2] += (-m * yg) * P.qr;
  f[3] += -(iz - iy) * P.qr - ((P.rr - P.qq) * iyz - P.pq * izx + P.pr * ixy) - (m * yg) * vp_uq;
  f[4] += -((P.pp - P.rr) * izx - P.qr * ixy + P.pq * iyz);
  f[5] += -((P.qq - P.pp) * ixy - P.pr * iyz + P.qr * izx) + (m * yg) * wq_vr;
}

template <typename T>
void RigidBody<T>::accelerations(const std::array<T, 6>& rhs, std::array<T, 6>& acc) const {
  if (ainv_const_) {  // no added mass is free: a double inverse (scalar-times-Jet products)
    for (int i = 0; i < 6; ++i) {
      T s = ainvd_(i, 0) * rhs[0];
      for (int j = 1; j < 6; ++j) s += ainvd_(i, j) * rhs[j];
      acc[i] = s;
    }
    return;
  }
  for (int i = 0; i < 6; ++i) {
    T s = ainv_(i, 0) * rhs[0];
    for (int j = 1; j < 6; ++j) s += ainv_(i, j) * rhs[j];
    acc[i] = s;
  }
}

}  // namespace subsim
