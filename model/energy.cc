// SPDX-License-Identifier: BSD-3-Clause
#include "model/energy.h"

#include <cmath>

namespace subsim {

Eigen::Matrix<double, 6, 6> rigid_body_mass_matrix(const Vehicle& v) {
  const double m = v.mass(), xg = v.cg[0], yg = v.cg[1], zg = v.cg[2];
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
  for (int i = 0; i < 3; ++i) a(i, i) = m;
  // −m S(r_G) in the upper right, m S(r_G) in the lower left: S(r)x = r × x.
  a(0, 4) = m * zg, a(0, 5) = -m * yg;
  a(1, 3) = -m * zg, a(1, 5) = m * xg;
  a(2, 3) = m * yg, a(2, 4) = -m * xg;
  for (int i = 0; i < 3; ++i)
    for (int j = 3; j < 6; ++j) a(j, i) = a(i, j);
  a(3, 3) = v.ixx, a(4, 4) = v.iyy, a(5, 5) = v.izz;
  a(3, 4) = a(4, 3) = -v.ixy;
  a(3, 5) = a(5, 3) = -v.ixz;
  a(4, 5) = a(5, 4) = -v.iyz;
  return a;
}

Eigen::Matrix<double, 6, 6> added_mass_matrix(const Vehicle& v) {
  auto C = [&](const char* n) { return -v.coefficient(n); };
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
  a(0, 0) = C("XUDOT");
  a(1, 1) = C("YVDOT"), a(1, 3) = C("YPDOT"), a(1, 5) = C("YRDOT");
  a(2, 2) = C("ZWDOT"), a(2, 4) = C("ZQDOT");
  a(3, 1) = C("KVDOT"), a(3, 3) = C("KPDOT"), a(3, 5) = C("KRDOT");
  a(4, 2) = C("MWDOT"), a(4, 4) = C("MQDOT");
  a(5, 1) = C("NVDOT"), a(5, 3) = C("NPDOT"), a(5, 5) = C("NRDOT");
  return a;
}

Eigen::Matrix<double, 6, 6> energy_mass_matrix(const Vehicle& v) {
  const Eigen::Matrix<double, 6, 6> ma = added_mass_matrix(v);
  return rigid_body_mass_matrix(v) + 0.5 * (ma + ma.transpose());
}

double mechanical_energy(const Vehicle& v, const std::array<double, 6>& nu, double z, double phi, double theta,
                         double buoyancy, const std::array<double, 3>& moment) {
  const Eigen::Map<const Eigen::Matrix<double, 6, 1>> n(nu.data());
  const double kinetic = 0.5 * n.dot(energy_mass_matrix(v) * n);
  const double gb[3] = {-std::sin(theta), std::cos(theta) * std::sin(phi), std::cos(theta) * std::cos(phi)};
  double arm = 0;
  for (int i = 0; i < 3; ++i) arm += gb[i] * (v.weight * v.cg[i] - moment[i]);
  return kinetic - (v.weight - buoyancy) * z - arm;
}

}  // namespace subsim
