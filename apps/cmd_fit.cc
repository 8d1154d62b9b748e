// SPDX-License-Identifier: BSD-3-Clause
// `subsim fit`: coefficients from trials, with the goodness-of-fit verdict (docs/fitting.md).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "fitting/fit.h"
#include "fitting/fit_config.h"
#include "fitting/measurements.h"
#include "io/provenance.h"
#include "model/terms.h"

namespace subsim::cli {

namespace {

// The options of `subsim fit`: every key of a fit file, and what only the command line has.
void add_fit_options(po::options_description& d) {
  d.add_options()("config", po::value<std::string>(),
                  "fit file with every option (docs/fitting.md); the options below override it")(
      "vehicle", po::value<std::string>(), "vehicle file or shipped name (the starting values)")(
      "trial", po::value<std::vector<std::string>>()->composing(),
      "MANEUVER=DATA.csv: a maneuver (file or shipped name) and its measurements (repeatable; added to the fit "
      "file's)")("map", po::value<std::vector<std::string>>()->composing(),
                 "CHANNEL[:UNIT]=EXPR: a channel (or t) of the --trial logs from their columns, e.g. psi=heading_deg, "
                 "z:ft=depth_ft, dr=0.5*upper+0.5*lower, t=time-1000 (repeatable)")(
      "time-zero", po::value<std::string>(), "first: shift each --trial log's time so that its first row is t = 0")(
      "clip", "leave out samples outside the simulated span instead of refusing them")(
      "free", po::value<std::string>(), "comma-separated coefficients to fit (replaces the fit file's)")(
      "sensors", po::value<std::string>(),
      "take each channel's σ and sensor position from this sensor file or shipped name")(
      "start-from", po::value<std::string>(),
      "start each free coefficient at this vehicle file's value (e.g. subsim estimate's) instead of --vehicle's; a "
      "fit file's `initial:` still wins")(
      "priors-from", po::value<std::string>(),
      "a Gaussian prior on each free coefficient from this vehicle file's `priors:` (subsim estimate's): mean its "
      "value, σ its method's error")(
      "sigma", po::value<std::vector<std::string>>()->composing(),
      "CHANNEL=VALUE: measurement σ of a channel in its output unit (default 1, or --sensors; repeatable)")(
      "loss", po::value<std::string>(),
      "robust loss per sample: none | huber | cauchy | soft_l1 (threshold: --loss-scale)")(
      "loss-scale", po::value<double>(), "the robust loss's threshold in σ (default 1.5)")(
      "huber", po::value<double>(), "Huber loss per sample with this threshold in σ (= --loss huber --loss-scale H)")(
      "model", po::value<std::string>(), "revised | augmented (default revised)")("max-iterations", po::value<int>(),
                                                                                  "Ceres iterations (default 100)")(
      "duration", po::value<double>(), "fit the first S seconds of every trial (default: each log's span)")(
      "set", po::value<std::vector<std::string>>()->composing(),
      "override: DOC.KEY.PATH=VALUE (added to the fit file's)")(
      "tie", po::value<std::vector<std::string>>()->composing(),
      "COEF=LEADER or COEF=FACTOR*LEADER: hold COEF at a multiple of the free LEADER (repeatable)")(
      "bias", po::value<std::string>(), "comma-separated channels whose constant sensor bias is estimated per trial")(
      "current", po::value<std::string>(), "water current estimated per trial: north,east or north,east,down")(
      "initial-state", po::value<std::string>(),
      "comma-separated initial-state offsets estimated per trial (u v w p q r phi theta psi z)")(
      "inputs", po::value<std::string>(),
      "logged channels that drive the simulation: dr,dss,dsp,db,rpm or none (default: the control-surface angles the "
      "trials have)")("segment", po::value<double>(),
                      "multiple shooting: segments of S seconds, each from its own estimated start state")(
      "multistart", po::value<int>(), "also fit from N starts of a Latin hypercube inside the bounds; report the best")(
      "seed", po::value<std::uint64_t>(), "seed of the multistart design (default 1)")(
      "cross-validate", "leave-one-trial-out prediction error per channel")(
      "strict", "exit with code 5 when the goodness of fit is a misfit (code 4 when the fit did not converge)")(
      "no-plots", "do not run gnuplot")("plot-format", po::value<std::string>()->default_value("png"),
                                        "figures as png | svg")(
      "verbose", "print Ceres's own table per iteration (on standard error)")(
      "progress", "one line per iteration on stderr even when it is not a terminal");
  add_report_options(d);
}

// A fit file (--config) with the command line's options over it.
FitConfig fit_config_of(const po::variables_map& vm) {
  FitConfig cfg;
  if (vm.count("config")) cfg = load_fit_config(vm["config"].as<std::string>());
  if (vm.count("vehicle")) cfg.vehicle = vm["vehicle"].as<std::string>();
  if (vm.count("set"))
    for (const auto& e : vm["set"].as<std::vector<std::string>>()) cfg.set.push_back(e);
  MeasurementFormat cli_format;
  if (vm.count("map"))
    for (const auto& e : vm["map"].as<std::vector<std::string>>())
      cli_format.mappings.push_back(parse_mapping(e, "--map"));
  if (vm.count("time-zero")) {
    if (vm["time-zero"].as<std::string>() != "first") throw Usage("--time-zero: expected `first`");
    cli_format.time_zero_first = true;
  }
  if (vm.count("trial"))
    for (const auto& spec : vm["trial"].as<std::vector<std::string>>()) {
      const auto eq = spec.find('=');
      if (eq == std::string::npos) throw Usage("--trial: expected MANEUVER=DATA.csv, got `" + spec + "`");
      cfg.trials.push_back({spec.substr(0, eq), spec.substr(eq + 1), cli_format, {}});
    }
  if (vm.count("free")) {
    cfg.free.clear();
    for (const auto& n : parse_name_list(vm["free"].as<std::string>(), "--free")) {
      if (!term_id(n)) throw Usage("--free: unknown coefficient `" + n + "`");
      FreeCoefficient c;
      c.name = n;
      cfg.free.push_back(c);
    }
  }
  if (vm.count("sensors")) cfg.sensors = vm["sensors"].as<std::string>();
  if (vm.count("priors-from")) cfg.priors_from = vm["priors-from"].as<std::string>();
  if (vm.count("start-from")) cfg.start_from = vm["start-from"].as<std::string>();
  if (vm.count("sigma")) {
    std::vector<Column> given;
    for (const auto& e : vm["sigma"].as<std::vector<std::string>>()) {
      const auto eq = e.find('=');
      const auto c = eq == std::string::npos ? std::nullopt : column_of(e.substr(0, eq));
      if (!c) throw Usage("--sigma: expected CHANNEL=VALUE with a subsim channel, got `" + e + "`");
      char* end = nullptr;
      const std::string num = e.substr(eq + 1);
      const double v = std::strtod(num.c_str(), &end);
      if (num.empty() || *end != '\0') throw Usage("--sigma " + e + ": expected a number");
      if (std::find(given.begin(), given.end(), *c) != given.end())
        throw Usage("--sigma: `" + e.substr(0, eq) + "` is given twice; give each channel's σ once");
      given.push_back(*c);
      cfg.sigma[*c] = v;
    }
  }
  if (vm.count("huber") && vm.count("loss")) throw Usage("give either --huber or --loss");
  if (vm.count("huber")) cfg.loss = parse_loss("huber", vm["huber"].as<double>(), "--huber");
  if (vm.count("loss"))
    cfg.loss = parse_loss(vm["loss"].as<std::string>(), vm.count("loss-scale") ? vm["loss-scale"].as<double>() : 1.5,
                          "--loss");
  else if (vm.count("loss-scale"))
    throw Usage("--loss-scale needs --loss");
  if (vm.count("max-iterations")) cfg.max_iterations = vm["max-iterations"].as<int>();
  if (vm.count("model")) cfg.model = model_kind(vm);
  if (vm.count("duration")) cfg.duration = vm["duration"].as<double>();
  if (vm.count("tie"))
    for (const auto& e : vm["tie"].as<std::vector<std::string>>()) cfg.ties.push_back(parse_tie(e, "--tie"));
  if (vm.count("bias")) cfg.bias = parse_channel_list(vm["bias"].as<std::string>(), "--bias");
  if (vm.count("current")) cfg.current = parse_current(vm["current"].as<std::string>(), "--current");
  if (vm.count("initial-state"))
    cfg.initial_state = parse_initial_state(vm["initial-state"].as<std::string>(), "--initial-state");
  if (vm.count("inputs")) cfg.inputs = parse_inputs(vm["inputs"].as<std::string>(), "--inputs");
  if (vm.count("clip")) cfg.clip = true;
  if (vm.count("segment")) cfg.segment = vm["segment"].as<double>();
  if (vm.count("multistart")) cfg.multistart = vm["multistart"].as<int>();
  if (vm.count("seed")) cfg.seed = vm["seed"].as<std::uint64_t>();
  if (vm.count("cross-validate")) cfg.cross_validate = true;
  // A rule broken by an option names the option; by a key of the --config file, the file's key.
  validate(cfg, FitSource::CommandLine, [&](std::string key) {
    std::replace(key.begin(), key.end(), '_', '-');
    if (vm.count(key)) return "--" + key;
    std::replace(key.begin(), key.end(), '-', '_');
    return cfg.file + ": " + key;
  });
  return cfg;
}

// What a fit prints after its report is in place: the verdict and its reasons, each estimate
// with its σ (inflated on a misfit) and prior, the determined combinations, ties and per-trial
// parameters.
void print_fit(const FitResult& r, const std::string& out) {
  std::printf("fit: %s after %d iterations, cost %.6g -> %.6g; report in %s/report.md\n",
              r.converged ? "converged" : "NOT converged", r.iterations, r.cost_initial, r.cost_final, out.c_str());
  std::printf("%s\n", verdict_line(r).c_str());
  for (const auto& why : r.goodness.reasons) std::printf("  %s\n", why.c_str());
  for (const auto& h : r.goodness.hints) std::printf("Likely cause: %s\n", h.c_str());
  for (const auto& t : r.trials)
    for (const auto& f : t.initial_from_log) std::printf("  %s: start %s\n", t.trial.c_str(), f.c_str());
  for (size_t k = 0; k < r.names.size(); ++k) {
    std::printf("  %-8s %.8g -> %.8g ± %.3g", r.names[k].c_str(), r.initial[k], r.estimate[k], r.std_error[k]);
    if (r.goodness.misfit) std::printf(" (inflated ± %.3g)", r.std_error[k] * r.goodness.inflation);
    if (k < r.prior_sigma.size() && std::isfinite(r.prior_sigma[k]))
      std::printf("  (prior %.6g ± %.3g)", r.prior_mean[k], r.prior_sigma[k]);
    std::printf("%s\n", unidentifiable(r, k) ? "  (not determined)" : "");
  }
  for (const auto& c : r.combinations)
    std::printf("  %s is determined: %.6g ± %.3g\n", combination_text(c).c_str(), c.value, c.std_error);
  for (size_t k = 0; k < r.tied_names.size(); ++k)
    std::printf("  %-8s %.8g (tied)\n", r.tied_names[k].c_str(), r.tied_values[k]);
  for (const auto& p : r.trial_parameters)
    std::printf("  %s:%s %.6g ± %.3g\n", p.trial.c_str(), p.name.c_str(), p.estimate, p.std_error);
}

}  // namespace

int cmd_fit(int argc, char** argv) {
  po::options_description d("fit options");
  add_fit_options(d);
  auto vm = parse("fit", d, argc, argv,
                  "(--config fit.yaml | --vehicle V --trial M=DATA.csv --free NAMES) --out DIR [options]");
  const FitConfig cfg = fit_config_of(vm);
  PreparedFit prep = prepare_fit(cfg);
  const std::string& vpath = prep.vehicle_path;
  const std::vector<Override>& ov = prep.overrides;
  const Vehicle& veh = prep.vehicle;
  const std::vector<FitTrial>& trials = prep.trials;
  FitSettings& s = prep.settings;
  if (!prep.without_prior.empty()) {
    std::string names;
    for (const auto& n : prep.without_prior) names += (names.empty() ? "" : ", ") + n;
    std::fprintf(stderr, "fit: note: %s has no prior for %s (fitted without one)\n", cfg.priors_from->c_str(),
                 names.c_str());
  }
  if (!prep.without_start.empty()) {
    std::string names;
    for (const auto& n : prep.without_start) names += (names.empty() ? "" : ", ") + n;
    std::fprintf(stderr, "fit: note: %s does not give %s (started from the vehicle's value)\n", cfg.start_from->c_str(),
                 names.c_str());
  }
  s.verbose = vm.count("verbose") > 0;
  s.progress = vm.count("progress") > 0 || isatty(fileno(stderr));
  // The output folder must be writable before any work (a fit can take minutes).
  const std::string out = vm["out"].as<std::string>();
  ReportDir rd(out, "fit", vm.count("force") > 0);
  if (subsim_parse_only) return 0;
  std::optional<Multistart> ms;
  const FitResult r = run_fit(veh, trials, s, cfg.multistart, cfg.seed.value_or(1), &ms);
  nlohmann::ordered_json report = fit_report_json(r, veh);
  std::string md = fit_report_markdown(r, veh);
  if (ms) {
    report["multistart"] = multistart_json(*ms);
    md += multistart_markdown(*ms);
    std::printf(
        "multistart: %zu fits, %zu distinct optima among the converged; reporting the best, start %zu (cost %.6g)\n",
        ms->fits.size(), ms->distinct, ms->best, r.cost_final);
  }
  if (cfg.cross_validate) {
    const auto cv = cross_validate(veh, trials, s, r);
    report["cross_validation"] = cross_validation_json(cv);
    md += cross_validation_markdown(cv);
  }
  std::vector<TrialCurves> curves;
  for (const auto& t : trials) curves.push_back(trial_curves(veh, t, s, r));
  rd.begin();
  for (const auto& c : curves)
    write_table(rd, "fit_" + c.trial + ".csv", trial_curves_csv(c), veh.units,
                "trial " + c.trial + ": measured, starting and fitted channels at the sample times (subsim fit)");
  rd.write("plots.gp", plot_script_for(fit_plots_gp(curves, veh.units), plot_format(vm)));
  std::vector<std::string> header = {
      "Fitted vehicle: " + vpath + " with the estimates of the report.json beside this file.",
      r.goodness.misfit ? "The fit is a MISFIT (report.md): use these values with care."
                        : "Goodness of fit: consistent (report.md)."};
  for (const auto& e : cfg.set) header.push_back("--set " + e + " applied.");
  const std::string fitted = fitted_vehicle_yaml(vpath, ov, veh, fitted_values(r, s), header);
  // The fitted vehicle's identity, checked by predict (an edited file is not the fit).
  report["fitted_vehicle"] = fitted_vehicle_record(fitted);
  rd.write("report.json", report.dump(2) + "\n");
  rd.write("report.md", md);
  rd.write("fitted_vehicle.yaml", fitted);
  draw_and_commit(rd, vm, "fit");
  print_fit(r, out);
  if (!r.converged) return kExitNotConverged;
  if (r.goodness.misfit && vm.count("strict")) return kExitMisfit;
  return 0;
}

}  // namespace subsim::cli
