// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the geometry loader and the estimates made from it (subsim estimate): a
// geometry that loads either gives finite coefficients and a vehicle file that loads, or an
// InputError.
#include <cmath>
#include <fstream>

#include "estimation/estimate.h"
#include "fuzz_common.h"
#include "io/vehicle_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& p = subsim::fuzz::write_input(data, size, ".yaml");
  subsim::fuzz::expect_clean([&] {
    const subsim::Geometry g = subsim::load_geometry(p);
    const subsim::Estimates e = subsim::estimate_coefficients(g);
    for (const auto& c : e.coefficients) subsim::fuzz::check(std::isfinite(c.prime), "finite estimates");
    const std::string out = p + ".vehicle.yaml";
    std::ofstream(out) << subsim::estimated_vehicle_yaml(g, e);
    subsim::load_vehicle(out);
  });
  return 0;
}
