// The shipped datasets: every vehicle and maneuver loads, every pair runs to the end with
// finite values in both modes, and the published figures the files were built from come back.
#include "datasets/catalog.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "model/simulator.h"
#include "test_util.h"

namespace subsim {
namespace {

// Pairs that leave the range of the Revised Standard equations: NPS AUV II in the thesis heavy
// sink (BG = 0, no pitch restoring) tumbles, then moves astern, where the u-linear damping terms
// (M_q u q, ...) change sign; the run blows up in finite time for any step size. The simulator
// must report it as a divergence, which this test asserts.
const std::set<std::pair<std::string, std::string>> kDiverging = {{"nps_auv2", "heavy_sink"}};

TEST(Datasets, ShipsTheRequiredFiles) {
  std::set<std::string> v, m;
  for (const auto& e : shipped_vehicles()) v.insert(e.name);
  for (const auto& e : shipped_maneuvers()) m.insert(e.name);
  for (const char* n : {"nps_auv2", "remus100", "remus100_appendix_b", "suboff", "uuv_representative"})
    EXPECT_TRUE(v.count(n)) << n;
  for (const char* n : {"buoyant_rise", "heavy_sink", "turn15", "zigzag10", "crashback",
                        "turning_circle", "depth_change", "sternplane_jam"})
    EXPECT_TRUE(m.count(n)) << n;
}

TEST(Datasets, EveryVehicleAndManeuverPairRunsToTheEnd) {
  int runs = 0;
  for (const auto& ve : shipped_vehicles()) {
    const Vehicle v = load_vehicle(ve.path);
    for (const auto& me : shipped_maneuvers()) {
      const Maneuver m = load_maneuver(me.path, v);
      for (Mode mode : {Mode::Consistent, Mode::Listing}) {
        SimSettings s;
        s.mode = mode;
        const std::string what = ve.name + " x " + me.name +
                                 (mode == Mode::Listing ? " (listing)" : " (consistent)");
        if (kDiverging.count({ve.name, me.name})) {
          EXPECT_THROW(simulate(v, m, s), DivergenceError) << what;
          continue;
        }
        Trajectory<double> tr;
        ASSERT_NO_THROW(tr = simulate(v, m, s)) << what;
        ++runs;
        EXPECT_NEAR(tr.rows.back()[cT], m.duration, 1e-9) << what;
        EXPECT_EQ(tr.rows.size(), static_cast<size_t>(std::llround(m.duration / m.output_dt)) + 1)
            << what;
        for (const auto& r : tr.rows)
          for (int c = 0; c < kColumnCount; ++c)
            ASSERT_TRUE(std::isfinite(r[c])) << what << " column " << column_names()[c] << " t=" << r[cT];
      }
    }
  }
  EXPECT_GE(runs, 80);
}

// Roddy 1990: G = 1 − M_w'(Z_q' + m')/(Z_w' M_q') = −1.162874 for Config 1 with m' = 0.01833
// (reference_data.md §4.2). m' is given to four figures, so G to about ±1e-3.
TEST(PublishedValue, SuboffStabilityMarginIsRoddys) {
  const Vehicle v = load_vehicle(test::vehicle_path("suboff"));
  const auto s = stability_indices(v);
  EXPECT_NEAR(s.m_prime, 0.01833, 5e-6);
  EXPECT_NEAR(s.gv, -1.162874, 1.5e-3);
}

TEST(Datasets, RemusVariantDiffersOnlyInTheDisputedTerms) {
  const Vehicle a = load_vehicle(test::vehicle_path("remus100"));
  const Vehicle b = load_vehicle(test::vehicle_path("remus100_appendix_b"));
  const std::set<std::string> disputed = {"YVABV", "KPABP", "KPDOT", "MQABQ", "NRABR"};
  for (int i = 0; i < term_count(); ++i) {
    const std::string n(term_table()[i].name);
    if (disputed.count(n))
      EXPECT_NE(a.prime[i], b.prime[i]) << n;
    else
      EXPECT_EQ(a.prime[i], b.prime[i]) << n;
  }
  EXPECT_NEAR(b.coefficient("YVABV"), -1310.0, 1e-6);  // back to Prestero's SI value
  EXPECT_NEAR(a.coefficient("MQABQ"), -9.40, 1e-8);
}

TEST(Datasets, NpsAuv2PerPlaneSplitsSumToThePublishedValues) {
  const Vehicle v = load_vehicle(test::vehicle_path("nps_auv2"));
  EXPECT_DOUBLE_EQ(v.prime_of("ZDSS") + v.prime_of("ZDSP"), -7.3e-2);
  EXPECT_DOUBLE_EQ(v.prime_of("MDSS") + v.prime_of("MDSP"), -4.1e-2);
  EXPECT_DOUBLE_EQ(v.prime_of("ZDB"), 2 * -1.3e-2);
}

// Open-water table: thrust from the β-form equals ρ n² D⁴ K_T at every node (spec §5.2 test).
TEST(Propeller, BetaFormReproducesKtAtEveryNode) {
  const Vehicle v = load_vehicle(test::vehicle_path("uuv_representative"));
  const auto& p = v.propulsion.rihsim;
  const double D = p.diameter, n = 3.0;
  for (size_t i = 0; i < p.table_j.size(); ++i) {
    const double j = p.table_j[i];
    const double jb = (std::signbit(j) ? -1.0 : 1.0) / std::sqrt(1 + j * j);
    const double sgn_n = jb < 0 ? -1.0 : 1.0;
    const double nn = sgn_n * n;
    const double va = std::abs(j) * std::abs(nn) * D;  // V_a >= 0 with J = V_a/(nD)
    const double S = va * va + nn * nn * D * D;
    const double t = 1.9905 * D * D * S * p.ktt(jb);
    EXPECT_NEAR(t, 1.9905 * nn * nn * std::pow(D, 4) * p.table_kt[i], 1e-9 * std::abs(t) + 1e-9);
  }
}

}  // namespace
}  // namespace subsim
