// Rigid body and mass matrix (spec §2.2, §2.3): the 6×6 matrix A of the left-hand side (rigid
// body plus added mass) and the rigid-body velocity terms moved to the right-hand side.
//
// Part of the force model: definitions of Dynamics<T> members, included by model/dynamics_impl.h
// (which assembles the parts in Dynamics<T>::body_rhs). Templated on the scalar, so that double,
// ceres::Jet and the CVODES right-hand side run the same code.
#pragma once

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
  ainv_ = a_.inverse();  // once per run (AINV)
  ainv_const_ = true;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      ainvd_(i, j) = value_of(ainv_(i, j));
      ainv_const_ = ainv_const_ && !detail::has_derivative(ainv_(i, j));
    }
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
  f[3] += -(iz - iy) * P.qr - ((P.rr - P.qq) * iyz - P.pq * izx + P.pr * ixy) -
          (m * yg) * vp_uq;
  f[4] += -((P.pp - P.rr) * izx - P.qr * ixy + P.pq * iyz);
  f[5] += -((P.qq - P.pp) * ixy - P.pr * iyz + P.qr * izx) + (m * yg) * wq_vr;
}

}  // namespace subsim
