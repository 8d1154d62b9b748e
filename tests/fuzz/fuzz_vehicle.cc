// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the vehicle YAML loader (with `extends:` resolved next to the scratch file).
#include <cmath>

#include "fuzz_common.h"
#include "io/vehicle_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& p = subsim::fuzz::write_input(data, size, ".yaml");
  subsim::fuzz::expect_clean([&] {
    const subsim::Vehicle v = subsim::load_vehicle(p);
    subsim::fuzz::check(std::isfinite(v.length) && v.length > 0, "length > 0");
    subsim::fuzz::check(std::isfinite(v.weight) && v.weight > 0, "weight > 0");
    for (double c : v.dimensional) subsim::fuzz::check(std::isfinite(c), "finite coefficients");
  });
  return 0;
}
