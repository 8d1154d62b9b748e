// Vehicles from their geometry: the methods against closed forms, REMUS 100's estimates against
// the coefficients Prestero (2001) computed with the same methods (reference_data.md §1.3, the
// chapter-4 values where two sets circulate), and the written vehicle file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>

#include "estimation/estimate.h"
#include "model/input.h"
#include "model/vehicle_io.h"

namespace subsim {
namespace {

const std::string kGeometry = std::string(SUBSIM_DATASETS) + "/geometry/remus100.yaml";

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
      {"XUDOT", {-0.93, 0.03}},   {"YVDOT", {-35.5, 0.02}},  {"ZWDOT", {-35.5, 0.02}},
      {"MWDOT", {-1.93, 0.05}},   {"ZQDOT", {-1.93, 0.05}},  {"NVDOT", {1.93, 0.05}},
      {"YRDOT", {1.93, 0.05}},    {"MQDOT", {-4.88, 0.02}},  {"NRDOT", {-4.88, 0.02}},
      {"KPDOT", {-1.41e-2, 0.02}}, {"XWQ", {-35.5, 0.02}},   {"XQQ", {-1.93, 0.05}},
      {"XVR", {35.5, 0.02}},      {"XRR", {-1.93, 0.05}},    {"YWP", {35.5, 0.02}},
      {"YPQ", {1.93, 0.05}},      {"ZVP", {-35.5, 0.02}},    {"ZPR", {1.93, 0.05}},
      {"MVP", {-1.93, 0.05}},     {"MRP", {4.86, 0.02}},     {"NWP", {-1.93, 0.05}},
      {"NPQ", {-4.86, 0.02}},     {"YDR", {9.64, 0.01}},     {"ZDSS", {-9.64 / 2, 0.01}},
      {"MDSS", {-6.15 / 2, 0.01}}, {"NDR", {-6.15, 0.01}},   {"YRU", {5.22, 0.01}},
      {"ZQU", {-5.22, 0.01}},     {"MQU", {-2.00, 0.05}},    {"NRU", {-2.00, 0.05}},
      {"YVABV", {-131.0, 0.01}},  {"ZWABW", {-131.0, 0.01}}, {"MQABQ", {-9.40, 0.11}},
      {"NRABR", {-9.40, 0.11}},   {"XUABU", {-1.62, 0.04}},
  };
  for (const auto& [name, pv] : prestero) {
    const auto [value, tol] = pv;
    ASSERT_TRUE(d.count(name)) << name;
    EXPECT_NEAR(d.at(name), value, tol * std::abs(value)) << name << ": " << d.at(name) << " against Prestero's " << value;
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
  {
    std::ofstream(path) << estimated_vehicle_yaml(g, e);
  }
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

}  // namespace
}  // namespace subsim
