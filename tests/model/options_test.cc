// SPDX-License-Identifier: BSD-3-Clause
// A maneuver's `options:` over its vehicle's: read once at load into a typed overlay
// (ModelOptionsOverlay), applied by the simulator without reading YAML again. Every key the
// reader takes is in model_option_keys() and copied by the overlay: a maneuver that sets all of
// them gives the same options as a vehicle file that sets them itself.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/maneuver_io.h"
#include "io/vehicle_io.h"
#include "model/maneuver.h"
#include "test_util.h"

namespace {

using namespace subsim;

const char* kEveryOption =
    "options:\n"
    "  crosopt: 1\n  race_model: on\n  blend_angle: max\n  alpha_fold_astern: true\n  power_limit: false\n"
    "  passive: true\n  eff_angle: principal\n  fin_sign_auto: false\n  reversed_cubic: false\n"
    "  c0_rps: steady_at_speed\n  listing_stage1_lag: false\n  alpha_rule: listing\n  eta_rule: listing\n"
    "  prop_torque_sign: -1\n  full_rigid_body: false\n  arap_roll_term: true\n  eta_c_factor: true\n"
    "  jb_rule: slime\n  vortex_mode: fixed_end\n  vortex_listing_quirks: true\n  ki_times_u: false\n";

void expect_same(const ModelOptions& a, const ModelOptions& b) {
  EXPECT_EQ(a.crosopt, b.crosopt);
  EXPECT_EQ(a.crosopt_set, b.crosopt_set);
  EXPECT_EQ(a.race_model, b.race_model);
  EXPECT_EQ(a.race_set, b.race_set);
  EXPECT_EQ(a.blend_max, b.blend_max);
  EXPECT_EQ(a.blend_set, b.blend_set);
  EXPECT_EQ(a.alpha_fold_astern, b.alpha_fold_astern);
  EXPECT_EQ(a.alpha_fold_set, b.alpha_fold_set);
  EXPECT_EQ(a.power_limit, b.power_limit);
  EXPECT_EQ(a.passive, b.passive);
  EXPECT_EQ(a.passive_set, b.passive_set);
  EXPECT_EQ(a.eff_angle_principal, b.eff_angle_principal);
  EXPECT_EQ(a.fin_sign_auto, b.fin_sign_auto);
  EXPECT_EQ(a.reversed_cubic, b.reversed_cubic);
  EXPECT_EQ(a.c0_steady_at_speed, b.c0_steady_at_speed);
  EXPECT_EQ(a.listing_stage1_lag, b.listing_stage1_lag);
  EXPECT_EQ(a.alpha_rule, b.alpha_rule);
  EXPECT_EQ(a.eta_rule, b.eta_rule);
  EXPECT_EQ(a.prop_torque_sign, b.prop_torque_sign);
  EXPECT_EQ(a.full_rigid_body, b.full_rigid_body);
  EXPECT_EQ(a.arap_roll_term, b.arap_roll_term);
  EXPECT_EQ(a.eta_c_factor, b.eta_c_factor);
  EXPECT_EQ(a.jb_rule, b.jb_rule);
  EXPECT_EQ(a.vortex_mode, b.vortex_mode);
  EXPECT_EQ(a.vortex_listing_quirks, b.vortex_listing_quirks);
  EXPECT_EQ(a.ki_times_u, b.ki_times_u);
}

TEST(ModelOptionsOverlay, AManeuverSetsEveryOptionAsAVehicleFileDoes) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "subsim_options_test";
  fs::create_directories(dir);
  const fs::path veh = dir / "v.yaml", man = dir / "m.yaml";
  std::ofstream(veh) << "extends: " << test::data_path("sail_vehicle.yaml") << "\n" << kEveryOption;
  std::ofstream(man) << "extends: " << test::data_path("ok_maneuver.yaml") << "\n" << kEveryOption;
  const Vehicle base = load_vehicle(test::data_path("sail_vehicle.yaml"));
  const Vehicle direct = load_vehicle(veh.string());
  const Maneuver m = load_maneuver(man.string(), base);
  EXPECT_EQ(m.options.given.size(), model_option_keys().size());
  expect_same(effective_options(base, m), direct.options);
  // And a maneuver without options leaves the vehicle's as they are.
  const Maneuver plain = load_maneuver(test::data_path("ok_maneuver.yaml"), direct);
  EXPECT_TRUE(plain.options.given.empty());
  expect_same(effective_options(direct, plain), direct.options);
  fs::remove_all(dir);
}

}  // namespace
