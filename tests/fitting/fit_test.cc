// Coefficient identification: a noise-free twin experiment recovers the truth, Ceres's gradient
// checker accepts the trial residual block's Jacobian, a coefficient the data cannot see gets a
// huge σ, and the fitted vehicle file differs from the input only in the fitted values.
#include "fitting/fit.h"

#include <ceres/ceres.h>
#include <ceres/gradient_checker.h>
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "fitting/sensors.h"
#include "test_util.h"

namespace subsim {
namespace {

// Noise-free trials of the truth vehicle: every channel of interest at 2 Hz.
std::vector<FitTrial> noise_free_trials(const Vehicle& truth, double duration) {
  SensorModel s;
  for (Column c : {cX, cY, cZ, cPhi, cTheta, cPsi, cU, cV, cW, cP, cQ, cR}) s.channels.push_back({c, 2.0, 0, 0, 0});
  std::vector<FitTrial> out;
  for (const char* name : {"turning_circle", "zigzag20", "depth_change"}) {
    FitTrial t;
    t.name = name;
    t.maneuver = load_maneuver(test::maneuver_path(name), truth);
    t.maneuver.duration = duration;
    SimSettings ss;
    t.data = synthesize(truth, t.maneuver, ss, s, 1);
    out.push_back(std::move(t));
  }
  return out;
}

TEST(Fit, NoiseFreeTwinRecoversTheTruthFromPlusMinus30Percent) {
  const Vehicle truth = load_vehicle(test::vehicle_path("nps_auv2"));
  const auto trials = noise_free_trials(truth, 40.0);
  FitSettings s;
  const std::vector<std::pair<std::string, double>> start = {
      {"YVU", 1.3}, {"NRU", 0.7}, {"ZWU", 1.3}, {"MQU", 0.7}, {"NDR", 1.3}, {"MWU", 0.7}};
  for (const auto& [n, f] : start) {
    FreeCoefficient c;
    c.name = n;
    c.initial = truth.prime_of(n) * f;
    s.free.push_back(c);
  }
  const FitResult r = fit_coefficients(truth, trials, s);
  EXPECT_TRUE(r.converged) << r.termination;
  for (size_t j = 0; j < r.names.size(); ++j) {
    const double t = truth.prime_of(r.names[j]);
    EXPECT_NEAR(r.estimate[j], t, 1e-6 * std::abs(t)) << r.names[j];
  }
  EXPECT_LT(r.cost_final, 1e-12);
  for (const auto& e : r.rms) EXPECT_LT(e.after, 1e-5 * (1 + e.before));
}

TEST(Fit, GradientCheckerAcceptsTheTrialJacobian) {
  const Vehicle v = load_vehicle(test::vehicle_path("nps_auv2"));
  const auto trials = noise_free_trials(v, 15.0);
  FitSettings s;
  for (const char* n : {"YVU", "NRU", "YDR", "XUDOT", "CDY"}) {
    FreeCoefficient c;
    c.name = n;
    s.free.push_back(c);
  }
  for (const auto& t : trials) {
    std::vector<double> x;
    std::unique_ptr<ceres::CostFunction> cost(trial_cost_function(v, t, s, &x));
    for (auto& xi : x) xi *= 1.05;  // off the truth, so that the residuals are not all zero
    // The checker differentiates with Ridders' method from a 1 % step by default; in a zig-zag a
    // 1 % change of a coefficient moves the flip across an output time (the residual there is
    // only piecewise smooth in p). Start from 1e-5 instead.
    ceres::NumericDiffOptions nd;
    nd.ridders_relative_initial_step_size = 1e-5;
    ceres::GradientChecker checker(cost.get(), static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), nd);
    ceres::GradientChecker::ProbeResults pr;
    const double* params[] = {x.data()};
    checker.Probe(params, 1e-5, &pr);
    // Ceres's own verdict is relative per entry without an absolute floor, so entries of 1e-24
    // (far below the numeric difference's noise) fail it. Judge each column against its
    // largest entry instead: |analytic − numeric| <= 1e-6 max|column| + 1e-5 |numeric| + 1e-9.
    ASSERT_EQ(pr.jacobians.size(), 1u);
    const auto& A = pr.jacobians[0];
    const auto& N = pr.numeric_jacobians[0];
    ASSERT_GT(A.rows(), 100);
    const double blockmax = N.cwiseAbs().maxCoeff();
    for (int c = 0; c < A.cols(); ++c) {
      // A column far below the block's largest (CDY in a depth change: no sway) is judged
      // against 1e-9 of the block, the numeric differences' noise floor.
      const double colmax = std::max(N.col(c).cwiseAbs().maxCoeff(),
                                     N.col(c).cwiseAbs().maxCoeff() == 0.0 ? 0.0 : 1e-9 * blockmax);
      if (colmax == 0.0) {  // the trial does not depend on it (no rudder in a depth change)
        EXPECT_EQ(A.col(c).cwiseAbs().maxCoeff(), 0.0) << t.name << " " << s.free[c].name;
        continue;
      }
      int bad = 0;
      for (int r = 0; r < A.rows(); ++r) {
        // + 1e-9: the numeric differences' own noise (eps·|residual|/step with a 1e-5 step).
        const bool b = std::abs(A(r, c) - N(r, c)) > 1e-6 * colmax + 1e-5 * std::abs(N(r, c)) + 1e-9;
        if (b && bad < 2)
          std::printf("  %s %s row %d: analytic %.6e numeric %.6e (column scale %.3e)\n",
                      t.name.c_str(), s.free[c].name.c_str(), r, A(r, c), N(r, c), colmax);
        bad += b;
      }
      EXPECT_EQ(bad, 0) << t.name << " column " << s.free[c].name;
    }
  }
}

}  // namespace
}  // namespace subsim

namespace subsim {
namespace {

std::vector<FitTrial> noisy_trials(const Vehicle& truth, std::uint64_t seed) {
  const SensorModel s = load_sensors(std::string(SUBSIM_DATASETS) + "/sensors/ins_dvl_depth.yaml", truth);
  std::vector<FitTrial> out;
  for (const char* name : {"turning_circle", "zigzag20", "depth_change"}) {
    FitTrial t;
    t.name = name;
    t.maneuver = load_maneuver(test::maneuver_path(name), truth);
    t.maneuver.duration = 60.0;
    t.data = synthesize(truth, t.maneuver, SimSettings{}, s, seed);
    out.push_back(std::move(t));
  }
  return out;
}

FitSettings sensor_sigmas(const SensorModel& s) {
  FitSettings f;
  for (const auto& c : s.channels) f.sigma[c.channel] = c.sigma;
  return f;
}

// NPS AUV II, 12 linear and control derivatives, three noisy 60 s trials with the shipped sensor
// suite (seed 11), starts up to ±30 % off: every estimate within 2 of its reported σ of the truth.
TEST(Fit, NoisyTwinEstimatesLieWithinTwoSigma) {
  const Vehicle truth = load_vehicle(test::vehicle_path("nps_auv2"));
  const auto trials = noisy_trials(truth, 11);
  FitSettings s = sensor_sigmas(load_sensors(std::string(SUBSIM_DATASETS) + "/sensors/ins_dvl_depth.yaml", truth));
  const std::map<std::string, double> start = {{"YVU", 1.3}, {"NRU", 0.7}, {"MQU", 1.3}, {"ZWU", 0.7},
                                               {"NDR", 1.3}, {"MWU", 0.7}};
  for (const char* n : {"YVU", "YRU", "NVU", "NRU", "ZWU", "ZQU", "MWU", "MQU", "YDR", "NDR", "ZDSS", "MDSS"}) {
    FreeCoefficient c;
    c.name = n;
    const auto it = start.find(n);
    c.initial = truth.prime_of(n) * (it == start.end() ? 1.0 : it->second);
    s.free.push_back(c);
  }
  const FitResult r = fit_coefficients(truth, trials, s);
  ASSERT_TRUE(r.converged) << r.termination;
  ASSERT_TRUE(r.covariance_ok);
  for (size_t j = 0; j < r.names.size(); ++j) {
    const double t = truth.prime_of(r.names[j]);
    EXPECT_LT(std::abs(r.estimate[j] - t), 2.0 * r.std_error[j])
        << r.names[j] << ": " << r.estimate[j] << " ± " << r.std_error[j] << ", truth " << t;
    EXPECT_FALSE(unidentifiable(r, j)) << r.names[j];
  }
  // The whitened residuals have unit variance when the noise model is right.
  EXPECT_NEAR(2.0 * r.cost_final / r.residuals, 1.0, 0.05);
}

// A coefficient the data cannot see (the bow planes, never moved in a turning circle) gets an
// infinite σ and is flagged, not given a confident value; so does a collinear pair (the two
// stern planes always move together in these trials).
TEST(Fit, BlindAndCollinearCoefficientsAreFlagged) {
  const Vehicle truth = load_vehicle(test::vehicle_path("nps_auv2"));
  const auto trials = noisy_trials(truth, 3);
  FitSettings s = sensor_sigmas(load_sensors(std::string(SUBSIM_DATASETS) + "/sensors/ins_dvl_depth.yaml", truth));
  for (const char* n : {"YVU", "ZDB", "ZDSS", "ZDSP", "NRU"}) {
    FreeCoefficient c;
    c.name = n;
    s.free.push_back(c);
  }
  const FitResult r = fit_coefficients(truth, trials, s);
  std::map<std::string, size_t> at;
  for (size_t j = 0; j < r.names.size(); ++j) at[r.names[j]] = j;
  EXPECT_FALSE(r.covariance_ok);  // ceres::Covariance refuses the rank-deficient Jacobian
  EXPECT_TRUE(unidentifiable(r, at["ZDB"]));
  EXPECT_TRUE(unidentifiable(r, at["ZDSS"]));
  EXPECT_TRUE(unidentifiable(r, at["ZDSP"]));
  EXPECT_FALSE(unidentifiable(r, at["YVU"]));
  EXPECT_FALSE(unidentifiable(r, at["NRU"]));
  ASSERT_EQ(r.suggested_drop.size(), 2u);  // one per blind direction
  EXPECT_TRUE(r.suggested_drop[0] == "ZDB" || r.suggested_drop[1] == "ZDB");
}

TEST(Fit, FittedVehicleFileChangesOnlyTheFittedValues) {
  std::ifstream in(test::vehicle_path("nps_auv2"));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string before = ss.str();
  const std::string after = fitted_vehicle_yaml(before, {"YVU", "NDR", "XUABU"}, {-0.11, -0.014, -0.002});
  std::istringstream a(before), b(after);
  std::string la, lb;
  int changed = 0;
  while (std::getline(a, la) && std::getline(b, lb))
    if (la != lb) {
      ++changed;
      EXPECT_TRUE(lb.find("YVU: -0.11") != std::string::npos || lb.find("NDR: -0.014") != std::string::npos) << lb;
    }
  EXPECT_EQ(changed, 2);
  EXPECT_NE(after.find("  XUABU: -0.002   # fitted"), std::string::npos);  // absent: appended
  // And it loads, with the new values.
  const std::string p = (std::filesystem::temp_directory_path() / "subsim_fitted_nps.yaml").string();
  std::ofstream(p) << after;
  const Vehicle v = load_vehicle(p);
  EXPECT_DOUBLE_EQ(v.prime_of("YVU"), -0.11);
  EXPECT_DOUBLE_EQ(v.prime_of("XUABU"), -0.002);
}

}  // namespace
}  // namespace subsim

#include "fitting/fit_config.h"

namespace subsim {
namespace {

TEST(FitConfig, LoadsTheShippedFitFile) {
  const FitConfig c = load_fit_config(std::string(SUBSIM_DATASETS) + "/fits/nps_auv2_lateral.yaml");
  EXPECT_EQ(c.vehicle, "nps_auv2");
  ASSERT_EQ(c.free.size(), 6u);
  EXPECT_EQ(c.free[0].name, "YVU");
  EXPECT_DOUBLE_EQ(*c.free[0].lower, -0.5);
  EXPECT_DOUBLE_EQ(*c.free[3].prior_sigma, 0.004);
  ASSERT_EQ(c.trials.size(), 2u);
  EXPECT_NE(c.trials[0].data.find("trials/nps_auv2_turning_circle.csv"), std::string::npos);
}

TEST(FitConfig, BadFitFilesNameTheKey) {
  const auto dir = std::filesystem::temp_directory_path();
  auto expect_error = [&](const std::string& text, const std::string& frag) {
    const auto p = (dir / "subsim_bad_fit.yaml").string();
    std::ofstream(p) << text;
    try {
      load_fit_config(p);
      ADD_FAILURE() << "no error for " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(frag), std::string::npos) << e.what();
    }
  };
  expect_error("vehicle: v\nfree: [YFOO]\ntrials: [{maneuver: m, data: d.csv}]\n", "free[0]: unknown coefficient `YFOO`");
  expect_error("vehicle: v\nfree: [YVU]\ntrials: [{maneuver: m, data: d.csv, colour: red}]\n", "trials[0].colour: unknown key");
  expect_error("vehicle: v\nfree: [{name: YVU, lower: 1, upper: 0}]\ntrials: [{maneuver: m, data: d.csv}]\n", "lower must be below upper");
  expect_error("vehicle: v\nfree: [YVU]\n", "missing required key `trials`");
  expect_error("vehicle: v\nfree: [YVU]\ntrials: [{maneuver: m, data: d.csv, format: {columns: {hdg: {channel: heading}}}}]\n",
               "not a subsim output channel: `heading`");
}

// A log with its own names and units goes through the fit file's column mapping.
TEST(FitConfig, ColumnMappingReadsAForeignLog) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto csv = (dir / "subsim_foreign_log.csv").string();
  std::ofstream(csv) << "time_s,heading_rad\n100,0\n100.5,0.01\n";
  const auto fit = (dir / "subsim_foreign_fit.yaml").string();
  std::ofstream(fit) << "vehicle: nps_auv2\nfree: [NDR]\ntrials:\n  - maneuver: turning_circle\n    data: " << csv
                     << "\n    format: {time_column: time_s, time_offset: -100, columns: {heading_rad: {channel: psi, scale: 57.29577951308232}}}\n";
  const FitConfig c = load_fit_config(fit);
  const Measurements m = load_measurements(c.trials[0].data, c.trials[0].format);
  EXPECT_DOUBLE_EQ(m.t[1], 0.5);
  EXPECT_EQ(m.channels[0], cPsi);
  EXPECT_NEAR(m.values[0][1], 0.5729577951308232, 1e-12);
}

}  // namespace
}  // namespace subsim
