// libFuzzer target: the trial measurement CSV reader.
#include <cmath>

#include "fitting/measurements.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& p = subsim::fuzz::write_input(data, size, ".csv");
  subsim::fuzz::expect_clean([&] {
    const subsim::Measurements m = subsim::load_measurements(p);
    subsim::fuzz::check(m.values.size() == m.channels.size(), "one value column per channel");
    for (size_t i = 1; i < m.t.size(); ++i) subsim::fuzz::check(m.t[i] > m.t[i - 1], "increasing time");
    for (double t : m.t) subsim::fuzz::check(std::isfinite(t), "finite time");
    for (const auto& col : m.values) subsim::fuzz::check(col.size() == m.t.size(), "full columns");
  });
  return 0;
}
