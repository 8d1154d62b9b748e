// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the sensitivity study file loader.
#include "fuzz_common.h"
#include "sensitivity/config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& p = subsim::fuzz::write_input(data, size, ".yaml");
  subsim::fuzz::expect_clean([&] {
    const subsim::SensConfig c = subsim::load_sensitivity_config(p);
    subsim::fuzz::check(c.settings.samples >= 8 && c.settings.percent > 0, "sizes in range");
  });
  return 0;
}
