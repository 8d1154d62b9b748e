// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the `--set DOC.PATH=VALUE` parser, and applying the override to a shipped
// vehicle (which must then load or fail with an InputError).
#include "fuzz_common.h"
#include "io/vehicle_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  subsim::fuzz::expect_clean([&] {
    const subsim::Override o = subsim::parse_override(text);
    subsim::fuzz::check(o.document == "vehicle" || o.document == "maneuver", "known document");
    if (o.document == "vehicle") subsim::load_vehicle(SUBSIM_DATASETS "/vehicles/remus100_chapter4.yaml", {o});
  });
  return 0;
}
