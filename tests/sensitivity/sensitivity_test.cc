// SPDX-License-Identifier: BSD-3-Clause
// Sensitivity methods against known answers: Sobol and Morris on functions with closed-form
// indices, the metrics on trajectories with closed-form values, `local` against central
// differences through the simulator, rankings known by construction, thread-count independence,
// and failed runs reported with their parameter values.
#include "sensitivity/sensitivity.h"

#include <gtest/gtest.h>

#include <cmath>

#include "datasets/catalog.h"
#include "io/input.h"
#include "io/maneuver_io.h"
#include "io/vehicle_io.h"
#include "model/maneuver.h"
#include "sensitivity/config.h"

namespace subsim {
namespace {

// ---- the global methods on analytic functions

// Ishigami (a = 7, b = 0.1) on [−π, π]³. Closed-form indices (Sobol' & Levitan 1999; Saltelli
// et al. 2008, §4.4): V = a²/8 + b π⁴/5 + b² π⁸/18 + 1/2, V1 = (1 + b π⁴/5)²/2, V2 = a²/8,
// V13 = b² π⁸ (1/18 − 1/50).
struct Ishigami {
  double a = 7, b = 0.1;
  std::vector<double> operator()(const std::vector<double>& u) const {
    const double x1 = -M_PI + 2 * M_PI * u[0], x2 = -M_PI + 2 * M_PI * u[1], x3 = -M_PI + 2 * M_PI * u[2];
    return {std::sin(x1) + a * std::sin(x2) * std::sin(x2) + b * std::pow(x3, 4) * std::sin(x1)};
  }
  double V() const { return a * a / 8 + b * std::pow(M_PI, 4) / 5 + b * b * std::pow(M_PI, 8) / 18 + 0.5; }
  double V1() const { return 0.5 * std::pow(1 + b * std::pow(M_PI, 4) / 5, 2); }
  double V2() const { return a * a / 8; }
  double V13() const { return b * b * std::pow(M_PI, 8) * (1.0 / 18 - 1.0 / 50); }
};

std::vector<double> outputs(const Evaluations& ev, size_t k = 0) {
  std::vector<double> y;
  for (const auto& r : ev.y) y.push_back(r[k]);
  return y;
}

TEST(Sobol, IshigamiIndicesInsideTheirIntervals) {
  const Ishigami f;
  const auto d = saltelli_design(3, 4096);
  const auto ev = evaluate_all(f, d.points, 1, 2);
  const auto s = sobol_indices(d, outputs(ev), 500, 7);
  const double V = f.V();
  const double s1[3] = {f.V1() / V, f.V2() / V, 0.0};
  const double st[3] = {(f.V1() + f.V13()) / V, f.V2() / V, f.V13() / V};
  for (int i = 0; i < 3; ++i) {
    std::printf("x%d: S1 %.4f [%.4f, %.4f] (exact %.4f)  ST %.4f [%.4f, %.4f] (exact %.4f)\n", i + 1, s.s1[i],
                s.s1_lo[i], s.s1_hi[i], s1[i], s.st[i], s.st_lo[i], s.st_hi[i], st[i]);
    EXPECT_LE(s.s1_lo[i], s1[i]);
    EXPECT_GE(s.s1_hi[i], s1[i]);
    EXPECT_LE(s.st_lo[i], st[i]);
    EXPECT_GE(s.st_hi[i], st[i]);
    // The intervals are informative, not so wide that any value passes.
    EXPECT_LT(s.s1_hi[i] - s.s1_lo[i], 0.12);
    EXPECT_LT(s.st_hi[i] - s.st_lo[i], 0.12);
  }
  EXPECT_NEAR(s.variance, V, 0.03 * V);
  EXPECT_TRUE(s.converged);
}

// Randomised replicates: another seed gives another, independent estimate; over 50 seeds the
// 95 % intervals from 8 replicates of 128 samples cover Ishigami's exact indices about 95 % of the
// time, and their half-width matches the estimates' actual spread across seeds (the bootstrap of
// a single unscrambled sequence was 20–50× too wide).
TEST(Sobol, ReplicateIntervalsCoverIshigamisIndices) {
  const Ishigami f;
  const double V = f.V();
  const double exact[6] = {f.V1() / V, f.V2() / V, 0.0, (f.V1() + f.V13()) / V, f.V2() / V, f.V13() / V};
  int covered = 0, total = 0;
  double est_sum[6] = {}, est_sq[6] = {}, half_sum[6] = {};
  const int seeds = 50;
  std::vector<double> first;
  for (int seed = 1; seed <= seeds; ++seed) {
    const auto d = saltelli_design(3, 1024, 8, static_cast<uint64_t>(seed));
    const auto s = sobol_indices(d, outputs(evaluate_all(f, d.points, 1, 2)), 0, 1);
    for (int i = 0; i < 6; ++i) {
      const double e = i < 3 ? s.s1[i] : s.st[i - 3];
      const double lo = i < 3 ? s.s1_lo[i] : s.st_lo[i - 3], hi = i < 3 ? s.s1_hi[i] : s.st_hi[i - 3];
      covered += lo <= exact[i] && exact[i] <= hi;
      ++total;
      est_sum[i] += e, est_sq[i] += e * e, half_sum[i] += 0.5 * (hi - lo);
    }
    if (seed == 1) first = s.s1;
    if (seed == 2) {
      EXPECT_NE(first, s.s1);  // a different seed is a different replicate set
    }
  }
  const double coverage = double(covered) / total;
  std::printf("coverage of the 95 %% intervals over %d seeds: %.3f\n", seeds, coverage);
  EXPECT_GE(coverage, 0.88);
  EXPECT_LE(coverage, 1.0);
  for (int i = 0; i < 6; ++i) {
    const double m = est_sum[i] / seeds, sd = std::sqrt(std::max(0.0, est_sq[i] / seeds - m * m));
    const double half = half_sum[i] / seeds;
    std::printf("index %d: mean %.4f (exact %.4f), spread over seeds %.4f, mean half-width / 1.96 %.4f\n", i, m,
                exact[i], sd, half / 1.96);
    if (sd > 1e-6) {
      EXPECT_LT(half / 1.96, 2.5 * sd) << i;  // not much wider than the real error
    }
  }
}

TEST(Sobol, LinearModelIndicesAreTheSquaredCoefficientShares) {
  // y = Σ a_i x_i with x_i uniform: S1_i = ST_i = a_i² / Σ a_j².
  const std::vector<double> a = {4, 2, 1, 0.5, 0};
  const UnitModel f = [&](const std::vector<double>& x) {
    double y = 0;
    for (size_t i = 0; i < a.size(); ++i) y += a[i] * x[i];
    return std::vector<double>{y};
  };
  const auto d = saltelli_design(5, 1024);
  const auto s = sobol_indices(d, outputs(evaluate_all(f, d.points, 1, 1)), 300, 3);
  double sum = 0;
  for (double v : a) sum += v * v;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(s.s1[i], a[i] * a[i] / sum, 0.02) << i;
    EXPECT_NEAR(s.st[i], a[i] * a[i] / sum, 0.02) << i;
    EXPECT_LE(s.st_lo[i] - 1e-12, a[i] * a[i] / sum);
    EXPECT_GE(s.st_hi[i] + 1e-12, a[i] * a[i] / sum);
  }
  EXPECT_EQ(s.st[4], 0.0);  // a factor the model ignores has exactly no total effect
}

TEST(Sobol, NotConvergedIsReportedForTooFewSamples) {
  const Ishigami f;
  const auto d = saltelli_design(3, 8);
  const auto s = sobol_indices(d, outputs(evaluate_all(f, d.points, 1, 1)), 200, 1);
  EXPECT_FALSE(s.converged) << "max ΔST " << s.max_change_st;
}

TEST(Morris, LinearModelEffectsAreExact) {
  const std::vector<double> a = {3, -2, 0.5, 0};
  const UnitModel f = [&](const std::vector<double>& x) {
    double y = 0;
    for (size_t i = 0; i < a.size(); ++i) y += a[i] * x[i];
    return std::vector<double>{y};
  };
  const auto d = morris_design(4, 12, 4, 5);
  EXPECT_EQ(d.points.size(), 12u * 5u);
  const auto m = morris_indices(d, outputs(evaluate_all(f, d.points, 1, 2)), 200, 1);
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(m.mu_star[i], std::abs(a[i]), 1e-12);
    EXPECT_NEAR(m.mu[i], a[i], 1e-12);
    EXPECT_NEAR(m.sigma[i], 0.0, 1e-12);
    EXPECT_EQ(m.effects[i], 12);
  }
}

TEST(Morris, InteractionShowsAsSigma) {
  // y = x1 x2 + x3: x3 is additive (σ = 0, μ* = 1); x1 and x2 interact (σ > 0, μ* = E|x_other|).
  const UnitModel f = [](const std::vector<double>& x) { return std::vector<double>{x[0] * x[1] + x[2]}; };
  const auto d = morris_design(3, 40, 4, 9);
  const auto m = morris_indices(d, outputs(evaluate_all(f, d.points, 1, 1)), 200, 1);
  EXPECT_NEAR(m.mu_star[2], 1.0, 1e-12);
  EXPECT_NEAR(m.sigma[2], 0.0, 1e-12);
  EXPECT_GT(m.sigma[0], 0.1);
  EXPECT_GT(m.sigma[1], 0.1);
  // Each lies within its interval.
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(m.mu_star_lo[i], m.mu_star[i] + 1e-15);
    EXPECT_GE(m.mu_star_hi[i], m.mu_star[i] - 1e-15);
  }
}

TEST(Morris, DesignStaysOnTheGridInsideTheCube) {
  const auto d = morris_design(6, 20, 6, 11);
  for (const auto& p : d.points)
    for (double x : p) {
      EXPECT_GE(x, -1e-12);
      EXPECT_LE(x, 1 + 1e-12);
      const double lv = x * 5;
      EXPECT_NEAR(lv, std::round(lv), 1e-9);
    }
  for (double s : d.step) EXPECT_NEAR(std::abs(s), 0.6, 1e-12);  // Δ = p / (2 (p − 1))
}

TEST(Parallel, SameResultsForAnyThreadCount) {
  const Ishigami f;
  const auto d = saltelli_design(3, 256);
  const auto a = outputs(evaluate_all(f, d.points, 1, 1)), b = outputs(evaluate_all(f, d.points, 1, 2)),
             c = outputs(evaluate_all(f, d.points, 1, 7));
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, c);
}

TEST(Parallel, ExceptionsMarkFailedRunsNotCrashes) {
  const UnitModel f = [](const std::vector<double>& x) -> std::vector<double> {
    if (x[0] > 0.5) throw DivergenceError(1.0, "runaway");
    return {x[0]};
  };
  const auto d = saltelli_design(2, 16);
  const auto ev = evaluate_all(f, d.points, 1, 2);
  size_t failed = 0;
  for (size_t i = 0; i < ev.y.size(); ++i) {
    EXPECT_EQ(!ev.failure[i].empty(), d.points[i][0] > 0.5);
    if (!ev.failure[i].empty()) {
      ++failed;
      EXPECT_TRUE(std::isnan(ev.y[i][0]));
    }
  }
  EXPECT_GT(failed, 0u);
}

// ---- metrics on trajectories with closed-form values

Trajectory<double> empty_trajectory(size_t n) {
  Trajectory<double> tr;
  tr.rows.assign(n, {});
  return tr;
}

TEST(Metrics, CircleGivesItsGeometry) {
  const double R = 100, w = 2.0;  // radius, deg/s
  const double L = 10, dt = 0.1;
  auto tr = empty_trajectory(2001);
  for (size_t i = 0; i < tr.rows.size(); ++i) {
    auto& r = tr.rows[i];
    const double t = i * dt, a = w * t * M_PI / 180;
    r[cT] = t, r[cX] = R * std::sin(a), r[cY] = R * (1 - std::cos(a));
    r[cPsi] = std::remainder(w * t, 360.0);
    r[cR] = w, r[cSpeed] = R * w * M_PI / 180, r[cU] = r[cSpeed];
  }
  MetricContext c;
  c.length = L;
  EXPECT_NEAR(compute_metric(tr, Metric::Advance, c), R / L, 2e-4);
  EXPECT_NEAR(compute_metric(tr, Metric::Transfer, c), R / L, 2e-4);
  EXPECT_NEAR(compute_metric(tr, Metric::TacticalDiameter, c), 2 * R / L, 2e-4);
  EXPECT_NEAR(compute_metric(tr, Metric::TurningDiameter, c), 2 * R / L, 1e-9);
  EXPECT_NEAR(compute_metric(tr, Metric::TurnRate, c), w, 1e-12);
  EXPECT_NEAR(compute_metric(tr, Metric::SpeedLoss, c), 0.0, 1e-12);
  // The same circle turned the other way: the same positive geometry.
  for (auto& r : tr.rows) r[cY] = -r[cY], r[cPsi] = -r[cPsi], r[cR] = -r[cR];
  EXPECT_NEAR(compute_metric(tr, Metric::Transfer, c), R / L, 2e-4);
  EXPECT_NEAR(compute_metric(tr, Metric::TacticalDiameter, c), 2 * R / L, 2e-4);
}

// The execute point is the state at the event time, also between output rows: a straight run
// along x at U, the execute at t_e = 5.25 s, the turn (a circle of radius R) from t_s = 6 s, as a
// rudder ramp would start it. From the execute point the advance is R + U (t_s − t_e), the
// transfer R; taking the row before the execute (t = 5.0 s) would add U·0.25 s to the advance.
TEST(Metrics, ExecutePointBetweenRows) {
  const double R = 100, U = 5, te = 5.25, ts = 6.0, L = 10, dt = 0.5;
  const double w = U / R;  // rad/s
  auto tr = empty_trajectory(201);
  for (size_t i = 0; i < tr.rows.size(); ++i) {
    auto& r = tr.rows[i];
    const double t = i * dt, a = t > ts ? w * (t - ts) : 0.0;
    r[cT] = t;
    r[cX] = t <= ts ? U * t : U * ts + R * std::sin(a);
    r[cY] = t <= ts ? 0.0 : R * (1 - std::cos(a));
    r[cPsi] = a * 180 / M_PI;
    r[cU] = r[cSpeed] = U;
  }
  MetricContext c;
  c.length = L, c.event_time = te;
  const double adv = (R + U * (ts - te)) / L;
  EXPECT_NEAR(compute_metric(tr, Metric::Advance, c), adv, 1e-4 * adv);
  EXPECT_NEAR(compute_metric(tr, Metric::Transfer, c), R / L, 1e-4 * R / L);
  EXPECT_NEAR(compute_metric(tr, Metric::TacticalDiameter, c), 2 * R / L, 1e-4 * R / L);
}

// Metrics do not depend on the output interval: with the rows' derivatives (cubic Hermite) the
// turning-circle metrics at output_dt 0.5 and 0.05 agree to 1e-4, and so do their exact (Jet)
// derivatives (`local`); and the turning diameter is the horizontal track's: on the climbing,
// heeled turn of uuv_representative it equals the east-west extent of the track over one full
// circle of the steady turn.
TEST(Metrics, IndependentOfTheOutputInterval) {
  const Vehicle v = load_vehicle(resolve_vehicle("nps_auv2"));
  Maneuver m = load_maneuver(resolve_maneuver("turning_circle"), v);
  m.duration = 100;
  SensSettings s;
  s.method = SensMethod::Local;
  s.params = {"NRU", "YVU"};
  s.metrics = {"advance", "transfer", "tactical_diameter", "turning_diameter"};
  m.output_dt = 0.5;
  const SensResult coarse = run_sensitivity(v, m, s);
  m.output_dt = 0.05;
  const SensResult fine = run_sensitivity(v, m, s);
  for (size_t k = 0; k < s.metrics.size(); ++k) {
    std::printf("%-18s %.7g (output_dt 0.5) %.7g (0.05); d/d ln NRU %.7g %.7g\n", s.metrics[k].c_str(),
                coarse.nominal[k], fine.nominal[k], coarse.local[k][0], fine.local[k][0]);
    EXPECT_NEAR(coarse.nominal[k], fine.nominal[k], 1e-4 * std::abs(fine.nominal[k])) << s.metrics[k];
    for (size_t p = 0; p < s.params.size(); ++p)
      EXPECT_NEAR(coarse.local[k][p], fine.local[k][p], 1e-4 * std::abs(fine.local[k][p]) + 1e-6)
          << s.metrics[k] << " / " << s.params[p];
  }

  const Vehicle uuv = load_vehicle(resolve_vehicle("uuv_representative"));
  Maneuver t = load_maneuver(resolve_maneuver("turning_circle"), uuv);
  t.output_dt = 0.05;
  const auto tr = simulate(uuv, t, SimSettings{});
  MetricContext c = metric_context(uuv, t);
  const double d = compute_metric(tr, Metric::TurningDiameter, c) * uuv.length;
  // One full circle before the end: from the last time the heading was 360° short of the end.
  const double psi_end = tr.rows.back()[cPsi];
  double lo = 1e300, hi = -1e300;
  for (const auto& r : tr.rows)
    if (std::abs(psi_end - r[cPsi]) <= 360.0) lo = std::min(lo, r[cY]), hi = std::max(hi, r[cY]);
  std::printf("uuv_representative turning circle: turning_diameter %.4f ft, track extent %.4f ft\n", d, hi - lo);
  EXPECT_NEAR(d, hi - lo, 2e-3 * d);
}

TEST(Metrics, SinusoidalZigZag) {
  const double A = 25, H = 20, T = 30, dt = 0.05;
  auto tr = empty_trajectory(2401);
  for (size_t i = 0; i < tr.rows.size(); ++i) {
    const double t = i * dt;
    tr.rows[i][cT] = t, tr.rows[i][cPsi] = A * std::sin(2 * M_PI * t / T);
  }
  MetricContext c;
  c.zigzag_check = H;
  const double t1 = std::asin(H / A) * T / (2 * M_PI);
  EXPECT_NEAR(compute_metric(tr, Metric::FirstExecuteTime, c), t1, 1e-4);
  EXPECT_NEAR(compute_metric(tr, Metric::Overshoot1, c), A - H, 1e-5);
  EXPECT_NEAR(compute_metric(tr, Metric::Overshoot2, c), A - H, 1e-5);
  EXPECT_NEAR(compute_metric(tr, Metric::Period, c), T, 1e-4);
}

// A vertical zig-zag whose pitch is A sin(2πt/T) and whose depth is the integral of −U sin θ
// (small angles, no angle of attack): z = z0 + U·A·T/(2π)·(cos(2πt/T) − 1)·(π/180).
TEST(Metrics, SinusoidalVerticalZigZag) {
  const double A = 14, H = 10, T = 24, dt = 0.05, U = 1.5, L = 5;
  auto tr = empty_trajectory(2401);
  const double w = 2 * M_PI / T;
  for (size_t i = 0; i < tr.rows.size(); ++i) {
    const double t = i * dt;
    tr.rows[i][cT] = t, tr.rows[i][cTheta] = A * std::sin(w * t);
    tr.rows[i][cZ] = 50 + U * A * (M_PI / 180) / w * (std::cos(w * t) - 1);
  }
  MetricContext c;
  c.zigzag_check = H, c.zigzag_vertical = true, c.length = L;
  const double t1 = std::asin(H / A) / w;
  EXPECT_NEAR(compute_metric(tr, Metric::FirstExecuteTime, c), t1, 1e-4);
  EXPECT_NEAR(compute_metric(tr, Metric::PitchOvershoot1, c), A - H, 1e-5);
  EXPECT_NEAR(compute_metric(tr, Metric::PitchOvershoot2, c), A - H, 1e-5);
  EXPECT_NEAR(compute_metric(tr, Metric::Period, c), T, 1e-4);
  // From the first check (θ = +H, rising) the depth falls until θ returns to 0 at T/2.
  const double z_check = U * A * (M_PI / 180) / w * (std::cos(w * t1) - 1), z_top = U * A * (M_PI / 180) / w * (-2);
  // Without rates the depth at the check is interpolated linearly between rows: an error of
  // up to dt²/8·|z''|/L ≈ 6e-6 here.
  EXPECT_NEAR(compute_metric(tr, Metric::DepthOvershoot1, c), (z_check - z_top) / L, 2e-5);
  // The heading overshoots are not a vertical zig-zag's metrics.
  EXPECT_TRUE(std::isnan(compute_metric(tr, Metric::Overshoot1, c)));
}

TEST(Metrics, UniformDecelerationStops) {
  const double U0 = 5, a = 0.25, dt = 0.1, L = 2;  // stops after 20 s, 50 units along
  auto tr = empty_trajectory(401);
  for (size_t i = 0; i < tr.rows.size(); ++i) {
    const double t = i * dt;
    auto& r = tr.rows[i];
    r[cT] = t, r[cU] = U0 - a * t, r[cX] = U0 * t - a * t * t / 2, r[cY] = 0.01 * t * t, r[cPsi] = 0.5 * t;
  }
  MetricContext c;
  c.length = L;
  EXPECT_NEAR(compute_metric(tr, Metric::StoppingTime, c), U0 / a, 1e-9);
  EXPECT_NEAR(compute_metric(tr, Metric::StoppingDistance, c), U0 * U0 / (2 * a) / L, 1e-3);
  EXPECT_NEAR(compute_metric(tr, Metric::OffTrack, c), 0.01 * 400 / L, 1e-3);
  EXPECT_NEAR(compute_metric(tr, Metric::HeadingChange, c), 10.0, 1e-9);
  c.event_time = 5;  // measured from the first rpm change
  EXPECT_NEAR(compute_metric(tr, Metric::StoppingTime, c), U0 / a - 5, 1e-9);
}

TEST(Metrics, RiseAndPitchPeak) {
  const double dt = 0.5, L = 10;
  auto tr = empty_trajectory(121);
  for (size_t i = 0; i < tr.rows.size(); ++i) {
    const double t = i * dt;
    auto& r = tr.rows[i];
    r[cT] = t, r[cZ] = 200 - 0.1 * t * t, r[cTheta] = 30 * std::sin(M_PI * t / 60.3), r[cAlpha] = -r[cTheta];
  }
  MetricContext c;
  c.length = L;
  EXPECT_NEAR(compute_metric(tr, Metric::TimeToDepthChange, c), 10.0, 0.01);  // 0.1 t² = 10
  EXPECT_NEAR(compute_metric(tr, Metric::PitchMax, c), 30.0, 1e-3);           // the peak falls between rows
  EXPECT_NEAR(compute_metric(tr, Metric::AlphaMax, c), 30.0, 1e-3);           // unsigned
}

// A first-order depth change z = 30 + 10 (1 − e^{−(t−5)/8}) from t = 5 s: 90 % of the final change
// (which is 10 (1 − e^{−115/8})) at t − 5 = −8 ln(1 − 0.9 (1 − e^{−115/8})); and a roll
// oscillation whose largest magnitude is negative, between rows.
TEST(Metrics, DepthTimeTo90PercentAndRollPeak) {
  const double dt = 0.5;
  auto tr = empty_trajectory(241);
  for (size_t i = 0; i < tr.rows.size(); ++i) {
    const double t = i * dt;
    auto& r = tr.rows[i];
    r[cT] = t, r[cZ] = t < 5 ? 30.0 : 30 + 10 * (1 - std::exp(-(t - 5) / 8));
    r[cPhi] = -12 * std::sin(M_PI * t / 40.3) * std::exp(-t / 200) + 3 * std::sin(M_PI * t / 12.1);
  }
  MetricContext c;
  c.length = 5;
  c.event_time = 5;
  const double want = -8 * std::log(1 - 0.9 * (1 - std::exp(-115.0 / 8)));
  // Linear between rows (no rates here): within h² |z″| / (8 |ż|) = 0.25 / 64 s of the crossing.
  EXPECT_NEAR(compute_metric(tr, Metric::DepthTime90, c), want, 0.25 / 64);
  double lo = 0;
  for (int k = 0; k <= 1200000; ++k) {
    const double t = k * 1e-4;
    lo = std::min(lo, -12 * std::sin(M_PI * t / 40.3) * std::exp(-t / 200) + 3 * std::sin(M_PI * t / 12.1));
  }
  EXPECT_NEAR(compute_metric(tr, Metric::RollMax, c), lo, 2e-3);
}

// A heading change with an overshoot, ψ(τ) = 90 + 12 sin(τ/5) e^{−τ/15} − 90 e^{−τ/4} (τ = t − 10),
// which settles at 90°: its overshoot is the peak less the final heading and its 90 % time the
// first crossing of 90 % of the final heading, both found here on a 1e-4 s grid.
TEST(Metrics, HeadingOvershootAndTimeTo90Percent) {
  auto psi = [](double t) {
    const double tau = t - 10;
    return tau <= 0 ? 0.0 : 90 + 12 * std::sin(tau / 5) * std::exp(-tau / 15) - 90 * std::exp(-tau / 4);
  };
  auto tr = empty_trajectory(481);
  for (size_t i = 0; i < tr.rows.size(); ++i) tr.rows[i][cT] = i * 0.25, tr.rows[i][cPsi] = psi(i * 0.25);
  MetricContext c;
  c.event_time = 10;
  const double final_psi = psi(120);
  double peak = 0, t90 = NAN;
  for (int k = 0; k <= 1200000; ++k) {
    const double t = k * 1e-4, y = psi(t);
    peak = std::max(peak, y);
    if (std::isnan(t90) && y >= 0.9 * final_psi) t90 = t - 10;
  }
  EXPECT_NEAR(compute_metric(tr, Metric::HeadingOvershoot, c), peak - final_psi, 0.02);
  EXPECT_NEAR(compute_metric(tr, Metric::HeadingTime90, c), t90, 0.01);
}

TEST(Metrics, UndefinedIsNaN) {
  auto tr = empty_trajectory(100);
  for (size_t i = 0; i < tr.rows.size(); ++i) tr.rows[i][cT] = i, tr.rows[i][cU] = 1, tr.rows[i][cPsi] = 0.1 * i;
  MetricContext c;
  c.zigzag_check = 20;
  EXPECT_TRUE(std::isnan(compute_metric(tr, Metric::Advance, c)));       // never turns 90°
  EXPECT_TRUE(std::isnan(compute_metric(tr, Metric::StoppingTime, c)));  // never stops
  EXPECT_TRUE(std::isnan(compute_metric(tr, Metric::Overshoot1, c)));    // never reaches 20°
}

TEST(Metrics, KindsOfTheShippedManeuvers) {
  const Vehicle v = load_vehicle(resolve_vehicle("uuv_representative"));
  const std::pair<const char*, ManeuverKind> expect[] = {
      {"turning_circle", ManeuverKind::Turn},
      {"turn15", ManeuverKind::TurnReversal},
      {"zigzag10", ManeuverKind::ZigZag},
      {"zigzag20", ManeuverKind::ZigZag},
      {"depth_change", ManeuverKind::DepthChange},
      {"crashback", ManeuverKind::Crashback},
      {"buoyant_rise", ManeuverKind::Rise},
      {"heavy_sink", ManeuverKind::Sink},
      {"turning_circle_constant_depth", ManeuverKind::Turn},
      {"depth_change_autopilot", ManeuverKind::DepthChange},
      {"heading_change_autopilot", ManeuverKind::HeadingChange},
      {"emergency_rise", ManeuverKind::Rise},
      {"vertical_zigzag10", ManeuverKind::VerticalZigZag},
  };
  for (const auto& [name, kind] : expect) {
    const Maneuver m = load_maneuver(resolve_maneuver(name), v);
    EXPECT_EQ(maneuver_kind(m), kind) << name;
  }
  // The closed-loop maneuvers add what their autopilot is judged by.
  const Maneuver tc = load_maneuver(resolve_maneuver("turning_circle_constant_depth"), v);
  const auto mt = default_metrics(maneuver_kind(tc), tc);
  for (Metric x : {Metric::DepthChangeMax, Metric::PitchMax, Metric::RollMax, Metric::TacticalDiameter})
    EXPECT_NE(std::find(mt.begin(), mt.end(), x), mt.end()) << metric_table()[static_cast<int>(x)].name;
  const Maneuver dc = load_maneuver(resolve_maneuver("depth_change_autopilot"), v);
  const auto md = default_metrics(maneuver_kind(dc), dc);
  EXPECT_NE(std::find(md.begin(), md.end(), Metric::DepthTime90), md.end());
  EXPECT_NEAR(metric_context(v, dc).event_time, 10.0, 1e-12);
}

// ---- the study through the simulator

// `local` (Jets) against central differences in ln c from two one-at-a-time runs at ±1e-4 %.
SensResult expect_local_equals_central_differences(const Vehicle& v, const Maneuver& m, SensSettings s) {
  s.method = SensMethod::Local;
  const SensResult loc = run_sensitivity(v, m, s);
  s.method = SensMethod::Oat;
  s.percent = 1e-4;
  const SensResult fd = run_sensitivity(v, m, s);
  for (size_t k = 0; k < s.metrics.size(); ++k)
    for (size_t p = 0; p < s.params.size(); ++p) {
      const double d = (fd.oat[k][p].plus - fd.oat[k][p].minus) / 2e-6;
      EXPECT_NEAR(loc.local[k][p], d, 2e-5 * (std::abs(loc.nominal[k]) + 1e-3) + 1e-4 * std::abs(d))
          << s.metrics[k] << " / " << s.params[p];
    }
  return loc;
}

struct Study : ::testing::Test {
  Vehicle nps = load_vehicle(resolve_vehicle("nps_auv2"));
  Maneuver maneuver(const char* name, double duration = 0) {
    Maneuver m = load_maneuver(resolve_maneuver(name), nps);
    if (duration > 0) m.duration = duration;
    return m;
  }
};

TEST_F(Study, LocalEqualsCentralDifferences) {
  const Maneuver m = maneuver("turning_circle", 80);
  SensSettings s;
  s.params = {"YVU", "YRU", "NVU", "NRU", "NDR", "CDN"};
  s.metrics = {"advance", "transfer", "tactical_diameter", "turn_rate", "speed_loss"};
  expect_local_equals_central_differences(nps, m, s);
}

// The same in the augmented crashback, where the reversed race holds the rudder at its
// effective-angle limit (DELIMR, 0.43 rad): the limit and the race factors are differentiated
// through the clamp.
TEST(StudyAugmented, LocalEqualsCentralDifferencesThroughTheAngleLimit) {
  const Vehicle v = load_vehicle(resolve_vehicle("uuv_representative"));
  const Maneuver m = load_maneuver(resolve_maneuver("crashback"), v);
  SensSettings s;
  s.sim.model = ModelKind::Augmented;
  s.params = {"DELIMR", "KREV", "KFWD", "NDRE"};
  s.metrics = {"stopping_time", "heading_change", "off_track"};
  const SensResult loc = expect_local_equals_central_differences(v, m, s);
  EXPECT_NE(loc.local[1][0], 0.0);  // the limit acts in this maneuver
}

TEST_F(Study, RankingKnownByConstruction) {
  // A depth change moves both stern planes together and never the rudder or the bow planes, so:
  // the rudder and bow-plane force derivatives multiply a zero angle and change nothing; the
  // starboard and port stern-plane derivatives multiply equal angles and have equal effects.
  const Maneuver m = maneuver("depth_change", 40);
  SensSettings s;
  s.method = SensMethod::Oat;
  s.params = {"YDR", "NDR", "ZDSS", "ZDSP", "MDSS", "MDSP", "MQU"};
  s.metrics = {"depth_change_max", "pitch_max", "position_error"};
  const SensResult r = run_sensitivity(nps, m, s);
  for (size_t k = 0; k < s.metrics.size(); ++k) {
    EXPECT_EQ(r.oat[k][0].plus, 0.0);
    EXPECT_EQ(r.oat[k][1].minus, 0.0);
    EXPECT_NEAR(r.oat[k][4].plus, r.oat[k][5].plus, 1e-12 * std::abs(r.oat[k][4].plus) + 1e-15);
    EXPECT_NEAR(r.oat[k][2].minus, r.oat[k][3].minus, 1e-12 * std::abs(r.oat[k][2].minus) + 1e-15);
    const auto idx = ranking(r, k);
    // The two inert coefficients rank last (ties broken by name: NDR before YDR).
    EXPECT_EQ(r.params[idx[5]].name, "NDR");
    EXPECT_EQ(r.params[idx[6]].name, "YDR");
    EXPECT_GT(rank_value(r, k, idx[4]), 0.0);
  }
}

TEST_F(Study, DeterministicForAnyThreadCount) {
  const Maneuver m = maneuver("zigzag20", 60);
  SensSettings s;
  s.method = SensMethod::Morris;
  s.params = {"YVU", "NRU", "NDR", "YDR", "NVU"};
  s.trajectories = 6;
  s.threads = 1;
  const auto a = sensitivity_report_json(run_sensitivity(nps, m, s)).dump();
  s.threads = 2;
  const auto b = sensitivity_report_json(run_sensitivity(nps, m, s)).dump();
  EXPECT_EQ(a, b);
  s.method = SensMethod::Sobol;
  s.samples = 16;
  s.replicates = 4;
  s.threads = 1;
  const auto c = sensitivity_report_json(run_sensitivity(nps, m, s)).dump();
  s.threads = 3;
  const auto d = sensitivity_report_json(run_sensitivity(nps, m, s)).dump();
  EXPECT_EQ(c, d);
}

TEST_F(Study, DivergingRunsAreReportedWithTheirValues) {
  // Pitch damping made strongly destabilising over part of its range: some runs diverge.
  const Maneuver m = maneuver("depth_change", 90);
  SensSettings s;
  s.method = SensMethod::Morris;
  s.params = {"MQU", "ZWU"};
  s.bounds["MQU"] = {-0.02, 2.0};
  s.trajectories = 8;
  s.metrics = {"pitch_max"};
  Vehicle unchanged = nps;  // the passive mode's power limit would keep every run bounded
  unchanged.options.passive = false, unchanged.options.passive_set = true;
  const SensResult r = run_sensitivity(unchanged, m, s);
  ASSERT_FALSE(r.failures.empty());
  for (const auto& f : r.failures) {
    ASSERT_EQ(f.primes.size(), 2u);
    EXPECT_GT(f.primes[0], 0.0) << f.message;  // only the destabilised runs fail
    EXPECT_FALSE(f.message.empty());
  }
  const auto j = sensitivity_report_json(r);
  EXPECT_EQ(j["failed_runs"].get<size_t>(), r.failures.size());
  EXPECT_TRUE(j["failures"][0]["parameters"].contains("MQU"));
}

TEST_F(Study, BadSettingsAreClearErrors) {
  const Maneuver m = maneuver("turning_circle");
  SensSettings s;
  s.params = {"NOPE"};
  EXPECT_THROW(run_sensitivity(nps, m, s), InputError);
  s.params = {"YDRE3"};  // 0 on this vehicle: ±10 % is no range
  try {
    run_sensitivity(nps, m, s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("give it bounds"), std::string::npos) << e.what();
  }
  s.params = {"NRU"};
  s.metrics = {"overshoot1"};  // not defined on a turning circle
  EXPECT_THROW(run_sensitivity(nps, m, s), InputError);
}

}  // namespace
}  // namespace subsim
