// SPDX-License-Identifier: BSD-3-Clause
// CVODES as a second integrator (SUNDIALS 6.4): RK4 converges to it at fourth order, the two
// agree at small steps, the flips of a zig-zag happen at the same times, and the forward
// sensitivities agree with Jets through RK4 and with finite differences.
#include "verification/cvodes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "io/maneuver_io.h"
#include "model/jets.h"
#include "test_util.h"
#include "verification/verify.h"

namespace subsim {
namespace {

double pos_err(const Trajectory<double>& a, const Trajectory<double>& b) {
  double e = 0;
  for (Column c : {cX, cY, cZ}) e = std::max(e, max_difference(a, b, c));
  return e;
}

struct Case {
  Vehicle v;
  Maneuver m;
  SimSettings s;
};
Case make_case(const std::string& veh, const std::string& man, double duration, ModelKind model = ModelKind::Revised) {
  Case x{load_vehicle(test::vehicle_path(veh)), {}, {}};
  x.m = load_maneuver(test::maneuver_path(man), x.v);
  x.s.duration = duration;
  x.s.model = model;
  return x;
}

Trajectory<double> reference(const Case& x) {
  CvodesSettings cs;
  cs.bdf = false, cs.rtol = 1e-13, cs.atol = 1e-15;
  return simulate_cvodes(x.v, x.m, x.s, cs);
}

// Observed order from successive halvings; pairs before `first_judged` are printed only (the
// coarsest steps are not yet in the asymptotic range when the run has zig-zag flips).
void expect_order_four(const Case& x, size_t first_judged = 1) {
  const auto ref = reference(x);
  std::vector<double> e;
  for (double dt : {0.1, 0.05, 0.025}) {
    SimSettings s = x.s;
    s.dt = dt;
    e.push_back(pos_err(simulate(x.v, x.m, s), ref));
  }
  for (size_t i = 1; i < e.size(); ++i) {
    const double p = std::log2(e[i - 1] / e[i]);
    std::printf("  error %.3e -> %.3e: order %.3f\n", e[i - 1], e[i], p);
    if (i >= first_judged) {
      EXPECT_NEAR(p, 4.0, 0.2);
    }
  }
}

TEST(Rk4AgainstCvodes, FourthOrderOnTheNpsTurningCircle) {
  expect_order_four(make_case("nps_auv2", "turning_circle", 60.0));
}

TEST(Rk4AgainstCvodes, FourthOrderThroughZigzagFlips) { expect_order_four(make_case("nps_auv2", "zigzag20", 40.0), 2); }

// At Δt = 0.0125 s RK4's own error (9e-12 m here) is far below the BDF solver's: the two agree
// to the BDF tolerance's accuracy, 1.6e-8 m over 60 s (tolerance 5e-8 m).
TEST(Rk4AgainstCvodes, AgreeAtSmallSteps) {
  const Case x = make_case("nps_auv2", "turning_circle", 60.0);
  SimSettings s = x.s;
  s.dt = 0.0125;
  CvodesSettings cs;
  cs.rtol = 1e-10, cs.atol = 1e-12;
  const auto a = simulate(x.v, x.m, s), b = simulate_cvodes(x.v, x.m, x.s, cs);
  EXPECT_LT(pos_err(a, b), 5e-8);
  EXPECT_LT(max_difference(a, b, cPsi), 1e-6);  // deg
  EXPECT_LT(max_difference(a, b, cU), 1e-8);
}

// The augmented model (tables, blending, race) on the representative UUV: the right-hand side is
// only piecewise smooth, so the agreement is looser, but still far below a millimetre.
TEST(Rk4AgainstCvodes, AgreeOnTheAugmentedBuoyantRise) {
  const Case x = make_case("uuv_representative", "buoyant_rise", 60.0, ModelKind::Augmented);
  SimSettings s = x.s;
  s.dt = 0.0125;
  CvodesSettings cs;
  cs.rtol = 1e-10, cs.atol = 1e-12;
  const auto a = simulate(x.v, x.m, s), b = simulate_cvodes(x.v, x.m, x.s, cs);
  EXPECT_LT(pos_err(a, b), 1e-5);                 // ft, on 110 ft of rise
  EXPECT_LT(max_difference(a, b, cTheta), 5e-5);  // deg
}

TEST(Rk4AgainstCvodes, ZigzagFlipsHappenAtTheSameTimes) {
  const Case x = make_case("nps_auv2", "zigzag20", 120.0);
  CvodesSettings cs;
  cs.rtol = 1e-10, cs.atol = 1e-12;
  const auto a = simulate(x.v, x.m, x.s), b = simulate_cvodes(x.v, x.m, x.s, cs);
  ASSERT_GE(a.event_times.size(), 5u);
  ASSERT_EQ(a.event_times.size(), b.event_times.size());
  for (size_t i = 0; i < a.event_times.size(); ++i)
    EXPECT_NEAR(a.event_times[i], b.event_times[i], 1e-6) << "flip " << i;
}

// The vertical zig-zag's flips, located on the pitch: RK4 comes to CVODES's root times as the
// step is halved (not at fourth order: the |w|w and crossflow terms are only C¹ where w changes
// sign, which it does at every flip).
TEST(Rk4AgainstCvodes, VerticalZigzagFlipsHappenAtTheSameTimes) {
  for (const char* vehicle : {"nps_auv2", "suboff"}) {
    const Case x = make_case(vehicle, "vertical_zigzag10", 120.0);
    CvodesSettings cs;
    cs.rtol = 1e-11, cs.atol = 1e-13;
    const auto b = simulate_cvodes(x.v, x.m, x.s, cs);
    double err[2] = {0, 0};
    for (int k = 0; k < 2; ++k) {
      SimSettings s = x.s;
      s.dt = 0.05 / (1 << k);
      const auto a = simulate(x.v, x.m, s);
      ASSERT_GE(a.event_times.size(), 5u) << vehicle;
      ASSERT_EQ(a.event_times.size(), b.event_times.size()) << vehicle;
      for (size_t i = 0; i < a.event_times.size(); ++i)
        err[k] = std::max(err[k], std::abs(a.event_times[i] - b.event_times[i]));
      if (k == 1) {
        EXPECT_LT(max_difference(a, b, cZ), 1e-5) << vehicle;
      }
    }
    std::printf("%s vertical zig-zag: flip times RK4 - CVODES %.3g s (dt 0.05), %.3g s (dt 0.025)\n", vehicle, err[0],
                err[1]);
    EXPECT_LT(err[1], 5e-7) << vehicle;
    EXPECT_LT(err[1], err[0]) << vehicle;
  }
}

// Forward sensitivities (CVodeSensInit, error control on) against Jets through RK4 and central
// differences, including the event-time jump at the zig-zag flips.
TEST(Sensitivities, CvodesJetsAndFiniteDifferencesAgree) {
  const Case x = make_case("nps_auv2", "zigzag20", 40.0);
  SimSettings s = x.s;
  s.dt = 0.0125;
  const std::vector<std::string> names = {"NDR", "YVU", "NRU", "XUDOT"};
  std::vector<int> ids;
  for (const auto& n : names) ids.push_back(term_id_or_die(n));
  CvodesSettings cs;
  cs.rtol = 1e-9, cs.atol = 1e-11;
  StateSensitivities sens;
  simulate_cvodes(x.v, x.m, s, cs, nullptr, &ids, &sens);
  for (size_t k = 0; k < ids.size(); ++k) {
    using J1 = ceres::Jet<double, 1>;
    std::vector<J1> coef = coefficients_as<J1>(x.v);
    coef[ids[k]].v[0] = 1.0;
    const auto jt = simulate<J1>(x.v, x.m, s, coef);
    const double h = 1e-6 * std::abs(x.v.dimensional[ids[k]]);
    std::vector<double> cp = x.v.dimensional, cm = x.v.dimensional;
    cp[ids[k]] += h, cm[ids[k]] -= h;
    const auto tp = simulate<double>(x.v, x.m, s, cp), tm = simulate<double>(x.v, x.m, s, cm);
    double scale = 0, jf = 0, cf = 0;
    for (size_t r = 0; r < tp.rows.size(); ++r)
      for (auto [col, st] : std::vector<std::pair<Column, int>>{{cX, kXe}, {cY, kYe}, {cU, kU}, {cV, kV}}) {
        const double fd = (tp.rows[r][col] - tm.rows[r][col]) / (2 * h);
        scale = std::max(scale, std::abs(fd));
        jf = std::max(jf, std::abs(jt.rows[r][col].v[0] - fd));
        cf = std::max(cf, std::abs(sens.ds[r][k][st] - fd));
      }
    EXPECT_LT(jf / scale, 1e-6) << names[k] << ": Jets against finite differences";
    EXPECT_LT(cf / scale, 2e-5) << names[k] << ": CVODES against finite differences";
  }
}

// One SUNDIALS context per solve: solves in parallel threads give the serial results exactly.
TEST(Threads, ParallelSolvesAreIndependent) {
  const Case x = make_case("nps_auv2", "zigzag20", 60.0);
  const Case y = make_case("uuv_representative", "turn15", 60.0, ModelKind::Augmented);
  CvodesSettings cs;
  const auto sx = simulate_cvodes(x.v, x.m, x.s, cs), sy = simulate_cvodes(y.v, y.m, y.s, cs);
  Trajectory<double> px, py;
  std::thread t1([&] { px = simulate_cvodes(x.v, x.m, x.s, cs); });
  std::thread t2([&] { py = simulate_cvodes(y.v, y.m, y.s, cs); });
  t1.join();
  t2.join();
  ASSERT_EQ(px.rows.size(), sx.rows.size());
  for (size_t i = 0; i < px.rows.size(); ++i)
    for (int c = 0; c < kColumnCount; ++c) ASSERT_EQ(px.rows[i][c], sx.rows[i][c]);
  for (size_t i = 0; i < py.rows.size(); ++i)
    for (int c = 0; c < kColumnCount; ++c) ASSERT_EQ(py.rows[i][c], sy.rows[i][c]);
}

TEST(Cvodes, RefusesTheListingMode) {
  Case x = make_case("nps_auv2", "turning_circle", 10.0);
  x.s.mode = Mode::Listing;
  EXPECT_THROW(simulate_cvodes(x.v, x.m, x.s, CvodesSettings{}), std::invalid_argument);
}

}  // namespace
}  // namespace subsim
