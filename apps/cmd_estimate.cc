// SPDX-License-Identifier: BSD-3-Clause
// `subsim estimate`: a vehicle file from a geometry file (docs/estimation.md).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "datasets/catalog.h"
#include "estimation/estimate.h"
#include "io/vehicle_io.h"

namespace subsim::cli {

int cmd_estimate(int argc, char** argv) {
  po::options_description d("estimate options");
  d.add_options()("geometry", po::value<std::string>()->required(),
                  "geometry file or shipped name (datasets/geometry)")("out", po::value<std::string>()->required(),
                                                                       "the vehicle file to write");
  auto vm = parse("estimate", d, argc, argv, "--geometry G --out vehicle.yaml");
  const std::string out = vm["out"].as<std::string>();
  const Geometry g = load_geometry(resolve_geometry(vm["geometry"].as<std::string>()));
  check_output_file(out);
  if (subsim_parse_only) return 0;
  const Estimates e = estimate_coefficients(g);
  const std::string text = estimated_vehicle_yaml(g, e);
  // The file must load as a vehicle before it replaces anything.
  write_file_atomic(out, text, [](const std::string& written) { load_vehicle(written); });
  std::printf("estimate %s: %zu coefficients from the geometry to %s (hull volume %.6g, fin lift slope %.3g /rad)\n",
              g.name.c_str(), e.coefficients.size(), out.c_str(), e.volume, e.lift_slope);
  for (const auto& n : e.propeller_notes) std::printf("  propeller: %s\n", n.c_str());
  for (const auto& n : e.not_estimated) std::printf("  not estimated: %s\n", n.c_str());
  return 0;
}

}  // namespace subsim::cli
