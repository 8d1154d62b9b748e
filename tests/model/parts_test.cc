// SPDX-License-Identifier: BSD-3-Clause
// The force parts alone (model/rigid_body.h, hydrostatics.h, revised_hydrodynamics.h,
// propulsion.h), each built from a vehicle made in code, against closed forms: the centripetal
// force of a turning rigid body and the accelerations of a diagonal mass matrix, the Kirchhoff
// forces doing no work, the restoring roll moment of a vehicle whose centre of gravity is below
// its centre of buoyancy, a polynomial term's force and its Jet derivative, the race model
// replacing the linear rudder term, and a thruster's steady rpm balancing the axial drag.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

#include "model/hydrostatics.h"
#include "model/propulsion.h"
#include "model/revised_hydrodynamics.h"
#include "model/rigid_body.h"
#include "model/terms.h"
#include "test_util.h"

namespace subsim {
namespace {

Vehicle vehicle_with(std::initializer_list<std::pair<const char*, double>> primes) {
  return test::vehicle_in_code(primes);
}

std::array<double, 6> zero6() { return {0, 0, 0, 0, 0, 0}; }

// With the centre of gravity at the origin and no added mass: Y = −m u r (the centripetal term
// moved to the right-hand side), and A = diag(m, m, m, I) so that A⁻¹·rhs divides by them.
TEST(RigidBodyPart, TurningBodyAndDiagonalMassMatrix) {
  const Vehicle v = vehicle_with({});
  const RigidBody<double> body(v, ModelOptions{}, v.dimensional);
  const double m = v.mass(), u = 3.0, r = 0.2;
  std::array<double, 6> f = zero6();
  body.forces(Products<double>({u, 0, 0, 0, 0, r}), f);
  EXPECT_NEAR(f[1], -m * u * r, 1e-12 * m);
  for (int i : {0, 2, 3, 4, 5}) EXPECT_EQ(f[i], 0.0) << i;
  std::array<double, 6> acc;
  body.accelerations({m, 2 * m, 3 * m, 50.0, 1600.0, 2400.0}, acc);
  const double want[6] = {1, 2, 3, 1, 2, 3};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(acc[i], want[i], 1e-12) << i;
}

// The Kirchhoff forces of the symmetric added mass do no work, νᵀ K(ν) = 0, for any ν.
TEST(RigidBodyPart, KirchhoffForcesDoNoWork) {
  const Vehicle v = vehicle_with({{"XUDOT", -0.0008},
                                  {"YVDOT", -0.03},
                                  {"ZWDOT", -0.025},
                                  {"MQDOT", -0.0015},
                                  {"NRDOT", -0.002},
                                  {"ZQDOT", -0.001},
                                  {"MWDOT", -0.0006},
                                  {"YRDOT", 0.0008},
                                  {"NVDOT", 0.0004}});
  ModelOptions o;
  o.passive = true;
  const RigidBody<double> body(v, o, v.dimensional);
  const std::array<double, 6> nu = {2.0, -0.4, 0.3, 0.05, -0.08, 0.12};
  const auto k = body.kirchhoff(nu);
  double work = 0, scale = 0;
  for (int i = 0; i < 6; ++i) work += nu[i] * k[i], scale += std::abs(nu[i] * k[i]);
  EXPECT_GT(scale, 1.0);  // the forces are not all zero
  EXPECT_NEAR(work, 0.0, 1e-12 * scale);
}

// W = B, the centre of gravity 0.1 m below the centre of buoyancy: at a heel φ the roll moment is
// −W·0.1·sin φ (restoring), and no net force.
TEST(HydrostaticsPart, RestoringRollMomentOfABottomHeavyVehicle) {
  Vehicle v = vehicle_with({});
  v.cg = {0, 0, 0.1};
  const Hydrostatics part(v);
  BuoyancyState b;
  b.b = v.weight;  // cb at the origin
  const double phi = 0.3;
  const std::array<double, 3> gb = {0.0, std::sin(phi), std::cos(phi)};
  std::array<double, 6> f = zero6();
  part.forces(gb, b, f);
  EXPECT_NEAR(f[3], -v.weight * 0.1 * std::sin(phi), 1e-12);
  for (int i : {0, 1, 2, 4, 5}) EXPECT_NEAR(f[i], 0.0, 1e-12) << i;
  // 100 heavier: the difference sinks it along gravity.
  b.b = v.weight - 100.0;
  f = zero6();
  part.forces(std::array<double, 3>{0, 0, 1}, b, f);
  EXPECT_NEAR(f[2], 100.0, 1e-12);
}

// Y'_v u v alone: Y = Y_v u v (dimensional), its derivative with respect to Y_v (a free
// coefficient, a Jet) u v; with the race model on, the linear rudder term Y_δr is left to the
// race EOM and gives nothing here.
TEST(PolynomialPart, OneTermAndItsJetDerivative) {
  using J = ceres::Jet<double, 1>;
  const Vehicle v = vehicle_with({{"YVU", -0.03}, {"YDR", 0.01}});
  std::vector<J> coef;
  for (double c : v.dimensional) coef.emplace_back(c);
  coef[term_id_or_die("YVU")].v[0] = 1.0;
  const ModelOptions o;
  const RigidBody<J> body(v, o, coef);
  const PolynomialTerms<J> poly(v, o, coef);
  const double u = 2.0, vv = 0.3;
  const std::array<J, 6> nu = {J(u), J(vv), J(0.0), J(0.0), J(0.0), J(0.0)};
  std::array<J, 6> fd, fc;
  for (int i = 0; i < 6; ++i) fd[i] = fc[i] = J(0.0);
  ControlInputs<J> c;
  poly.forces(nu, Products<J>(nu), c, coef, J(0.0), J(1.0), J(0.0), body, fd, fc);
  EXPECT_NEAR(fd[1].a, v.coefficient("YVU") * u * vv, 1e-12);
  EXPECT_NEAR(fd[1].v[0], u * vv, 1e-15);
  // The rudder at 0.1 rad: Y_δr u² δr, or nothing with the race model.
  c.dr = J(0.1);
  std::array<J, 6> with_rudder;
  for (auto& x : with_rudder) x = J(0.0);
  poly.forces(nu, Products<J>(nu), c, coef, J(0.0), J(1.0), J(0.0), body, with_rudder, fc);
  EXPECT_NEAR(with_rudder[1].a - fd[1].a, v.coefficient("YDR") * u * u * 0.1, 1e-12);
  ModelOptions race = o;
  race.race_model = true;
  const PolynomialTerms<J> poly_race(v, race, coef);
  std::array<J, 6> raced;
  for (auto& x : raced) x = J(0.0);
  poly_race.forces(nu, Products<J>(nu), c, coef, J(0.0), J(1.0), J(0.0), body, raced, fc);
  EXPECT_NEAR(raced[1].a, fd[1].a, 1e-12);
}

// A constant-coefficient thruster T = t_nn n|n| on a hull with axial drag X_u|u| u|u|: at the
// steady rpm of a speed, thrust balances drag.
TEST(PropulsionPart, ThrusterSteadyRpmBalancesTheAxialDrag) {
  Vehicle v = vehicle_with({{"XUABU", -0.002}});
  v.propulsion.kind = PropulsionKind::Quadratic;
  v.propulsion.quad.t_nn = 0.05;
  const PropulsionForces part(v, ModelOptions{}, MotorCommand::Rpm);
  const double u = 1.8;
  const double rps = part.steady_rps(u);
  EXPECT_GT(rps, 0.0);
  const auto out = part.forces<double>({u, 0, 0, 0, 0, 0}, 0.0, 60.0 * rps);
  EXPECT_NEAR(out.thrust + v.coefficient("XUABU") * u * u, 0.0, 1e-9 * out.thrust);
  EXPECT_NEAR(out.rps, rps, 1e-12);
  EXPECT_EQ(part.steady_rps(0.0), 0.0);
  EXPECT_LT(part.steady_rps(-u), 0.0);  // astern: the shaft turns the other way
}

}  // namespace
}  // namespace subsim
