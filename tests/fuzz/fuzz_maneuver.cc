// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the maneuver YAML loader, against the shipped NPS AUV II; a maneuver that
// loads is also run for a moment, which must end or report a divergence.
#include <cmath>

#include "fuzz_common.h"
#include "io/maneuver_io.h"
#include "io/vehicle_io.h"
#include "model/maneuver.h"
#include "model/simulator.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const subsim::Vehicle v = subsim::load_vehicle(SUBSIM_DATASETS "/vehicles/nps_auv2.yaml");
  const std::string& p = subsim::fuzz::write_input(data, size, ".yaml");
  subsim::fuzz::expect_clean([&] {
    const subsim::Maneuver m = subsim::load_maneuver(p, v);
    subsim::fuzz::check(m.duration > 0 && m.dt > 0 && m.output_dt > 0, "positive times");
    subsim::SimSettings s;
    s.duration = std::min(m.duration, 2.0);
    s.dt = std::max(m.dt, 0.01);
    s.output_dt = std::max(m.output_dt, 0.5);
    try {
      const auto tr = subsim::simulate(v, m, s);
      for (const auto& r : tr.rows)
        for (double x : r) subsim::fuzz::check(std::isfinite(x), "finite trajectory (else a DivergenceError)");
    } catch (const subsim::DivergenceError&) {
    }
  });
  return 0;
}
