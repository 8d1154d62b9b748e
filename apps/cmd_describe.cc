// SPDX-License-Identifier: BSD-3-Clause
// `subsim describe`: mass properties, stability indices and tuned autopilot gains of a vehicle.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "datasets/catalog.h"
#include "io/vehicle_io.h"
#include "model/autopilot.h"

namespace subsim::cli {

int cmd_describe(int argc, char** argv) {
  po::options_description d("describe options");
  d.add_options()("vehicle", po::value<std::string>()->required(), "vehicle file or shipped name")(
      "set", po::value<std::vector<std::string>>()->composing(), "override: vehicle.KEY.PATH=VALUE")(
      "json", "print JSON instead of text");
  auto vm = parse("describe", d, argc, argv, "--vehicle V [--json]");
  const Vehicle v =
      load_vehicle(resolve_vehicle(vm["vehicle"].as<std::string>()), vehicle_overrides_of(vm, "describe"));
  const auto si = stability_indices(v);
  const double disp_volume = v.buoyancy / (v.constants.rho * v.constants.g);
  nlohmann::ordered_json j;
  j["name"] = v.name;
  j["file"] = v.file;
  j["units"] = v.units == Units::SI ? "si" : "fss";
  j["length"] = v.length;
  j["mass"] = v.mass();
  j["weight"] = v.weight;
  j["buoyancy"] = v.buoyancy;
  j["displacement_volume"] = disp_volume;
  j["displacement_mass"] = disp_volume * v.constants.rho;
  j["w_minus_b"] = v.weight - v.buoyancy;
  j["bg"] = {v.cg[0] - v.cb[0], v.cg[1] - v.cb[1], v.cg[2] - v.cb[2]};
  j["m_prime"] = si.m_prime;
  j["gv"] = si.gv;
  j["gh"] = si.gh;
  j["hull_stations"] = v.hull.size();
  // The autopilot tuning rule at the design speed (or 0.3 L/s): docs/maneuvers.md.
  const double u_tune = v.design_speed > 0 ? v.design_speed : 0.3 * v.length;
  const AutopilotGains tuned = tuned_autopilot_gains(v, u_tune);
  nlohmann::ordered_json jg;
  auto put_gains = [&](const char* name, const std::optional<PidGains>& g, double unit) {
    if (g) jg[name] = {{"kp", g->kp / unit}, {"ki", g->ki / unit}, {"kd", g->kd / unit}};
  };
  put_gains("heading", tuned.heading, 1.0);
  put_gains("pitch", tuned.pitch, 1.0);
  put_gains("depth", tuned.depth, kDegToRad);
  put_gains("roll", tuned.roll, 1.0);
  j["autopilot_gains_tuned"] = {{"speed", u_tune}, {"gains", jg}};
  if (vm.count("json")) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  const bool s = v.units == Units::SI;
  const char* L = s ? "m" : "ft";
  const char* F = s ? "N" : "lbf";
  std::printf("vehicle        %s (%s)\n", v.name.c_str(), v.file.c_str());
  std::printf("length         %.4f %s\n", v.length, L);
  std::printf("mass           %.6g %s\n", v.mass(), s ? "kg" : "slug");
  std::printf("displacement   %.6g %s^3 (%.6g %s)\n", disp_volume, L, disp_volume * v.constants.rho, s ? "kg" : "slug");
  std::printf("W - B          %.6g %s\n", v.weight - v.buoyancy, F);
  std::printf("BG (x, y, z)   %.6g, %.6g, %.6g %s\n", v.cg[0] - v.cb[0], v.cg[1] - v.cb[1], v.cg[2] - v.cb[2], L);
  std::printf("m'             %.6f\n", si.m_prime);
  std::printf("G_v (vertical) %.6f  (%s)\n", si.gv, si.gv > 0 ? "stable" : "unstable");
  std::printf("G_h (horizon.) %.6f  (%s)\n", si.gh, si.gh > 0 ? "stable" : "unstable");
  std::printf("autopilot gains by the tuning rule at %.4g %s (docs/maneuvers.md; as autopilot_gains:):\n", u_tune,
              s ? "m/s" : "ft/s");
  for (const auto& [name, g] : jg.items())
    std::printf("  %-8s {kp: %.4g, ki: %.4g, kd: %.4g}\n", name.c_str(), g["kp"].get<double>(), g["ki"].get<double>(),
                g["kd"].get<double>());
  return 0;
}

}  // namespace subsim::cli
