// SPDX-License-Identifier: BSD-3-Clause
// `subsim synthesize`: a synthetic trial, the simulator sampled by a sensor model (docs/fitting.md).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "datasets/catalog.h"
#include "fitting/measurements.h"
#include "fitting/sensors.h"
#include "io/maneuver_io.h"
#include "io/vehicle_io.h"
#include "model/maneuver.h"

namespace subsim::cli {

int cmd_synthesize(int argc, char** argv) {
  po::options_description d("synthesize options");
  d.add_options()("vehicle", po::value<std::string>()->required(), "vehicle file or shipped name (the truth)")(
      "maneuver", po::value<std::string>()->required(), "maneuver file or shipped name")(
      "model", po::value<std::string>()->default_value("revised"), "revised | augmented")(
      "sensors", po::value<std::string>()->default_value("ins_dvl_depth"), "sensor file or shipped name")(
      "seed", po::value<std::uint64_t>()->default_value(1), "random seed")("duration", po::value<double>(),
                                                                           "run length in s (default: the maneuver's)")(
      "set", po::value<std::vector<std::string>>()->composing(), "override: DOC.KEY.PATH=VALUE")(
      "out", po::value<std::string>()->required(), "output CSV (t and the sensed channels)");
  auto vm = parse("synthesize", d, argc, argv, "--vehicle V --maneuver M --out trial.csv [options]");
  const auto ov = overrides_of(vm);
  const Vehicle veh = load_vehicle(resolve_vehicle(vm["vehicle"].as<std::string>()), ov);
  const Maneuver man = load_maneuver(resolve_maneuver(vm["maneuver"].as<std::string>()), veh, ov);
  const SensorModel sm = load_sensors(resolve_sensors(vm["sensors"].as<std::string>()), veh);
  SimSettings s;
  s.model = model_kind(vm);
  if (vm.count("duration")) s.duration = vm["duration"].as<double>();
  const std::string out = vm["out"].as<std::string>();
  check_output_file(out);
  check_run(man, s);
  if (subsim_parse_only) return 0;
  const Measurements m = synthesize(veh, man, s, sm, vm["seed"].as<std::uint64_t>());
  write_table(out, measurements_csv(m), veh.units,
              "synthetic trial: " + man.name + " on " + veh.name + " sensed by " + sm.name + " (subsim synthesize)");
  std::printf(
      "%s on %s sensed by %s (seed %llu): %zu sample times, %zu channels, %zu empty cells (not sampled or dropped) to "
      "%s\n",
      man.name.c_str(), veh.name.c_str(), sm.name.c_str(),
      static_cast<unsigned long long>(vm["seed"].as<std::uint64_t>()), m.t.size(), m.channels.size(), m.missing(),
      out.c_str());
  return 0;
}

}  // namespace subsim::cli
