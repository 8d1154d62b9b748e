// SPDX-License-Identifier: BSD-3-Clause
// Helpers shared by the tests: shipped file paths and small vehicle edits.
#pragma once

#include <initializer_list>
#include <string>
#include <utility>

#include "io/vehicle_io.h"
#include "model/simulator.h"
#include "model/terms.h"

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

// A vehicle built in code (no file): 10 length units long, weight = buoyancy = 2000, the given
// primes and every other coefficient 0.
inline Vehicle vehicle_in_code(std::initializer_list<std::pair<const char*, double>> primes) {
  Vehicle v;
  v.name = "in code";
  v.length = 10;
  v.weight = v.buoyancy = 2000;
  v.ixx = 50, v.iyy = v.izz = 800;
  v.prime.assign(term_count(), 0.0);
  v.given.assign(term_count(), false);
  for (const auto& [n, x] : primes) v.prime[term_id_or_die(n)] = x;
  convert_primes(v);
  return v;
}

}  // namespace subsim::test
