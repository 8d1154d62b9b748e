// SPDX-License-Identifier: BSD-3-Clause
// Sail vortex (spec §8): the delayed integrals against closed forms, and both delay
// implementations (consistent-mode history, listing-mode delay line) against each other.
#include "model/vortex.h"

#include <gtest/gtest.h>

#include <cmath>

#include "io/maneuver_io.h"
#include "model/simulator.h"
#include "test_util.h"

namespace subsim {
namespace {

SailVortex sail() {
  SailVortex s;
  s.present = true;
  s.x_fw = 10.0, s.z_fw = -4.0, s.x25 = 10.5, s.x_vend = -15.0, s.x_tail = -18.0;
  s.cl = 2.0, s.z_hcl = -1.0, s.umin = 1.0;
  return s;
}

// Constant sideslip v for a long time: v̄_FW = v at every station, so
// Z = CL v² (x_FW − x_end), M = −CL v² (x_FW² − x_end²)/2, Y = N = 0 (w = q = r = 0).
TEST(Vortex, SteadySideslipGivesTheClosedFormIntegrals) {
  const SailVortex sv = sail();
  const double v = 0.7, u = 10.0;
  VortexHistory<double> h;
  for (int k = 0; k <= 200; ++k) h.push(k * 0.5, v, v);  // 100 ft of travel
  const auto o = vortex_consistent(sv, VortexMode::FixedEnd, {u, v, 0, 0, 0, 0}, 100.0, 0.0, h);
  const double L = sv.x_fw - sv.x_vend;
  EXPECT_NEAR(o.force[2], sv.cl * v * v * L, 1e-12);
  EXPECT_NEAR(o.force[4], -sv.cl * v * v * (sv.x_fw * sv.x_fw - sv.x_vend * sv.x_vend) / 2, 1e-9);
  EXPECT_NEAR(o.force[1], 0.0, 1e-12);
  EXPECT_NEAR(o.vattail, v, 1e-12);

  VortexDelayLine<double> line;
  line.init(sv, u, 0.05);
  VortexOut<double> l;
  for (int k = 0; k < 400; ++k) l = line.step({u, v, 0, 0, 0, 0}, VortexMode::FixedEnd, 0.0, false);
  // Rectangular summation with the end correction: within one element (u dt = 0.5 ft).
  EXPECT_NEAR(l.force[2], o.force[2], 0.5 * sv.cl * v * v * 0.5 + 1e-9);
  EXPECT_NEAR(l.force[4], o.force[4], std::abs(o.force[4]) * 0.05);
}

// A step in v_FW at distance s1 reaches a station only after x_FW − x more of travel.
TEST(Vortex, ShedVorticityIsDelayedByTheDistanceTravelled) {
  const SailVortex sv = sail();
  VortexHistory<double> h;
  for (int k = 0; k <= 100; ++k) h.push(k * 0.25, k * 0.25 < 10.0 ? 0.0 : 1.0, 0.0);
  // Now at s = 20: vorticity shed since s = 10 covers the stations x_FW − 10 .. x_FW.
  const auto o = vortex_consistent(sv, VortexMode::FixedEnd, {10.0, 1.0, 0, 0, 0, 0}, 20.0, 0.0, h);
  // Z = CL ∫ v(x) v̄_FW dx with v(x) = 1: the length that sees the new vorticity, 10 ft, give or
  // take the linear ramp between the two samples around the step (0.25 ft).
  EXPECT_NEAR(o.force[2], sv.cl * 10.0, sv.cl * 0.25);
}

TEST(Vortex, PeelOffShortensTheIntegralAtLargeSideslip) {
  SailVortex sv = sail();
  sv.start1 = 0.5, sv.start2 = -0.5, sv.beta_st = 10 * kDegToRad;
  VortexHistory<double> h;
  for (int k = 0; k <= 200; ++k) h.push(k * 0.5, 0.7, 0.7);
  const std::array<double, 6> nu = {10.0, 0.7, 0, 0, 0, 0};
  const auto fixed = vortex_consistent(sv, VortexMode::FixedEnd, nu, 100.0, 0.3, h);
  const auto peel = vortex_consistent(sv, VortexMode::PeelOff, nu, 100.0, 0.3, h);
  const double xstop = (0.5 - 0.5 * 0.3) * sv.x_tail;  // -6.3 ft
  EXPECT_NEAR(peel.force[2], sv.cl * 0.49 * (sv.x_fw - xstop), 1e-9);
  EXPECT_LT(peel.force[2], fixed.force[2]);
}

// End to end: a turn with the vortex on runs in both modes, the modes agree closely, and the
// vortex changes the trajectory.
TEST(Vortex, TurnRunsInBothModesAndTheyAgree) {
  const std::string veh = test::data_path("sail_vehicle.yaml");
  Vehicle off = load_vehicle(veh);
  Vehicle on = load_vehicle(veh, {parse_override("vehicle.options.vortex_mode=peel_off")});
  const Maneuver m = load_maneuver(test::maneuver_path("turn15"), on);
  SimSettings s;
  s.duration = 40;
  const auto a = simulate(on, m, s);
  s.mode = Mode::Listing;
  const auto b = simulate(on, m, s);
  s.mode = Mode::Consistent;
  const auto c = simulate(off, m, s);
  const auto &ea = a.rows.back(), &eb = b.rows.back(), &ec = c.rows.back();
  const double da = std::hypot(ea[cX] - ec[cX], ea[cY] - ec[cY]);
  const double dab = std::hypot(ea[cX] - eb[cX], ea[cY] - eb[cY]);
  EXPECT_GT(da, 1.0) << "the vortex should move the track";
  EXPECT_LT(dab, 0.3 * da) << "the two delay implementations should agree far better";
}

}  // namespace
}  // namespace subsim
