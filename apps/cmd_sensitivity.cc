// SPDX-License-Identifier: BSD-3-Clause
// `subsim sensitivity`: coefficients ranked by how much they move a maneuver (docs/sensitivity.md).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "datasets/catalog.h"
#include "io/maneuver_io.h"
#include "io/vehicle_io.h"
#include "model/maneuver.h"
#include "sensitivity/config.h"
#include "sensitivity/sensitivity.h"

namespace subsim::cli {

int cmd_sensitivity(int argc, char** argv) {
  po::options_description d("sensitivity options");
  d.add_options()("config", po::value<std::string>(),
                  "study file with every option (docs/sensitivity.md); the options below override it")(
      "vehicle", po::value<std::string>(), "vehicle file or shipped name")("maneuver", po::value<std::string>(),
                                                                           "maneuver file or shipped name")(
      "method", po::value<std::string>(), "oat | local | morris | sobol (default oat)")(
      "model", po::value<std::string>(), "revised | augmented (default revised)")(
      "params", po::value<std::string>(), "comma-separated coefficients (default: every nonzero one the model uses)")(
      "metrics", po::value<std::string>(),
      "comma-separated metrics (default: the maneuver kind's, docs/sensitivity.md)")(
      "kind", po::value<std::string>(), "maneuver kind for the default metrics (default: inferred)")(
      "percent", po::value<double>(), "oat step and morris/sobol half-range in % of each value (default 10)")(
      "trajectories", po::value<int>(), "morris: trajectories r (default 10)")("levels", po::value<int>(),
                                                                               "morris: grid levels, even (default 4)")(
      "samples", po::value<int>(), "sobol: base samples N, runs N (k + 2) (default 512)")(
      "replicates", po::value<int>(),
      "sobol: randomised replicates R, N/R samples each; the intervals come from them (default 8)")(
      "bootstrap", po::value<int>(),
      "resamples for the 95 % intervals of morris, and of sobol with --replicates 1 (default 500)")(
      "seed", po::value<std::uint64_t>(), "random seed of the Morris design and the bootstrap (default 1)")(
      "max-runs", po::value<double>(), "refuse a study of more runs than this (default 1e7)")(
      "threads", po::value<int>(), "worker threads (default: every core); results do not depend on it")(
      "duration", po::value<double>(), "run length in s (default: the maneuver's)")(
      "set", po::value<std::vector<std::string>>()->composing(), "override: DOC.KEY.PATH=VALUE")(
      "progress", "show a progress bar on stderr even when it is not a terminal")("no-plots", "do not run gnuplot")(
      "plot-format", po::value<std::string>()->default_value("png"), "figures as png | svg");
  add_report_options(d);
  auto vm =
      parse("sensitivity", d, argc, argv,
            "(--config study.yaml | --vehicle V --maneuver M) --method oat|local|morris|sobol --out DIR [options]");
  SensConfig cfg;
  if (vm.count("config")) cfg = load_sensitivity_config(vm["config"].as<std::string>());
  SensSettings s = cfg.settings;
  if (vm.count("vehicle")) cfg.vehicle = vm["vehicle"].as<std::string>();
  if (vm.count("maneuver")) cfg.maneuver = vm["maneuver"].as<std::string>();
  if (!cfg.vehicle) throw Usage("give --vehicle or a study file with `vehicle:`");
  if (!cfg.maneuver) throw Usage("give --maneuver or a study file with `maneuver:`");
  if (vm.count("method")) {
    const auto m = method_of_name(vm["method"].as<std::string>());
    if (!m) throw Usage("--method: expected oat, local, morris or sobol, got `" + vm["method"].as<std::string>() + "`");
    s.method = *m;
  }
  s.sim.model = vm.count("model") ? model_kind(vm) : cfg.model.value_or(ModelKind::Revised);
  if (vm.count("params")) s.params = parse_name_list(vm["params"].as<std::string>(), "--params");
  if (vm.count("metrics")) s.metrics = parse_name_list(vm["metrics"].as<std::string>(), "--metrics");
  if (vm.count("kind")) {
    s.kind = kind_of_name(vm["kind"].as<std::string>());
    if (!s.kind)
      throw Usage(
          "--kind: expected turn, turn_reversal, zigzag, vertical_zigzag, depth_change, crashback, rise, sink, "
          "heading_change or generic");
  }
  if (vm.count("percent")) s.percent = vm["percent"].as<double>();
  if (vm.count("trajectories")) s.trajectories = vm["trajectories"].as<int>();
  if (vm.count("levels")) s.levels = vm["levels"].as<int>();
  if (vm.count("samples")) {
    const int n = vm["samples"].as<int>();
    if (n < 8) throw Usage("--samples: expected at least 8");
    s.samples = static_cast<size_t>(n);
  }
  if (vm.count("max-runs")) {
    const double x = vm["max-runs"].as<double>();
    if (!(x >= 1) || !std::isfinite(x)) throw Usage("--max-runs: expected a positive number");
    s.max_runs = x;
  }
  if (vm.count("bootstrap")) s.bootstrap = vm["bootstrap"].as<int>();
  if (vm.count("replicates")) {
    s.replicates = vm["replicates"].as<int>();
    if (s.replicates < 1) throw Usage("--replicates: expected a count >= 1");
  }
  if (vm.count("seed")) s.seed = vm["seed"].as<std::uint64_t>();
  if (vm.count("threads")) s.threads = vm["threads"].as<int>();
  if (s.threads < 0) throw Usage("--threads: expected 0 (every core) or a positive count");
  if (vm.count("duration")) cfg.duration = vm["duration"].as<double>();
  if (cfg.duration) {
    if (!(*cfg.duration > 0) || !std::isfinite(*cfg.duration)) throw Usage("--duration: expected a positive number");
    s.sim.duration = *cfg.duration;
  }
  s.progress = vm.count("progress") > 0 || isatty(fileno(stderr));
  const auto ov = overrides_of(vm);
  const Vehicle veh = load_vehicle(resolve_vehicle(*cfg.vehicle), ov);
  const Maneuver man = load_maneuver(resolve_maneuver(*cfg.maneuver), veh, ov);
  // As `simulate`: --model, else the study file's, else the maneuver's `model:`.
  if (!vm.count("model") && !cfg.model && man.model) s.sim.model = *man.model;
  const std::string out = vm["out"].as<std::string>();
  ReportDir rd(out, "sensitivity", vm.count("force") > 0);  // checked before the study, written as a whole after it
  if (subsim_parse_only) return 0;
  const auto t0 = std::chrono::steady_clock::now();
  const SensResult r = run_sensitivity(veh, man, s);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rd.begin();
  rd.write("report.json", sensitivity_report_json(r).dump(2) + "\n");
  rd.write("report.md", sensitivity_report_markdown(r));
  for (const auto& [name, text] : sensitivity_plot_files(r)) {
    if (is_csv(name))
      write_table(rd, name, text, veh.units,
                  "local sensitivities of " + man.name + " on " + veh.name + " (subsim sensitivity)");
    else
      rd.write(name, name == "plots.gp" ? plot_script_for(text, plot_format(vm)) : text);
  }
  draw_and_commit(rd, vm, "sensitivity");
  std::printf(
      "sensitivity %s of %s on %s (%s): %zu parameters, %zu runs (%zu failed or undefined) in %.1f s on %d threads; "
      "report in %s/report.md\n",
      method_name(r.method), man.name.c_str(), veh.name.c_str(), kind_name(r.kind), r.params.size(), r.runs,
      r.failures.size(), secs, resolve_threads(s.threads), out.c_str());
  for (size_t k = 0; k < r.metrics.size(); ++k) {
    const auto idx = ranking(r, k);
    std::printf("  %-20s", metric_table()[static_cast<int>(r.metrics[k])].name);
    for (size_t n = 0; n < idx.size() && n < 4; ++n)
      std::printf(" %s (%.3g)", r.params[idx[n]].name.c_str(), rank_value(r, k, idx[n]));
    std::printf("\n");
  }
  return 0;
}

}  // namespace subsim::cli
