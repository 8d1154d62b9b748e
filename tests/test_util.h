// SPDX-License-Identifier: BSD-3-Clause
// Helpers shared by the tests: shipped file paths and small vehicle edits.
#pragma once

#include <string>

#include "io/vehicle_io.h"
#include "model/simulator.h"

namespace subsim::test {

// Built with AddressSanitizer (scripts/sanitize.sh): a few tests skip what the sanitizer makes
// impossible (an address-space limit) or far too slow to be worth it (long statistical runs whose
// code the other tests exercise under it).
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAsan = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAsan = true;
#else
constexpr bool kAsan = false;
#endif
#else
constexpr bool kAsan = false;
#endif

inline std::string vehicle_path(const std::string& name) {
  return std::string(SUBSIM_DATASETS) + "/vehicles/" + name + ".yaml";
}
inline std::string maneuver_path(const std::string& name) {
  return std::string(SUBSIM_DATASETS) + "/maneuvers/" + name + ".yaml";
}
inline std::string data_path(const std::string& name) { return std::string(SUBSIM_TEST_DATA) + "/" + name; }

// Sets every coefficient of the given groups to zero (primes and dimensional values).
inline void zero_groups(Vehicle& v, std::initializer_list<Group> groups) {
  for (int i = 0; i < term_count(); ++i)
    for (Group g : groups)
      if (term_table()[i].group == g) v.prime[i] = 0.0;
  convert_primes(v);
}

}  // namespace subsim::test
