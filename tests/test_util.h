// Helpers shared by the tests: shipped file paths and small vehicle edits.
#pragma once

#include <string>

#include "model/simulator.h"
#include "model/vehicle_io.h"

namespace subsim::test {

inline std::string vehicle_path(const std::string& name) {
  return std::string(SUBSIM_DATASETS) + "/vehicles/" + name + ".yaml";
}
inline std::string maneuver_path(const std::string& name) {
  return std::string(SUBSIM_DATASETS) + "/maneuvers/" + name + ".yaml";
}
inline std::string data_path(const std::string& name) {
  return std::string(SUBSIM_TEST_DATA) + "/" + name;
}

// Sets every coefficient of the given groups to zero (primes and dimensional values).
inline void zero_groups(Vehicle& v, std::initializer_list<Group> groups) {
  for (int i = 0; i < term_count(); ++i)
    for (Group g : groups)
      if (term_table()[i].group == g) v.prime[i] = 0.0;
  convert_primes(v);
}

}  // namespace subsim::test
