// SPDX-License-Identifier: BSD-3-Clause
// Vehicles from their geometry: the methods against closed forms, REMUS 100's estimates against
// the coefficients Prestero (2001) computed with the same methods (reference_data.md §1.3, the
// chapter-4 values where two sets circulate), and the written vehicle file.
#include "estimation/estimate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <map>
#include <string>

#include "../fitting/fit_helpers.h"
#include "estimation/bseries.h"
#include "fitting/fit.h"
#include "fitting/fit_config.h"
#include "io/input.h"
#include "io/vehicle_io.h"
#include "model/math.h"
#include "model/simulator.h"

namespace subsim {
namespace {

const std::string kGeometry = std::string(SUBSIM_DATASETS) + "/geometry/remus100.yaml";
const std::string kSuboff = std::string(SUBSIM_DATASETS) + "/geometry/suboff.yaml";

// Each of `bad` appended to `text` and written to `path`: `load(path)` must refuse it with an
// InputError that names the file (path:line) and the key path `key`.
template <typename Load>
void expect_each_refused(const std::string& path, const std::string& text, std::initializer_list<const char*> bad,
                         const std::string& key, Load load) {
  for (const char* b : bad) {
    std::ofstream(path) << text << b;
    try {
      load(path);
      ADD_FAILURE() << "accepted " << b;
    } catch (const InputError& err) {
      const std::string msg = err.what();
      EXPECT_NE(msg.find(path + ":"), std::string::npos) << msg;
      EXPECT_NE(msg.find(key), std::string::npos) << msg;
    }
  }
}

std::map<std::string, const CoefficientEstimate*> by_name(const Estimates& e) {
  std::map<std::string, const CoefficientEstimate*> m;
  for (const auto& c : e.coefficients) m[c.name] = &c;
  return m;
}

std::map<std::string, double> dimensional(const Estimates& e) {
  std::map<std::string, double> m;
  for (const auto& c : e.coefficients) m[c.name] = c.dimensional;
  return m;
}

TEST(Estimate, LambsK1HasItsLimits) {
  // a sphere: k1 = 1/2; Newman (1977) Table 4.4: l/d = 5 gives k1 = 0.059, l/d = 10 gives 0.021
  EXPECT_NEAR(prolate_spheroid_k1(1.0001, 1.0), 0.5, 1e-3);
  EXPECT_NEAR(prolate_spheroid_k1(5.0, 1.0), 0.059, 0.001);
  EXPECT_NEAR(prolate_spheroid_k1(10.0, 1.0), 0.021, 0.001);
}

TEST(Estimate, StripTheoryOfACylinderIsClosedForm) {
  // A cylinder of radius R and length L about its middle, its "fins" of tip radius R (no fin):
  // Yv̇ = −ρπR²L, Mq̇ = −ρπR²L³/12, Mẇ = 0; crossflow drag Yvv = −½ρ C_dc 2R L − fins.
  Geometry g;
  g.file = "cylinder";
  g.rho = 1000;
  const double R = 0.1, L = 2.0;
  for (int i = 0; i <= 20; ++i) g.offsets.push_back({L * i / 20.0, R});
  g.hull_length = L, g.diameter = 2 * R, g.length = L, g.origin_from_nose = L / 2;
  g.fins.span = R, g.fins.area = 1e-9, g.fins.x_post = -0.9, g.fins.x_fore = -0.8, g.fins.x_aft = -0.95;
  g.fins.lift_slope = 3.0;
  const auto d = dimensional(estimate_coefficients(g));
  const double m = 1000 * M_PI * R * R;
  EXPECT_NEAR(d.at("YVDOT"), -m * L, 1e-9 * m * L);
  EXPECT_NEAR(d.at("MQDOT"), -m * L * L * L / 12, 1e-9 * m * L * L * L);
  EXPECT_NEAR(d.at("MWDOT"), 0.0, 1e-9 * m * L * L);
  EXPECT_NEAR(d.at("YVABV"), -0.5 * 1000 * 1.1 * 2 * R * L, 1e-3);
}

TEST(Estimate, RemusReproducesPrestero) {
  const Estimates e = estimate_coefficients(load_geometry(kGeometry));
  const auto d = dimensional(e);
  // Prestero's value and the tolerance (relative) each is reproduced to; docs/estimation.md has
  // the table and explains the terms that are not reproduced (body lift and its moment, Mww,
  // Nvv, Yrr, Zqq, Kpp).
  const std::map<std::string, std::pair<double, double>> prestero = {
      {"XUDOT", {-0.93, 0.03}},    {"YVDOT", {-35.5, 0.02}},    {"ZWDOT", {-35.5, 0.02}},  {"MWDOT", {-1.93, 0.05}},
      {"ZQDOT", {-1.93, 0.05}},    {"NVDOT", {1.93, 0.05}},     {"YRDOT", {1.93, 0.05}},   {"MQDOT", {-4.88, 0.02}},
      {"NRDOT", {-4.88, 0.02}},    {"KPDOT", {-1.41e-2, 0.02}}, {"XWQ", {-35.5, 0.02}},    {"XQQ", {-1.93, 0.05}},
      {"XVR", {35.5, 0.02}},       {"XRR", {-1.93, 0.05}},      {"YWP", {35.5, 0.02}},     {"YPQ", {1.93, 0.05}},
      {"ZVP", {-35.5, 0.02}},      {"ZPR", {1.93, 0.05}},       {"MVP", {-1.93, 0.05}},    {"MRP", {4.86, 0.02}},
      {"NWP", {-1.93, 0.05}},      {"NPQ", {-4.86, 0.02}},      {"YDR", {9.64, 0.01}},     {"ZDSS", {-9.64 / 2, 0.01}},
      {"MDSS", {-6.15 / 2, 0.01}}, {"NDR", {-6.15, 0.01}},      {"YRU", {5.22, 0.01}},     {"ZQU", {-5.22, 0.01}},
      {"MQU", {-2.00, 0.05}},      {"NRU", {-2.00, 0.05}},      {"YVABV", {-131.0, 0.01}}, {"ZWABW", {-131.0, 0.01}},
      {"MQABQ", {-9.40, 0.11}},    {"NRABR", {-9.40, 0.11}},    {"XUABU", {-1.62, 0.04}},
  };
  for (const auto& [name, pv] : prestero) {
    const auto [value, tol] = pv;
    ASSERT_TRUE(d.count(name)) << name;
    EXPECT_NEAR(d.at(name), value, tol * std::abs(value))
        << name << ": " << d.at(name) << " against Prestero's " << value;
  }
  // Symmetry of a body of revolution with a cruciform fin set.
  EXPECT_DOUBLE_EQ(d.at("YVU"), d.at("ZWU"));
  EXPECT_DOUBLE_EQ(d.at("MWU"), -d.at("NVU"));
  EXPECT_DOUBLE_EQ(d.at("YRU"), -d.at("ZQU"));
  // Signs the physics fixes: fins aft stabilise (Mww < 0 here, as the fins' drag aft makes it),
  // every damping is negative.
  EXPECT_LT(d.at("MWABW"), 0.0);
  EXPECT_LT(d.at("KPABP"), 0.0);
  EXPECT_LT(d.at("XUABU"), 0.0);
}

TEST(Estimate, TheVehicleFileLoadsWithTheEstimates) {
  const Geometry g = load_geometry(kGeometry);
  const Estimates e = estimate_coefficients(g);
  const std::string path = ::testing::TempDir() + "/remus_estimated.yaml";
  { std::ofstream(path) << estimated_vehicle_yaml(g, e); }
  const Vehicle v = load_vehicle(path);
  for (const auto& c : e.coefficients) EXPECT_NEAR(v.prime_of(c.name), c.prime, 1e-9 * std::abs(c.prime)) << c.name;
  EXPECT_NEAR(v.length, 1.33, 1e-12);
  EXPECT_EQ(v.hull.size(), 41u);
  std::remove(path.c_str());
}

TEST(Estimate, ABadGeometryNamesFileLineAndKey) {
  const std::string path = ::testing::TempDir() + "/bad_geometry.yaml";
  std::ifstream in(kGeometry);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("area: 6.65e-3");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 13, "area: -1");
  std::ofstream(path) << text;
  try {
    load_geometry(path);
    FAIL() << "a negative fin area was accepted";
  } catch (const InputError& err) {
    const std::string m = err.what();
    EXPECT_NE(m.find(path + ":"), std::string::npos) << m;
    EXPECT_NE(m.find("fins.area"), std::string::npos) << m;
  }
  std::remove(path.c_str());
}

// The SUBOFF hull of the geometry file (sampled from Groves et al.'s equations) against Roddy's
// Table 2 offsets, an independent transcription (reference_data.md §4.1): station × 0.70 ft.
TEST(Estimate, SuboffHullMatchesRoddysOffsets) {
  const Geometry g = load_geometry(kSuboff);
  const double ft = 0.3048, rmax = 0.8333333 * ft;
  const std::vector<std::pair<double, double>> roddy = {
      {0.1, 0.29058},  {0.3, 0.46600},  {0.7, 0.63514},  {1.0, 0.70744},  {2.0, 0.84713},
      {3.0, 0.94066},  {4.0, 0.99282},  {10.0, 1.0},     {16.0, 0.97598}, {17.0, 0.81910},
      {18.0, 0.55025}, {19.0, 0.26835}, {20.0, 0.11724}, {20.2, 0.10074}, {20.3, 0.07920}};
  for (const auto& [station, b] : roddy) {
    const double s = station * 0.70 * ft;
    // between the file's stations the profile is linear: 1.5 % of R_max near the bow's curvature
    EXPECT_NEAR(g.radius_at(g.origin_from_nose - s) / rmax, b, 0.015) << "station " << station;
  }
  EXPECT_NEAR(g.hull_length, 14.291667 * ft, 1e-4);
  EXPECT_NEAR(g.diameter, 2 * rmax, 1e-5);
}

// The measured accuracy of the methods: SUBOFF's estimates against the derivatives Roddy (1990)
// measured on the captive model (Table 4, Config 1: hull, sail, stern appendages and ring wing 1,
// which the estimate does not have; primes on L_BP at his axes, as the geometry file's), and the
// axial drag against Liu & Huang's (1998) towed resistance. The prior σ of each method class
// (prior_rules) is set from these errors: each measured error must lie within 1σ of its
// estimate, and the class's σ must not exceed 1.5 × its largest measured error (no padding).
TEST(Estimate, SuboffAgainstRoddysMeasurements) {
  const Geometry g = load_geometry(kSuboff);
  const Estimates e = estimate_coefficients(g);
  const auto c = by_name(e);
  struct Measured {
    const char* what;
    double estimate, measured, fraction;
  };
  auto pair_sum = [&](const char* a, const char* b) { return c.at(a)->prime + c.at(b)->prime; };
  std::vector<Measured> m = {
      {"ZWDOT", c.at("ZWDOT")->prime, -0.014529, c.at("ZWDOT")->sigma_fraction},
      {"MWDOT", c.at("MWDOT")->prime, -0.000561, c.at("MWDOT")->sigma_fraction},
      {"ZQDOT", c.at("ZQDOT")->prime, -0.000633, c.at("ZQDOT")->sigma_fraction},
      {"MQDOT", c.at("MQDOT")->prime, -0.000860, c.at("MQDOT")->sigma_fraction},
      {"ZWU", c.at("ZWU")->prime, -0.013910, c.at("ZWU")->sigma_fraction},
      {"MWU", c.at("MWU")->prime, 0.010324, c.at("MWU")->sigma_fraction},
      {"ZQU", c.at("ZQU")->prime, -0.007545, c.at("ZQU")->sigma_fraction},
      {"MQU", c.at("MQU")->prime, -0.003702, c.at("MQU")->sigma_fraction},
      {"ZDS", pair_sum("ZDSS", "ZDSP"), -0.005603, c.at("ZDSS")->sigma_fraction},
      {"MDS", pair_sum("MDSS", "MDSP"), -0.002409, c.at("MDSS")->sigma_fraction},
  };
  // Axial drag: −Xuu U² against the towed resistance, the estimate made at each test speed.
  {
    Geometry at = g;
    at.design_speed = 5.93 * 0.514444;
    const Estimates ea = estimate_coefficients(at);
    const double q = 0.5 * g.rho * g.length * g.length;
    for (const auto& x : ea.coefficients)
      if (x.name == "XUABU") {
        const double U2 = at.design_speed * at.design_speed;
        // Liu & Huang Table 14 at 5.93 kn: bare hull 87.40 N, fully appended 102.3 N
        m.push_back({"XUABU bare hull", x.prime, -87.40 / (q * U2), x.sigma_fraction});
        m.push_back({"XUABU fully appended", x.prime, -102.3 / (q * U2), x.sigma_fraction});
      }
  }
  std::map<double, double> worst;  // per class fraction: the largest measured |error| / |estimate|
  std::printf("%-22s %12s %12s %9s %9s\n", "SUBOFF", "estimate", "Roddy", "error", "prior σ");
  for (const auto& x : m) {
    const double err = (x.measured - x.estimate) / std::abs(x.estimate);
    std::printf("%-22s %12.5g %12.5g %+8.1f%% %8.0f%%\n", x.what, x.estimate, x.measured, 100 * err, 100 * x.fraction);
    EXPECT_LE(std::abs(err), x.fraction) << x.what << ": the measurement lies outside the prior σ";
    worst[x.fraction] = std::max(worst[x.fraction], std::abs(err));
  }
  for (const auto& [fraction, err] : worst)
    EXPECT_LE(fraction, 1.5 * err) << "a prior σ of " << fraction << " is more than 1.5 × the measured " << err;
  // The ITTC line alone on the bare hull: within 3 % of the towed resistance.
  EXPECT_NEAR(m[m.size() - 2].estimate, m[m.size() - 2].measured, 0.03 * std::abs(m[m.size() - 2].measured));
}

TEST(Estimate, EveryEstimateCarriesAPriorThatTheVehicleFileKeeps) {
  const Geometry g = load_geometry(kSuboff);
  const Estimates e = estimate_coefficients(g);
  const std::string path = ::testing::TempDir() + "/suboff_estimated.yaml";
  { std::ofstream(path) << estimated_vehicle_yaml(g, e); }
  const Vehicle v = load_vehicle(path);
  for (const auto& x : e.coefficients) {
    EXPECT_GT(x.sigma, 0.0) << x.name;
    EXPECT_FALSE(x.sigma_source.empty()) << x.name;
    const auto it = v.priors.find(term_id_or_die(x.name));
    ASSERT_NE(it, v.priors.end()) << x.name;
    EXPECT_NEAR(it->second.sigma, x.sigma, 1e-9 * x.sigma) << x.name;
    EXPECT_EQ(it->second.source, x.sigma_source) << x.name;
  }
  std::remove(path.c_str());
}

TEST(Estimate, ABadPriorNamesFileLineAndKey) {
  const std::string path = ::testing::TempDir() + "/bad_prior.yaml";
  std::ifstream in(std::string(SUBSIM_DATASETS) + "/vehicles/remus100.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  expect_each_refused(
      path, text,
      {"priors:\n  YVU: {sigma: -1}\n", "priors:\n  NOPE: 0.1\n", "priors:\n  YVU: {sigma: 0.1, mean: 2}\n"}, "priors.",
      [](const std::string& f) { load_vehicle(f); });
  std::remove(path.c_str());
}

// A fit from the estimates: a twin whose truth is the published REMUS 100 set (Prestero's
// Appendix B, datasets/vehicles/remus100.yaml), its horizontal-plane coefficients started from
// the geometry estimates with their priors (apply_priors, what `fit --priors-from` does). With
// the priors every estimate lies within 2σ of the truth; without them, from the same start, the
// fit is reported with its identifiability (printed here and in docs/estimation.md).
TEST(Estimate, AFitFromTheEstimatesWithTheirPriorsRecoversTheTruth) {
  const Vehicle truth = load_vehicle(test::vehicle_path("remus100"));
  const Geometry g = load_geometry(kGeometry);
  const Estimates e = estimate_coefficients(g);
  const std::string path = ::testing::TempDir() + "/remus_estimated_priors.yaml";
  { std::ofstream(path) << estimated_vehicle_yaml(g, e); }
  const Vehicle est = load_vehicle(path);
  const auto sensors = test::shipped_suite(truth);
  const auto trials = test::noisy_trials(truth, {"zigzag20", "turning_circle"}, sensors, 5, 60.0);
  const std::vector<std::string> names = {"YVU", "NVU", "YRU", "NRU", "YDR", "NDR", "NVABV", "YRABR"};
  for (const bool priors : {true, false}) {
    FitSettings s = test::sensor_sigmas(sensors);
    for (const auto& n : names) {
      FreeCoefficient c;
      c.name = n;
      c.initial = est.prime_of(n);
      s.free.push_back(c);
    }
    if (priors) {
      EXPECT_TRUE(apply_priors(est, truth, s.free).empty());
    }
    const FitResult r = fit_coefficients(truth, trials, s);
    std::printf("%s priors: %s, cost %.4g, collinearity %.3g, condition %.3g\n", priors ? "with" : "without",
                r.converged ? "converged" : "NOT converged", r.cost_final, r.collinearity, r.condition);
    for (size_t j = 0; j < r.names.size(); ++j) {
      const double t = truth.prime_of(r.names[j]);
      std::printf("  %-4s start %+.5f  fit %+.6f ± %.2g  truth %+.6f  (%+.2f σ)%s\n", r.names[j].c_str(), r.initial[j],
                  r.estimate[j], r.std_error[j], t, (r.estimate[j] - t) / r.std_error[j],
                  unidentifiable(r, j) ? "  not determined" : "");
    }
    for (const auto& d : r.suggested_drop) std::printf("  drop or fix: %s\n", d.c_str());
    if (!priors) continue;
    ASSERT_TRUE(r.converged) << r.termination;
    for (size_t j = 0; j < r.names.size(); ++j) {
      const double t = truth.prime_of(r.names[j]);
      EXPECT_LT(std::abs(r.estimate[j] - t), 2.0 * r.std_error[j]) << r.names[j];
      EXPECT_NEAR(r.prior_mean[j], est.prime_of(r.names[j]), 1e-15) << r.names[j];
    }
  }
  std::remove(path.c_str());
}

// The B-series polynomials against the values MSS's wageningen.m states for Fossen's REMUS
// propeller (B3, A_E/A_0 0.718, P/D 1: K_T 0.4566 and K_Q 0.0700 at J = 0, 0.1798 and 0.0312 at
// J = 0.6632) and the B4-70 table of reference_data.md §8.
TEST(Estimate, BSeriesReproducesThePublishedValues) {
  const BSeries b3{3, 0.718, 1.0}, b4{4, 0.70, 1.0};
  EXPECT_NEAR(bseries_kt(b3, 0.0), 0.4566, 5e-5);
  EXPECT_NEAR(bseries_kq(b3, 0.0), 0.0700, 5e-5);
  EXPECT_NEAR(bseries_kt(b3, 0.6632), 0.1798, 5e-5);
  EXPECT_NEAR(bseries_kq(b3, 0.6632), 0.0312, 5e-5);
  const double j[] = {0.0, 0.2, 0.5, 0.8, 1.0}, kt[] = {0.4547, 0.3919, 0.2710, 0.1297, 0.0307},
               kq10[] = {0.6754, 0.5942, 0.4343, 0.2397, 0.0969};
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(bseries_kt(b4, j[i]), kt[i], 5e-5) << "J " << j[i];
    EXPECT_NEAR(10 * bseries_kq(b4, j[i]), kq10[i], 5e-5) << "J " << j[i];
  }
  const double j0 = bseries_zero_thrust_j(b4);
  EXPECT_NEAR(bseries_kt(b4, j0), 0.0, 1e-12);
  EXPECT_GT(j0, 1.0);
  EXPECT_TRUE(bseries_out_of_range(b4).empty());
  EXPECT_FALSE(bseries_out_of_range(BSeries{8, 0.7, 1.0}).empty());
}

std::string remus_text() {
  std::ifstream in(kGeometry);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// REMUS's geometry with Fossen's B3 propeller instead of Prestero's constant thrust.
std::string with_propeller(std::string text) {
  const auto at = text.find("propulsion:");
  text.resize(at);
  return text +
         "propeller:\n  x: -0.7217\n  diameter: 0.14\n  blades: 3\n  area_ratio: 0.718\n  pitch_ratio: 1.0\n"
         "  wake_fraction: 0.056\n  thrust_deduction: 0.1\n  shaft_inertia: 0.01\n";
}

// A geometry with a B-series propeller gets a rihsim propulsion whose self-propulsion table the
// simulator agrees with: started straight at the design speed and the table's rpm, the thrust
// the simulator computes (through the open-water table, the wake and the thrust deduction)
// balances the estimated resistance −Xuu u², and the speed holds. (Only 2 s: the estimated
// REMUS is open-loop unstable in yaw and the torque rolls it, so a longer run turns away.)
TEST(Estimate, ABSeriesPropellerSelfPropelsAtTheDesignSpeed) {
  const std::string gpath = ::testing::TempDir() + "/remus_prop_geometry.yaml",
                    vpath = ::testing::TempDir() + "/remus_prop.yaml";
  std::ofstream(gpath) << with_propeller(remus_text());
  const Geometry g = load_geometry(gpath);
  const Estimates e = estimate_coefficients(g);
  std::ofstream(vpath) << estimated_vehicle_yaml(g, e);
  const Vehicle v = load_vehicle(vpath);
  ASSERT_EQ(v.propulsion.kind, PropulsionKind::Rihsim);
  EXPECT_TRUE(v.race.present);
  Maneuver m;
  m.name = "straight";
  m.duration = 2, m.dt = 0.01, m.output_dt = 0.5;
  m.initial.u = g.design_speed, m.initial.z = 10;  // rpm: the table's steady value at u
  const auto tr = simulate(v, m, SimSettings{});
  const double xuu = -v.coefficient("XUABU"), u0 = g.design_speed;
  const double thrust = tr.rows.front()[cThrust], u_end = tr.rows.back()[cU];
  std::printf("self propulsion at %.1f rpm: thrust %.4f N against the resistance %.4f N; u %.4f -> %.4f m/s in 2 s\n",
              tr.rows.front()[cRpm], thrust, xuu * u0 * u0, u0, u_end);
  // the table's K_T is read linearly in JB between rows: 0.5 % of the thrust
  EXPECT_NEAR(thrust, xuu * u0 * u0, 0.005 * xuu * u0 * u0);
  EXPECT_NEAR(u_end, u0, 1e-3 * u0);
  EXPECT_NEAR(tr.rows.front()[cRpm], v.propulsion.rihsim.rpm_of_speed(u0 / 0.514444), 1e-9);
  for (const auto& f : {gpath, vpath}) std::remove(f.c_str());
}

// Mass from its parts: a solid cylinder and two point masses on a cylindrical hull give the
// closed-form weight, CG and inertias about the origin; the buoyancy and CB from the hull's
// volume (π R² L, at its middle) when the file leaves them out.
TEST(Estimate, MassFromPartsIsTheirSum) {
  const std::string path = ::testing::TempDir() + "/parts_geometry.yaml";
  std::string text = remus_text();
  const auto h0 = text.find("hull:"), h1 = text.find("fins:");
  text.replace(h0, h1 - h0, "hull:\n  offsets: [[0, 0.1], [1.0, 0.1], [2.0, 0.1]]\n");
  const auto m0 = text.find("mass:"), m1 = text.find("propulsion:");
  text.replace(
      m0, m1 - m0,
      "mass:\n  parts:\n    - {name: shell, mass: 20, cylinder: {x_fore: 0.9, x_aft: -0.9, radius: 0.09, z: 0.01}}\n"
      "    - {name: battery, mass: 5, at: [0.2, 0.0, 0.03]}\n    - {name: sonar, mass: 1, at: [0.8, 0.02, 0.0]}\n");
  std::ofstream(path) << text;
  Geometry g = load_geometry(path);
  // the origin 0.611 m aft of the nose: the hull runs from x = 0.611 to −1.389
  const double m = 26, L = 1.8, R2 = 0.09 * 0.09;
  EXPECT_NEAR(g.weight, m * g.g, 1e-9);
  EXPECT_NEAR(g.cg[0], (5 * 0.2 + 1 * 0.8) / m, 1e-12);
  EXPECT_NEAR(g.cg[1], 0.02 / m, 1e-12);
  EXPECT_NEAR(g.cg[2], (20 * 0.01 + 5 * 0.03) / m, 1e-12);
  EXPECT_NEAR(g.ixx, 20 * R2 / 2 + 20 * 1e-4 + 5 * 9e-4 + 1 * 4e-4, 1e-12);
  EXPECT_NEAR(g.iyy, 20 * (3 * R2 + L * L) / 12 + 20 * 1e-4 + 5 * (0.04 + 9e-4) + 1 * 0.64, 1e-12);
  EXPECT_NEAR(g.izz, 20 * (3 * R2 + L * L) / 12 + 5 * 0.04 + 1 * (0.64 + 4e-4), 1e-12);
  EXPECT_NEAR(g.ixy, 1 * 0.8 * 0.02, 1e-12);
  EXPECT_NEAR(g.ixz, 5 * 0.2 * 0.03, 1e-12);
  EXPECT_NEAR(g.buoyancy, g.rho * g.g * kPi * 0.01 * 2.0, 1e-9 * g.buoyancy);
  EXPECT_NEAR(g.cb[0], 0.611 - 1.0, 1e-9);
  // the written vehicle loads with them
  const std::string vpath = ::testing::TempDir() + "/parts_vehicle.yaml";
  std::ofstream(vpath) << estimated_vehicle_yaml(g, estimate_coefficients(g));
  const Vehicle v = load_vehicle(vpath);
  EXPECT_NEAR(v.ixy, g.ixy, 1e-12);
  EXPECT_NEAR(v.iyy, g.iyy, 1e-9);
  // both forms at once are refused, naming the key
  std::string both = text;
  both.replace(both.find("  parts:"), 0, "  weight: 100\n");
  std::ofstream(path) << both;
  try {
    load_geometry(path);
    FAIL() << "weight and parts accepted together";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("mass.weight"), std::string::npos) << err.what();
  }
  for (const auto& f : {path, vpath}) std::remove(f.c_str());
}

Estimates estimates_of(const std::string& text, const std::string& name) {
  const std::string path = ::testing::TempDir() + "/" + name + ".yaml";
  std::ofstream(path) << text;
  const Estimates e = estimate_coefficients(load_geometry(path));
  std::remove(path.c_str());
  return e;
}

std::string with_block(std::string text, const std::string& block) { return text.insert(text.find("mass:"), block); }

// A sail and a bow-plane pair add their lift, drag and added mass where the methods put them,
// and nothing elsewhere; an X tail has √2 times the cruciform's control force, the same
// damping, and 1/√2 of its fins' crossflow drag.
TEST(Estimate, SailBowPlanesAndXTailAddWhatTheirMethodsSay) {
  const std::string base = remus_text();
  const auto e0 = estimates_of(base, "plain");
  const auto c0 = by_name(e0);
  const double q = 0.5 * 1030.0;
  // bow planes: given slope 2.5 /rad, 0.004 m², post at +0.4 m
  const auto eb = estimates_of(with_block(base,
                                          "bow_planes: {span: 0.15, area: 0.004, x_post: 0.4, x_fore: 0.42, "
                                          "x_aft: 0.38, lift_slope: 2.5, crossflow_cd: 0.6}\n"),
                               "bow");
  const auto cb = by_name(eb);
  const double Fb = q * 2.5 * 0.004, xb = 0.4;
  auto d = [](const std::map<std::string, const CoefficientEstimate*>& a,
              const std::map<std::string, const CoefficientEstimate*>& b,
              const char* n) { return a.at(n)->dimensional - b.at(n)->dimensional; };
  EXPECT_NEAR(cb.at("ZDB")->dimensional, -Fb, 1e-12);
  EXPECT_NEAR(cb.at("MDB")->dimensional, Fb * xb, 1e-12);
  EXPECT_NEAR(d(cb, c0, "ZWU"), -Fb, 1e-9);
  // the Munk parts move with the heave added masses the planes' sections add
  EXPECT_NEAR(d(cb, c0, "MWU"), Fb * xb - d(cb, c0, "ZWDOT"), 1e-9);
  EXPECT_NEAR(d(cb, c0, "ZQU"), Fb * xb, 1e-9);
  EXPECT_NEAR(d(cb, c0, "MQU"), -Fb * xb * xb - d(cb, c0, "ZQDOT"), 1e-9);
  EXPECT_NEAR(d(cb, c0, "ZWABW"), -2 * q * 0.004 * 0.6, 1e-9);
  EXPECT_LT(d(cb, c0, "ZWDOT"), 0.0);  // the planes' sections add heave added mass
  auto same = [](double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b)); };
  for (const char* n : {"YVU", "NVU", "YRU", "NRU", "YVDOT", "NRDOT", "YVABV", "YDR", "NDR"})
    EXPECT_TRUE(same(cb.at(n)->dimensional, c0.at(n)->dimensional))
        << n << " " << cb.at(n)->dimensional << " " << c0.at(n)->dimensional;
  // a sail: slope 2.0 /rad, 0.01 m², lift centre at x 0.2, height −0.15 m
  const auto es = estimates_of(with_block(base,
                                          "sail: {span: 0.2, area: 0.01, x_lift: 0.2, z_lift: -0.15, x_fore: 0.25, "
                                          "x_aft: 0.15, lift_slope: 2.0}\n"),
                               "sail");
  const auto cs = by_name(es);
  const double Fs = q * 2.0 * 0.01, xs = 0.2, zs = -0.15;
  EXPECT_NEAR(d(cs, c0, "YVU"), -Fs, 1e-9);
  // the Munk parts move with the sway added masses the sail's sections add
  EXPECT_NEAR(d(cs, c0, "NVU"), -Fs * xs + d(cs, c0, "YVDOT"), 1e-9);
  EXPECT_NEAR(d(cs, c0, "YRU"), -Fs * xs, 1e-9);
  EXPECT_NEAR(d(cs, c0, "NRU"), -Fs * xs * xs + d(cs, c0, "YRDOT"), 1e-9);
  EXPECT_NEAR(cs.at("KVU")->dimensional, Fs * zs, 1e-12);
  EXPECT_NEAR(cs.at("YPU")->dimensional, Fs * zs, 1e-12);
  EXPECT_NEAR(cs.at("KPU")->dimensional, -Fs * zs * zs, 1e-12);
  EXPECT_NEAR(cs.at("NPU")->dimensional, Fs * xs * zs, 1e-12);
  EXPECT_LT(d(cs, c0, "YVDOT"), 0.0);
  for (const char* n : {"ZWU", "MWU", "ZQU", "MQU", "ZWDOT", "MQDOT", "ZWABW", "YDR"})
    EXPECT_TRUE(same(cs.at(n)->dimensional, c0.at(n)->dimensional)) << n;
  // an X tail
  std::string xt = base;
  xt.insert(xt.find("  effectiveness:"), "  layout: x\n");
  const auto ex = estimates_of(xt, "x_tail");
  const auto cx = by_name(ex);
  for (const char* n : {"YDR", "NDR", "ZDSS", "MDSP"})
    EXPECT_NEAR(cx.at(n)->dimensional, std::sqrt(2.0) * c0.at(n)->dimensional, 1e-12) << n;
  for (const char* n : {"YVU", "NVU", "MWU", "NRU", "YVDOT", "MQDOT"})
    EXPECT_TRUE(same(cx.at(n)->dimensional, c0.at(n)->dimensional)) << n;
  const double fd = 2 * q * 6.65e-3 * 0.56;  // the cruciform pair's crossflow drag
  EXPECT_NEAR(d(cx, c0, "YVABV"), fd * (1 - std::sqrt(0.5)), 1e-9);
  // the file says which surfaces it holds: a sail tip inside the hull is refused
  try {
    estimates_of(
        with_block(base, "sail: {span: 0.05, area: 0.01, x_lift: 0.2, x_fore: 0.25, x_aft: 0.15, lift_slope: 2}\n"),
        "bad_sail");
    FAIL() << "a sail inside the hull was accepted";
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("sail.span"), std::string::npos) << err.what();
  }
}

// The actuator limits of a geometry file are read by the vehicle file's rules (degrees, rpm) and
// written into the estimated vehicle as given; a bad one names the geometry file and its key.
TEST(Estimate, ActuatorLimitsPassIntoTheVehicleFile) {
  std::ifstream in(kGeometry);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string gpath = ::testing::TempDir() + "/remus_with_actuators.yaml";
  const std::string vpath = ::testing::TempDir() + "/remus_with_actuators_vehicle.yaml";
  std::ofstream(gpath) << text
                       << "actuators:\n  rudder: {max: 13.6, rate: 9.0}\n  stern_planes: {max: 13.6, lag: 0.25}\n"
                          "  shaft: {max: 1525, rate: 300}\n";
  const Geometry g = load_geometry(gpath);
  std::ofstream(vpath) << estimated_vehicle_yaml(g, estimate_coefficients(g));
  const Vehicle v = load_vehicle(vpath);
  EXPECT_NEAR(v.actuators.rudder.max, 13.6 * kDegToRad, 1e-12);
  EXPECT_NEAR(v.actuators.rudder.rate, 9.0 * kDegToRad, 1e-12);
  EXPECT_EQ(v.actuators.rudder.lag, 0.0);
  EXPECT_NEAR(v.actuators.stern.max, 13.6 * kDegToRad, 1e-12);
  EXPECT_FALSE(std::isfinite(v.actuators.stern.rate));
  EXPECT_NEAR(v.actuators.stern.lag, 0.25, 1e-12);
  EXPECT_FALSE(v.actuators.bow.limited());
  EXPECT_NEAR(v.actuators.shaft.max, 1525.0, 1e-9);
  EXPECT_NEAR(v.actuators.shaft.rate, 300.0, 1e-9);
  // Without the block the vehicle has no limits.
  std::ofstream(vpath) << estimated_vehicle_yaml(load_geometry(kGeometry),
                                                 estimate_coefficients(load_geometry(kGeometry)));
  EXPECT_FALSE(load_vehicle(vpath).actuators.rudder.limited());
  expect_each_refused(gpath, text, {"actuators:\n  rudder: {max: -5}\n", "actuators:\n  rudder: {speed: 5}\n"},
                      "actuators.rudder", [](const std::string& f) { load_geometry(f); });
  std::remove(gpath.c_str());
  std::remove(vpath.c_str());
}

}  // namespace
}  // namespace subsim
