// SPDX-License-Identifier: BSD-3-Clause
// The race EOM part alone (model/race_eom.h), on a vehicle built in code: its forces against the
// race EOM written out (spec §7.4), the fin-sign rule of AMBIG-17, the stall limits of §7.2 with
// the race ahead and reversed, and the refusals of a race model that has no race.
#include "model/race_eom.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "model/terms.h"

namespace subsim {
namespace {

Vehicle with_race() {
  Vehicle v;
  v.name = "race";
  v.length = 10;
  v.x_stern = -4.5;
  v.propulsion.kind = PropulsionKind::Rihsim;
  v.race.present = true;
  v.race.rudder_area_top = v.race.rudder_area_bottom = 2.0;
  v.race.rudder_in_race_top = v.race.rudder_in_race_bottom = 0.5;
  v.race.stern_area = 3.0, v.race.stern_in_race = 1.0;
  return v;
}

std::vector<double> coefficients(std::initializer_list<std::pair<const char*, double>> given) {
  std::vector<double> c(term_count(), 0.0);
  c[term_id_or_die("DELIM")] = 0.70, c[term_id_or_die("DELIMR")] = 0.43;
  for (const auto& [n, x] : given) c[term_id_or_die(n)] = x;
  return c;
}

ModelOptions race_on() {
  ModelOptions o;
  o.race_model = true;
  return o;
}

RaceOut<double> race(double cr, double cr0, double cs, double cs0) {
  RaceOut<double> r;
  r.cr = cr, r.cr0 = cr0, r.cs = cs, r.cs0 = cs0;
  return r;
}

// No flow at the fins and the race at its steady value: the rudder terms are δ c_r² times the
// linear coefficients, δ³ c_r² times the cubic ones, and the drag δ² c_r² times X_δrδr.
TEST(RaceEomPart, DeflectionInTheSteadyRaceIsTheWrittenOutEom) {
  const Vehicle v = with_race();
  const auto c = coefficients({{"YDRE", 0.02},
                               {"YDRE3", -0.004},
                               {"NDRE", -0.01},
                               {"NDRE3", 0.002},
                               {"XDRE2", -0.003},
                               {"ZDSSE", -0.015},
                               {"MDSSE", -0.007}});
  const RaceEom part(v, race_on(), c, MotorCommand::Rpm);
  EXPECT_TRUE(part.present());
  const double dr = 0.2, dss = -0.1, cr = 2.5, cs = 2.2;
  std::array<double, 6> f{};
  EffectiveAngles<double> e;
  part.forces<double>({3.0, 0, 0, 0, 0, 0}, dr, dss, 0.0, race(cr, cr, cs, cs), c, f, &e);
  EXPECT_DOUBLE_EQ(e.dre, dr);
  EXPECT_DOUBLE_EQ(e.dsse, dss);
  const double c2 = cr * cr, s2 = cs * cs;
  EXPECT_NEAR(f[1], 0.02 * dr * c2 - 0.004 * dr * dr * dr * c2, 1e-15);
  EXPECT_NEAR(f[5], -0.01 * dr * c2 + 0.002 * dr * dr * dr * c2, 1e-15);
  EXPECT_NEAR(f[0], -0.003 * dr * dr * c2, 1e-15);
  EXPECT_NEAR(f[2], -0.015 * dss * s2, 1e-15);  // σ enters the race increment only, 0 here
  EXPECT_NEAR(f[4], -0.007 * dss * s2, 1e-15);
}

// AMBIG-17: σ follows the sign of the linear race coefficient, so a set in the other sign
// convention gives the same race increment force: Y = σ Y_δre (c_r − c_r0)(−v − x_s r) for
// either sign of Y_δre. With the rule off, flipping the sign flips the force.
TEST(RaceEomPart, TheFinSignFollowsTheCoefficientsConvention) {
  const Vehicle v = with_race();
  const std::array<double, 6> nu = {3.0, 0.3, 0, 0, 0, 0.05};
  const RaceOut<double> rc = race(2.5, 2.0, 2.2, 2.2);
  auto side_force = [&](double ydre, bool auto_sign) {
    ModelOptions o = race_on();
    o.fin_sign_auto = auto_sign;
    const auto c = coefficients({{"YDRE", ydre}});
    std::array<double, 6> f{};
    EffectiveAngles<double> e;
    RaceEom(v, o, c, MotorCommand::Rpm).forces<double>(nu, 0.0, 0.0, 0.0, rc, c, f, &e);
    return f[1];
  };
  const double expect = 0.02 * (2.5 - 2.0) * (-0.3 - v.x_stern * 0.05);
  EXPECT_NEAR(side_force(0.02, true), expect, 1e-15);
  EXPECT_NEAR(side_force(-0.02, true), expect, 1e-15);
  EXPECT_NEAR(side_force(-0.02, false), -expect, 1e-15);
}

// §7.2: the effective angle is limited to ±DELIM with the race ahead and ±DELIMR reversed; with
// the race model off the angles are still given (for the log) and no force is added.
TEST(RaceEomPart, StallLimitsAheadAndReversedAndNothingWhenOff) {
  const Vehicle v = with_race();
  const auto c = coefficients({{"YDRE", 0.02}});
  const RaceEom part(v, race_on(), c, MotorCommand::Rpm);
  EffectiveAngles<double> e;
  std::array<double, 6> f{};
  part.forces<double>({3.0, 0, 0, 0, 0, 0}, 0.9, -0.9, 0.5, race(2.0, 2.0, 2.0, 2.0), c, f, &e);
  EXPECT_DOUBLE_EQ(e.dre, 0.70);
  EXPECT_DOUBLE_EQ(e.dsse, -0.70);
  EXPECT_DOUBLE_EQ(e.dspe, 0.5);
  // Reversed (c < 0), with the principal arctangent (AMBIG-14) so that no crossflow is no flow
  // angle (atan2(0, c < 0) would be π).
  ModelOptions principal = race_on();
  principal.eff_angle_principal = true;
  RaceEom(v, principal, c, MotorCommand::Rpm)
      .forces<double>({-1.0, 0, 0, 0, 0, 0}, 0.9, -0.9, 0.2, race(-1.0, 1.0, -1.0, 1.0), c, f, &e);
  EXPECT_DOUBLE_EQ(e.dre, 0.43);
  EXPECT_DOUBLE_EQ(e.dsse, -0.43);
  EXPECT_DOUBLE_EQ(e.dspe, 0.2);
  ModelOptions off;
  const RaceEom logged(v, off, c, MotorCommand::Rpm);
  std::array<double, 6> g{};
  logged.forces<double>({3.0, 0, 0, 0, 0, 0}, 0.3, 0.0, 0.0, race(2.0, 1.0, 2.0, 1.0), c, g, &e);
  EXPECT_DOUBLE_EQ(e.dre, 0.3);
  for (double x : g) EXPECT_EQ(x, 0.0);
}

TEST(RaceEomPart, ARaceModelWithoutARaceIsRefused) {
  Vehicle v = with_race();
  const auto c = coefficients({});
  EXPECT_THROW(RaceEom(v, race_on(), c, MotorCommand::Speed), std::invalid_argument);
  v.race.present = false;
  EXPECT_THROW(RaceEom(v, race_on(), c, MotorCommand::Rpm), std::invalid_argument);
  EXPECT_FALSE(RaceEom(v, ModelOptions{}, c, MotorCommand::Rpm).present());
}

}  // namespace
}  // namespace subsim
