// SPDX-License-Identifier: BSD-3-Clause
// `subsim vehicles` and `subsim maneuvers`: the shipped files with their descriptions.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "datasets/catalog.h"

namespace subsim::cli {

int cmd_list(int argc, char** argv, bool vehicles) {
  po::options_description d(vehicles ? "vehicles options" : "maneuvers options");
  parse(vehicles ? "vehicles" : "maneuvers", d, argc, argv, "");
  const auto list = vehicles ? shipped_vehicles() : shipped_maneuvers();
  for (const auto& e : list) std::printf("%-22s %s\n", e.name.c_str(), e.description.c_str());
  return 0;
}

}  // namespace subsim::cli
