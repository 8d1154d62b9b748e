// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the trial measurement CSV reader, with column mappings: leading lines
// `#map CHANNEL[:UNIT]=EXPR` are parsed as mappings (parse_mapping) and the rest is the CSV.
#include <cmath>
#include <string>
#include <vector>

#include "fitting/measurements.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> maps;
  while (text.rfind("#map ", 0) == 0) {
    const size_t nl = text.find('\n');
    maps.push_back(text.substr(5, nl == std::string::npos ? std::string::npos : nl - 5));
    text = nl == std::string::npos ? std::string() : text.substr(nl + 1);
  }
  const std::string& p = subsim::fuzz::write_input(reinterpret_cast<const uint8_t*>(text.data()), text.size(), ".csv");
  subsim::fuzz::expect_clean([&] {
    subsim::MeasurementFormat f;
    for (const auto& m : maps) f.mappings.push_back(subsim::parse_mapping(m, "fuzz"));
    f.units = size % 2 ? subsim::Units::SI : subsim::Units::FootSlugSecond;
    const subsim::Measurements m = subsim::load_measurements(p, f);
    subsim::fuzz::check(m.values.size() == m.channels.size(), "one value column per channel");
    for (size_t i = 1; i < m.t.size(); ++i) subsim::fuzz::check(m.t[i] > m.t[i - 1], "increasing time");
    for (double t : m.t) subsim::fuzz::check(std::isfinite(t), "finite time");
    for (const auto& col : m.values) {
      subsim::fuzz::check(col.size() == m.t.size(), "full columns");
      for (double v : col) subsim::fuzz::check(std::isnan(v) || std::isfinite(v), "a value is finite or missing");
    }
  });
  return 0;
}
