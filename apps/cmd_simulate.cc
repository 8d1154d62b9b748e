// SPDX-License-Identifier: BSD-3-Clause
// `subsim simulate`: a vehicle through a maneuver, the trajectory as CSV (docs/cli.md).
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "datasets/catalog.h"
#include "io/maneuver_io.h"
#include "io/trajectory_csv.h"
#include "io/vehicle_io.h"
#include "model/maneuver.h"
#include "verification/cvodes.h"

namespace subsim::cli {

int cmd_simulate(int argc, char** argv) {
  po::options_description d("simulate options");
  d.add_options()("vehicle", po::value<std::string>()->required(), "vehicle file or shipped name")(
      "maneuver", po::value<std::string>()->required(), "maneuver file or shipped name")(
      "model", po::value<std::string>(), "revised | augmented (default: the maneuver's, else revised)")(
      "mode", po::value<std::string>()->default_value("consistent"), "consistent | listing")(
      "dt", po::value<double>(), "RK4 step in s (default: the maneuver's, 0.05)")(
      "output-dt", po::value<double>(), "output interval in s (default: the maneuver's)")(
      "duration", po::value<double>(), "run length in s (default: the maneuver's)")(
      "integrator", po::value<std::string>()->default_value("rk4"), "rk4 | cvodes")(
      "rtol", po::value<double>()->default_value(1e-8), "cvodes relative tolerance")(
      "atol", po::value<double>()->default_value(1e-10), "cvodes absolute tolerance")(
      "method", po::value<std::string>()->default_value("bdf"), "cvodes method: bdf | adams")(
      "max-rows", po::value<double>(), "refuse a run of more output rows than this (default 2e6)")(
      "set", po::value<std::vector<std::string>>()->composing(),
      "override a scalar of either file: vehicle.KEY.PATH=VALUE or maneuver.KEY.PATH=VALUE (repeatable)")(
      "out", po::value<std::string>()->required(), "output CSV file, or - for standard output");
  auto vm = parse("simulate", d, argc, argv, "--vehicle V --maneuver M --out FILE.csv|- [options]");
  const auto integ = vm["integrator"].as<std::string>();
  if (integ != "rk4" && integ != "cvodes") throw Usage("--integrator: expected rk4 or cvodes, got `" + integ + "`");
  const auto method = vm["method"].as<std::string>();
  if (method != "bdf" && method != "adams") throw Usage("--method: expected bdf or adams, got `" + method + "`");
  CvodesSettings cs;
  cs.rtol = vm["rtol"].as<double>();
  cs.atol = vm["atol"].as<double>();
  cs.bdf = method == "bdf";
  if (!(cs.rtol > 0) || !(cs.atol > 0) || !std::isfinite(cs.rtol) || !std::isfinite(cs.atol))
    throw Usage("--rtol and --atol: expected positive numbers");
  // Below about 100 units in the last place of a double CVODES cannot meet a relative tolerance.
  if (!(cs.rtol >= 1e-14 && cs.rtol <= 0.5))
    throw Usage("--rtol: expected 1e-14 to 0.5 (a double carries 16 digits), got " + std::to_string(cs.rtol));
  const auto ov = overrides_of(vm);
  const Vehicle veh = load_vehicle(resolve_vehicle(vm["vehicle"].as<std::string>()), ov);
  const Maneuver man = load_maneuver(resolve_maneuver(vm["maneuver"].as<std::string>()), veh, ov);
  SimSettings s;
  s.model = man.model.value_or(ModelKind::Revised);
  if (vm.count("model")) s.model = model_kind(vm);
  const auto mode = vm["mode"].as<std::string>();
  if (mode != "consistent" && mode != "listing")
    throw Usage("--mode: expected consistent or listing, got `" + mode + "`");
  s.mode = mode == "listing" ? Mode::Listing : Mode::Consistent;
  auto positive = [&](const char* k) -> std::optional<double> {
    if (!vm.count(k)) return std::nullopt;
    const double x = vm[k].as<double>();
    if (!(x > 0) || !std::isfinite(x)) throw Usage(std::string("--") + k + ": expected a positive number");
    return x;
  };
  s.dt = positive("dt");
  s.output_dt = positive("output-dt");
  s.duration = positive("duration");
  if (const auto mr = positive("max-rows")) s.max_rows = static_cast<size_t>(std::min(*mr, 1e15));
  const std::string out = vm["out"].as<std::string>();
  const bool to_stdout = out == "-";
  if (!to_stdout) check_output_file(out);
  check_run(man, s);
  if (subsim_parse_only) return 0;
  CvodesStats stats;
  const Trajectory<double> tr = integ == "cvodes" ? simulate_cvodes(veh, man, s, cs, &stats) : simulate(veh, man, s);
  // With --out - the CSV is standard output and the summary goes to standard error.
  FILE* info = to_stdout ? stderr : stdout;
  if (to_stdout) {
    const std::string text = csv_text(tr);
    if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size() || std::fflush(stdout) != 0)
      throw OutputError({std::string("standard output: cannot write the trajectory: ") + std::strerror(errno)});
  } else {
    write_table(out, csv_text(tr), veh.units, man.name + " on " + veh.name + " (subsim simulate)");
  }
  const auto& last = tr.rows.back();
  std::fprintf(info, "%s on %s (%s, %s): %zu rows to %s; end t=%.2f s x=%.2f y=%.2f z=%.2f psi=%.2f deg u=%.3f\n",
               man.name.c_str(), veh.name.c_str(), s.model == ModelKind::Augmented ? "augmented" : "revised",
               mode.c_str(), tr.rows.size(), out.c_str(), last[cT], last[cX], last[cY], last[cZ], last[cPsi], last[cU]);
  if (integ == "cvodes")
    std::fprintf(info, "cvodes (%s, rtol %g, atol %g): %ld steps, %ld rhs evaluations, %ld restarts, %ld roots\n",
                 method.c_str(), cs.rtol, cs.atol, stats.steps, stats.rhs_evals, stats.restarts, stats.roots);
  return 0;
}

}  // namespace subsim::cli
