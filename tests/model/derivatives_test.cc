// SPDX-License-Identifier: BSD-3-Clause
// Derivatives of a trajectory with respect to coefficients: ceres::Jet through the whole model
// and RK4 agree with central finite differences (spec §2 of the simulator issue).
#include <gtest/gtest.h>

#include <cmath>

#include "io/maneuver_io.h"
#include "model/jets.h"
#include "model/simulator.h"
#include "test_util.h"

namespace subsim {
namespace {

constexpr int kN = 6;
using Jet = ceres::Jet<double, kN>;

struct Case {
  std::string vehicle, maneuver;
  double duration;
  std::array<const char*, kN> params;
  ModelKind model = ModelKind::Revised;
  double rtol = 2e-5;  // relative agreement asked of the two derivatives
};

void check(const Case& c) {
  const Vehicle v = load_vehicle(test::vehicle_path(c.vehicle));
  const Maneuver m = load_maneuver(test::maneuver_path(c.maneuver), v);
  SimSettings s;
  s.duration = c.duration;
  s.output_dt = c.duration;
  s.model = c.model;
  std::vector<Jet> coef = coefficients_as<Jet>(v);
  for (int k = 0; k < kN; ++k) coef[term_id_or_die(c.params[k])].v[k] = 1.0;
  const auto jt = simulate<Jet>(v, m, s, coef);
  const auto& jrow = jt.rows.back();
  for (int k = 0; k < kN; ++k) {
    const int id = term_id_or_die(c.params[k]);
    const double h = 1e-5 * std::max(std::abs(v.dimensional[id]), 1e-3);
    std::vector<double> plus = v.dimensional, minus = v.dimensional;
    plus[id] += h;
    minus[id] -= h;
    const auto tp = simulate<double>(v, m, s, plus), tm = simulate<double>(v, m, s, minus);
    const std::array<int, 9> cols = {cX, cY, cZ, cU, cV, cW, cPsi, cTheta, cRpm};
    std::array<double, 9> fd{};
    double scale = 0;
    for (size_t i = 0; i < cols.size(); ++i) {
      fd[i] = (tp.rows.back()[cols[i]] - tm.rows.back()[cols[i]]) / (2 * h);
      scale = std::max(scale, std::abs(fd[i]));
    }
    ASSERT_GT(scale, 0.0) << c.params[k] << " moves nothing: the case cannot test it";
    for (size_t i = 0; i < cols.size(); ++i) {
      const double ad = jrow[cols[i]].v[k];
      // Central differences carry O(h²) truncation and O(eps/h) rounding error.
      const double rounding = 50.0 * 2.2e-16 * (1.0 + std::abs(jrow[cols[i]].a)) / h;
      EXPECT_NEAR(ad, fd[i], c.rtol * std::abs(fd[i]) + 1e-7 * scale + rounding)
          << c.vehicle << " d(" << column_names()[cols[i]] << ")/d" << c.params[k];
    }
    // The Jet's value part is the double trajectory.
    EXPECT_NEAR(jrow[cX].a, simulate<double>(v, m, s, v.dimensional).rows.back()[cX], 1e-9);
  }
}

TEST(JetDerivatives, NpsAuv2TurnAgreesWithFiniteDifferences) {
  check({"nps_auv2", "turning_circle", 15.0, {"YVU", "NRU", "NDR", "XUDOT", "CDY", "ZWN"}});
}

TEST(JetDerivatives, RepresentativeUuvTurnAgreesWithFiniteDifferences) {
  check({"uuv_representative", "turn15", 12.0, {"YRU", "NVU", "MQDOT", "XVR", "KPU", "CDN"}});
}

TEST(JetDerivatives, BuoyantRiseFromRestHasFiniteDerivatives) {
  // Starts at exactly zero speed: every singular point of spec §9.6 is visited.
  check({"uuv_representative", "buoyant_rise", 5.0, {"ZWDOT", "CDZ", "MWU", "ZWU", "MQDOT", "CDM"}});
}

}  // namespace
}  // namespace subsim

namespace subsim {
namespace {

// The augmented model: the stall coefficient, a zero-speed coefficient and the race factor k.
TEST(JetDerivatives, AugmentedTurnWithRaceAndStallCoefficients) {
  check({"uuv_representative", "turn15", 12.0, {"YDRE3", "NDRE", "KFWD", "XDRE2", "CDY", "YRU"}, ModelKind::Augmented});
}

TEST(JetDerivatives, AugmentedBuoyantRiseThroughTheBlendingBand) {
  // 40 s: from rest (UPFRAC = 1) into the blending band, with the local C_D(Re). The run
  // crosses kinks of the piecewise-linear C_D(Re) table and of the blending law, where the RHS
  // is only continuous: central differences then lose their O(h²) accuracy, hence 1e-4.
  check({"uuv_representative",
         "buoyant_rise",
         40.0,
         {"MHWABW", "ZHWABW", "KPABP", "MWU", "ZWDOT", "MQDOT"},
         ModelKind::Augmented,
         1e-4});
}

}  // namespace
}  // namespace subsim

namespace subsim {
namespace {

// Through located zig-zag flips: the flip times depend on the coefficients, and the Jets carry
// that dependence (the event-sensitivity jump); without it d(ψ)/dN_δr would be wrong.
TEST(JetDerivatives, ThroughLocatedZigzagFlips) {
  check({"nps_auv2", "zigzag20", 30.0, {"NDR", "YDR", "NRU", "NVU", "YVU", "XUDOT"}});
}

}  // namespace
}  // namespace subsim

namespace subsim {
namespace {

// The vertical zig-zag: flips located on the pitch; the flip times move with the pitch and heave
// derivatives, and the Jets carry the event-sensitivity jump.
TEST(JetDerivatives, ThroughLocatedVerticalZigzagFlips) {
  check({"nps_auv2", "vertical_zigzag10", 40.0, {"MDSS", "MDSP", "MQU", "MWU", "ZWU", "XUDOT"}});
}

// simulate_into (a fit's Jacobians rerun trials into one buffer): a run into a buffer that held
// a longer run, with its rates and zig-zag flips, gives what a fresh simulate gives, bit for bit,
// values and derivatives, and no row, rate or flip of the earlier run is left.
TEST(JetDerivatives, ARunIntoAReusedBufferEqualsAFreshRun) {
  const Vehicle v = load_vehicle(test::vehicle_path("nps_auv2"));
  const Maneuver zigzag = load_maneuver(test::maneuver_path("zigzag20"), v);
  const Maneuver turn = load_maneuver(test::maneuver_path("turning_circle"), v);
  SimSettings s;
  s.duration = 40.0;
  std::vector<Jet> coef = coefficients_as<Jet>(v);
  const std::array<const char*, kN> params = {"YVU", "YRU", "NVU", "NRU", "YDR", "NDR"};
  for (int k = 0; k < kN; ++k) coef[term_id_or_die(params[k])].v[k] = 1.0;
  auto same = [](const Trajectory<Jet>& a, const Trajectory<Jet>& b) {
    ASSERT_EQ(a.rows.size(), b.rows.size());
    ASSERT_EQ(a.rates.size(), b.rates.size());
    EXPECT_EQ(a.event_times, b.event_times);
    for (size_t i = 0; i < a.rows.size(); ++i)
      for (int c = 0; c < kColumnCount; ++c) {
        ASSERT_EQ(a.rows[i][c].a, b.rows[i][c].a) << "row " << i << " " << column_names()[c];
        for (int k = 0; k < kN; ++k) ASSERT_EQ(a.rows[i][c].v[k], b.rows[i][c].v[k]) << "row " << i;
      }
    for (size_t i = 0; i < a.rates.size(); ++i)
      for (int c = 0; c < kRateCount; ++c) ASSERT_EQ(a.rates[i][c].a, b.rates[i][c].a) << "rate row " << i;
  };
  Trajectory<Jet> reused;
  simulate_into(reused, v, zigzag, s, coef);
  ASSERT_FALSE(reused.event_times.empty());  // the case must hold flips that could be left over
  ASSERT_FALSE(reused.rates.empty());
  same(reused, simulate<Jet>(v, zigzag, s, coef));
  SimSettings shorter = s;
  shorter.duration = 10.0;
  shorter.output_dt = 0.5;
  simulate_into(reused, v, turn, shorter, coef);
  EXPECT_TRUE(reused.event_times.empty());
  same(reused, simulate<Jet>(v, turn, shorter, coef));
  simulate_into(reused, v, zigzag, s, coef);
  same(reused, simulate<Jet>(v, zigzag, s, coef));
}

}  // namespace
}  // namespace subsim
