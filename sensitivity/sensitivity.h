// SPDX-License-Identifier: BSD-3-Clause
// `subsim sensitivity`: how much each coefficient moves a maneuver (docs/sensitivity.md).
//
// Four methods on the same parameters and metrics:
//   oat     each coefficient alone to −x % and +x % of its value (or to its bounds); the change of
//           every metric and the trajectory error against the nominal run (the thesis's ranking);
//   local   d metric / d ln c at the nominal point, exact by ceres::Jet through the integrator,
//           with the time-resolved channel sensitivities d y(t) / d ln c;
//   morris  elementary effects (μ*, μ, σ) over r trajectories on a grid of the ranges;
//   sobol   first-order and total indices by Saltelli sampling on a Sobol sequence, with
//           bootstrap intervals and a convergence check.
// Runs are spread over threads and reduced to their metrics as they finish (no trajectory is
// kept); the numbers do not depend on the thread count.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "model/simulator.h"
#include "sensitivity/metrics.h"
#include "sensitivity/sampling.h"

namespace subsim {

enum class SensMethod { Oat, Local, Morris, Sobol };
const char* method_name(SensMethod m);
std::optional<SensMethod> method_of_name(const std::string& s);

struct SensParameter {
  std::string name;
  int id = -1;
  double nominal = 0, lower = 0, upper = 0;  // primes
  bool bounded = false;                      // the range is the given bounds, not ±percent of the value
};

struct SensSettings {
  SensMethod method = SensMethod::Oat;
  std::vector<std::string> params;                          // empty: every nonzero coefficient the model uses
  std::map<std::string, std::pair<double, double>> bounds;  // primes; override ±percent
  std::vector<std::string> metrics;                         // empty: the maneuver kind's defaults
  std::optional<ManeuverKind> kind;                         // empty: inferred from the maneuver
  double percent = 10;                                      // oat step and morris/sobol half-range, % of the value
  int trajectories = 10, levels = 4;                        // morris
  size_t samples = 512;                                     // sobol base samples N, all replicates (runs: N (k + 2))
  int replicates = 8;                                       // sobol: randomised replicates R of N/R samples each
  int bootstrap = 500;                                      // resamples for the morris intervals (sobol with R = 1)
  uint64_t seed = 1;
  int threads = 0;  // 0: every core
  bool progress = false;
  SimSettings sim;
  // Refuse a study of more runs than this, before any run (each run keeps ~0.3 kB).
  double max_runs = 1e7;
};

struct FailedRun {
  size_t index = 0;
  std::vector<double> primes;  // the parameter values of the run
  std::string message;
};

struct OatEffect {
  // Metric change at value·(1 − percent/100) and value·(1 + percent/100); for a bounded
  // parameter, at its lower and upper bound.
  double minus = 0, plus = 0;
};

struct SensResult {
  SensMethod method = SensMethod::Oat;
  ManeuverKind kind = ManeuverKind::Generic;
  std::string vehicle, maneuver;
  Units units = Units::FootSlugSecond;  // the vehicle's (the figures' axis units)
  ModelKind model = ModelKind::Revised;
  double percent = 0;
  std::vector<SensParameter> params;
  std::vector<Metric> metrics;
  std::vector<double> nominal;  // the metrics on the nominal run
  size_t runs = 0;
  std::vector<FailedRun> failures;
  // oat: [metric][param]. The error norms are the trajectory errors of each changed run.
  std::vector<std::vector<OatEffect>> oat;
  // local: [metric][param], d metric / d ln c (metric units per 100 % change); and per output
  // row and channel of `local_channels`, d y / d ln c ([param][row][channel]).
  std::vector<std::vector<double>> local;
  std::vector<double> times;
  std::vector<Column> local_channels;
  std::vector<std::vector<std::vector<double>>> local_series;
  std::vector<std::vector<double>> local_rms;  // [channel][param]: RMS over the rows
  // morris: per metric; sobol: per metric.
  int trajectories = 0, levels = 0;
  size_t samples = 0;
  int replicates = 0;
  std::vector<MorrisIndices> morris;
  std::vector<SobolIndices> sobol;
};

// The metrics of these names (empty: the kind's defaults, with the closed-loop ones of the
// maneuver's autopilot). Throws InputError for an unknown name, listing the known ones; `who`
// opens the message.
std::vector<Metric> study_metrics(const std::vector<std::string>& names, ManeuverKind kind, const Maneuver& m,
                                  const char* who);

// The parameters of a study: names checked, ranges from bounds or ±percent (a zero coefficient
// needs bounds). Throws InputError.
std::vector<SensParameter> sensitivity_parameters(const Vehicle& v, const SensSettings& s);

// Runs the study. Throws InputError on bad settings, DivergenceError if the nominal run diverges.
SensResult run_sensitivity(const Vehicle& v, const Maneuver& m, const SensSettings& s);

// The rank key of parameter p for metric index k (|effect|, |d/d ln c|, μ*, or ST).
double rank_value(const SensResult& r, size_t k, size_t p);
// Parameter indices ordered by rank_value, largest first (ties by name).
std::vector<size_t> ranking(const SensResult& r, size_t k);

// The whole trajectory differentiated by chosen coefficients: d column / d prime at every output
// row, exact by ceres::Jet through the integrator (its events and limits included), kJetChunk
// coefficients per run in parallel (the same numbers for any thread count). Units: the column's
// per unit of the coefficient's prime (its nondimensional value in the vehicle file). Throws
// InputError for an unknown coefficient, DivergenceError when the run diverges.
struct TrajectoryDerivatives {
  std::vector<std::string> params;
  Trajectory<double> nominal;
  std::vector<std::vector<std::array<double, kColumnCount>>> d;  // [param][row][column]
};
TrajectoryDerivatives trajectory_derivatives(const Vehicle& v, const Maneuver& m, const SimSettings& s,
                                             const std::vector<std::string>& params, int threads = 0);

nlohmann::ordered_json sensitivity_report_json(const SensResult& r);
std::string sensitivity_report_markdown(const SensResult& r);
// Data files (name → text) and a gnuplot script drawing them: tornado (oat, local), μ*–σ
// (morris), S1/ST bars with intervals (sobol).
std::map<std::string, std::string> sensitivity_plot_files(const SensResult& r);

}  // namespace subsim
