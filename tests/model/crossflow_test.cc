// SPDX-License-Identifier: BSD-3-Clause
// The crossflow part alone (model/crossflow.h), on a cylinder built in code (no file): its
// strip integrals against their closed forms, its Jet derivatives against the closed form's
// derivatives, and the zero-speed integral's span (spec §4.1, §4.3–4.5).
#include "model/crossflow.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cmath>

#include "model/terms.h"

namespace subsim {
namespace {

constexpr double kD = 0.5, kL = 6.0, kXProp = -2.7;

// A cylinder of diameter kD from x = −L/2 to L/2 on 2·kHalf uniform stations (a node at 0, so
// that Simpson's pairs never straddle it), a propeller at kXProp, C_D(Re) = 1.1 everywhere.
Vehicle cylinder(int half = 20) {
  Vehicle v;
  v.name = "cylinder";
  v.length = kL;
  std::vector<double> xs;
  for (int i = -half; i <= half; ++i) {
    xs.push_back(0.5 * kL * i / half);
    v.hull.push_back({xs.back(), kD, kD});
  }
  v.simpson_weights = simpson_weights(xs);
  v.propulsion.kind = PropulsionKind::Quadratic;
  v.propulsion.x_prop = kXProp;
  v.cd_of_re = Table1D({1.0, 1e9}, {1.1, 1.1});
  return v;
}

std::vector<double> coefficients(double cdy, double cdz, double cdm, double cdn) {
  std::vector<double> c(term_count(), 0.0);
  c[term_id_or_die("CDY")] = cdy, c[term_id_or_die("CDZ")] = cdz;
  c[term_id_or_die("CDM")] = cdm, c[term_id_or_die("CDN")] = cdn;
  return c;
}

// Oblique crossflow (v, w): Y = −(ρ/2) C_DY D L v U, Z = −(ρ/2) C_DZ D L w U with U = √(v² + w²);
// no moment about the mid-length; nothing from the constant-C_D integral with option None.
TEST(CrossflowPart, ObliqueCrossflowOnACylinderBuiltInCode) {
  const Vehicle v = cylinder();
  const Crossflow part(v);
  EXPECT_EQ(part.stations(), 41u);
  const auto coef = coefficients(0.5, 0.6, 0.7, 0.8);
  const double sv = 0.3, sw = -0.4, U = 0.5, hr = 0.5 * v.constants.rho;
  const auto f = part.forces<double>({1.0, sv, sw, 0.0, 0.0, 0.0}, coef, CrossflowOption::Revised);
  EXPECT_NEAR(f[1], -hr * 0.5 * kD * kL * sv * U, 1e-12);
  EXPECT_NEAR(f[2], -hr * 0.6 * kD * kL * sw * U, 1e-12);
  EXPECT_NEAR(f[4], 0.0, 1e-12);
  EXPECT_NEAR(f[5], 0.0, 1e-12);
  EXPECT_EQ(f[0], 0.0);
  EXPECT_EQ(f[3], 0.0);
  for (double x : part.forces<double>({1.0, sv, sw, 0.0, 0.0, 0.0}, coef, CrossflowOption::None)) EXPECT_EQ(x, 0.0);
}

// Pure pitch rate q: w(x) = −x q, so M = (ρ/2) C_DM ∫ x D (−x q)|x q| dx = −(ρ/2) C_DM D q|q| L⁴/32
// (exact: x²|x| is a cubic on each half, and Simpson's rule is exact for cubics).
TEST(CrossflowPart, PitchRateGivesTheQuarticMoment) {
  const Vehicle v = cylinder();
  const Crossflow part(v);
  const double q = -0.15, hr = 0.5 * v.constants.rho;
  const auto f =
      part.forces<double>({1.0, 0.0, 0.0, 0.0, q, 0.0}, coefficients(0.5, 0.6, 0.7, 0.8), CrossflowOption::Revised);
  const double expect = -hr * 0.7 * kD * q * std::abs(q) * std::pow(kL, 4) / 32.0;
  EXPECT_NEAR(f[4], expect, 1e-12 * std::abs(expect));
  EXPECT_NEAR(f[2], 0.0, 1e-12);
}

// The Jet path (derivatives accumulated by hand in the station loop) gives the double path's
// values bit for bit and the closed form's derivatives: ∂Y/∂v = −(ρ/2) C_DY D L (U + v²/U),
// ∂Y/∂w = −(ρ/2) C_DY D L v w / U, ∂Z/∂C_DZ = −(ρ/2) D L w U.
TEST(CrossflowPart, JetDerivativesAreTheClosedFormsDerivatives) {
  using J = ceres::Jet<double, 3>;
  const Vehicle v = cylinder();
  const Crossflow part(v);
  const auto cd = coefficients(0.5, 0.6, 0.7, 0.8);
  std::vector<J> coef(cd.begin(), cd.end());
  coef[term_id_or_die("CDZ")] = J(0.6, 2);
  const double sv = 0.3, sw = -0.4, U = 0.5, hr = 0.5 * v.constants.rho;
  const std::array<J, 6> nu = {J(1.0), J(sv, 0), J(sw, 1), J(0.0), J(0.0), J(0.0)};
  std::array<J, 6> zero;
  const auto f = part.forces<J>(nu, coef, CrossflowOption::Revised, &zero);
  std::array<double, 6> zd;
  const auto fd = part.forces<double>({1.0, sv, sw, 0.0, 0.0, 0.0}, cd, CrossflowOption::Revised, &zd);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(f[i].a, fd[i]) << i;
    EXPECT_EQ(zero[i].a, zd[i]) << i;
  }
  const double k = -hr * 0.5 * kD * kL;
  EXPECT_NEAR(f[1].v[0], k * (U + sv * sv / U), 1e-12);
  EXPECT_NEAR(f[1].v[1], k * sv * sw / U, 1e-12);
  EXPECT_NEAR(f[2].v[2], -hr * kD * kL * sw * U, 1e-12);
  EXPECT_EQ(f[1].v[2], 0.0);
}

// The zero-speed integral runs from the propeller to one radius aft of the bow (spec §4.1,
// AMBIG-05): its weights integrate 1 to that span, and with a constant C_D(Re) its side force
// is −(ρ/2) C_D D (x_b − x_t) v|v|, whatever the stations' spacing relative to the limits.
TEST(CrossflowPart, ZeroSpeedIntegralSpansThePropellerToOneRadiusAftOfTheBow) {
  for (int half : {20, 7}) {
    const Vehicle v = cylinder(half);
    const Crossflow part(v);
    const double xa = kXProp, xb = 0.5 * kL - 0.5 * kD;
    double span = 0;
    for (double w : part.zero_speed_weights()) span += w;
    EXPECT_NEAR(span, xb - xa, 1e-12) << half << " stations per half";
    std::array<double, 6> zero;
    const double sv = -0.2;
    part.forces<double>({0.0, sv, 0.0, 0.0, 0.0, 0.0}, coefficients(0.5, 0.6, 0.7, 0.8), CrossflowOption::Revised,
                        &zero);
    EXPECT_NEAR(zero[1], -0.5 * v.constants.rho * 1.1 * kD * (xb - xa) * sv * std::abs(sv), 1e-12);
  }
}

}  // namespace
}  // namespace subsim
