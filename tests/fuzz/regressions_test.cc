// SPDX-License-Identifier: BSD-3-Clause
// Inputs the fuzzers (tests/fuzz, scripts/fuzz.sh) found to break a loader, kept as regression
// tests named after what they found. Each must now be a clear InputError naming file and line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "fitting/fit_config.h"
#include "io/input.h"
#include "io/maneuver_io.h"
#include "io/vehicle_io.h"
#include "model/maneuver.h"
#include "test_util.h"

namespace subsim {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const auto p = (std::filesystem::temp_directory_path() / ("subsim_fuzzreg_" + name)).string();
  std::ofstream(p) << text;
  return p;
}

std::string slurp(const std::string& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

template <typename F>
void expect_input_error(F&& load, const std::string& fragment) {
  try {
    load();
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

// fuzz_vehicle: a mapping used as a key (`{a: 1}: x`) made yaml-cpp throw BadConversion out of
// the loader instead of an InputError.
TEST(FuzzRegression, VehicleKeyThatIsAMapping) {
  const std::string p = write("vehicle.yaml", slurp(test::data_path("minimal_vehicle.yaml")) + "{a: 1}: x\n");
  expect_input_error([&] { load_vehicle(p); }, "a key must be a plain name");
}

// fuzz_maneuver: the same, nested, and a list as a key.
TEST(FuzzRegression, ManeuverKeyThatIsAListOrMapping) {
  const Vehicle v = load_vehicle(test::vehicle_path("nps_auv2"));
  const std::string a = write("maneuver_a.yaml", "name: ok\nduration: 5\ninitial:\n  u: 1.0\n  {u: 2}: 3\n");
  expect_input_error([&] { load_maneuver(a, v); }, ":5: initial: a key must be a plain name");
  const std::string b = write("maneuver_b.yaml", "name: ok\nduration: 5\n[1, 2]: 3\n");
  expect_input_error([&] { load_maneuver(b, v); }, "a key must be a plain name");
}

// fuzz_fit_config: a mapping as the key of a list item of `free:`.
TEST(FuzzRegression, FitFileKeyThatIsAMapping) {
  const std::string p =
      write("fit.yaml", "vehicle: v\nfree:\n  - {{name: YVU}: x}\ntrials: [{maneuver: m, data: d.csv}]\n");
  expect_input_error([&] { load_fit_config(p); }, "a key must be a plain name");
}

// fuzz_fit_config: an integer key given 8.9e99 (`seed: 888…881`) was converted to int, which is
// undefined behaviour (UBSan: outside the range of representable values).
TEST(FuzzRegression, IntegerBeyondTheRangeOfInt) {
  const std::string p = write("fit_int.yaml",
                              "vehicle: v\nfree: [YVU]\ntrials: [{maneuver: m, data: d.csv}]\n"
                              "seed: 8888888888888888888888888888888888888888888888888\n");
  expect_input_error([&] { load_fit_config(p); }, ":4: seed: expected an integer of at most 2147483647 in magnitude");
  const std::string q = write("fit_int2.yaml",
                              "vehicle: v\nfree: [YVU]\ntrials: [{maneuver: m, data: d.csv}]\n"
                              "max_iterations: -1e12\n");
  expect_input_error([&] { load_fit_config(q); }, "max_iterations: expected an integer");
}

}  // namespace
}  // namespace subsim
