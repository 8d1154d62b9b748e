// SPDX-License-Identifier: BSD-3-Clause
// `subsim verify`: RK4 against CVODES, the derivative paths and invariants (docs/verification.md).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "datasets/catalog.h"
#include "io/maneuver_io.h"
#include "io/vehicle_io.h"
#include "model/maneuver.h"
#include "model/terms.h"
#include "verification/verify.h"

namespace subsim::cli {

int cmd_verify(int argc, char** argv) {
  po::options_description d("verify options");
  d.add_options()("vehicle", po::value<std::string>()->required(), "vehicle file or shipped name")(
      "maneuver", po::value<std::string>()->required(), "maneuver file or shipped name")(
      "model", po::value<std::string>()->default_value("revised"), "revised | augmented")(
      "params", po::value<std::string>()->default_value("YVU,NRU,ZWU,MQU"),
      "comma-separated coefficients for the sensitivity check (empty: skip it)")(
      "duration", po::value<double>(), "run length in s (default: the maneuver's)")(
      "set", po::value<std::vector<std::string>>()->composing(), "override: DOC.KEY.PATH=VALUE")(
      "no-plots", "do not run gnuplot")("plot-format", po::value<std::string>()->default_value("png"),
                                        "figures as png | svg");
  add_report_options(d);
  auto vm = parse("verify", d, argc, argv, "--vehicle V --maneuver M --out DIR [options]");
  const auto ov = overrides_of(vm);
  const Vehicle veh = load_vehicle(resolve_vehicle(vm["vehicle"].as<std::string>()), ov);
  const Maneuver man = load_maneuver(resolve_maneuver(vm["maneuver"].as<std::string>()), veh, ov);
  VerifySettings vs;
  vs.sim.model = model_kind(vm);
  if (vm.count("duration")) {
    const double x = vm["duration"].as<double>();
    if (!(x > 0) || !std::isfinite(x)) throw Usage("--duration: expected a positive number");
    vs.sim.duration = x;
  }
  for (const auto& name : parse_name_list(vm["params"].as<std::string>(), "--params", true)) {
    if (!term_id(name)) throw Usage("--params: " + unknown_coefficient_text(name));
    vs.params.push_back(name);
  }
  const std::string out = vm["out"].as<std::string>();
  ReportDir rd(out, "verify", vm.count("force") > 0);
  if (subsim_parse_only) return 0;
  const VerifyReport rep = run_verification(veh, man, vs);
  rd.begin();
  rd.write("report.md", rep.markdown);
  rd.write("report.json", rep.json.dump(2) + "\n");
  rd.write("convergence.dat", rep.convergence_dat);
  rd.write("work_precision.dat", rep.work_precision_dat);
  rd.write("plots.gp", plot_script_for(rep.plots_gp, plot_format(vm)));
  draw_and_commit(rd, vm, "verify");
  std::printf("verify %s on %s: report in %s/report.md\n", man.name.c_str(), veh.name.c_str(), out.c_str());
  for (const auto& c : rep.json["rk4_convergence"])
    if (!c["error"].is_null())
      std::printf("  RK4 dt %-7g error %-10.3g %s\n", c["dt"].get<double>(), c["error"].get<double>(),
                  c["order"].is_null() ? "(the largest step: no order yet)"
                                       : ("order " + std::to_string(c["order"].get<double>())).c_str());
  return 0;
}

}  // namespace subsim::cli
