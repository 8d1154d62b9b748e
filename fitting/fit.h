// Coefficient identification by output-error least squares (Ceres), with the full simulator as
// the forward model and exact Jacobians by ceres::Jet through RK4.
//
// Each trial is one residual block that integrates once and emits all its residuals
// (simulated − measured)/σ at the measurement times; the free coefficients are one parameter
// block, scaled by their initial magnitudes so that coefficients of very different size are
// equally conditioned. Gaussian priors are extra residual blocks. A simulation that diverges for
// trial coefficients is a failed evaluation (Ceres shortens the step), never a NaN cost.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fitting/measurements.h"
#include "model/maneuver.h"
#include "model/simulator.h"

namespace ceres {
class CostFunction;
}

namespace subsim {

struct FreeCoefficient {
  std::string name;
  int id = -1;
  std::optional<double> initial;             // prime; default: the vehicle's value
  std::optional<double> lower, upper;        // primes
  std::optional<double> prior_mean, prior_sigma;  // primes
};

struct FitTrial {
  std::string name;
  Maneuver maneuver;
  Measurements data;
};

struct FitSettings {
  std::vector<FreeCoefficient> free;
  std::map<Column, double> sigma;  // per channel, output units; default 1
  double huber = 0;                // > 0: Huber loss with this threshold (in σ)
  int max_iterations = 100;
  SimSettings sim;
  bool verbose = false;
  bool numeric_jacobian = false;  // central differences by Ceres instead of Jets (benchmarks)
};

struct ChannelRms {
  std::string trial;
  Column channel;
  size_t samples = 0;
  double before = 0, after = 0;
};

struct FitResult {
  bool converged = false;
  std::string termination;
  int iterations = 0;
  int residual_evaluations = 0, jacobian_evaluations = 0;
  double solve_seconds = 0;  // Ceres's own time (the covariance and report come after)
  double cost_initial = 0, cost_final = 0;
  std::vector<std::string> names;
  std::vector<double> initial, estimate, std_error;  // primes
  bool covariance_ok = false;
  std::vector<std::vector<double>> correlation;
  std::vector<bool> at_bound;
  std::vector<double> singular_values;  // of the scaled, whitened Jacobian at the estimate
  double condition = 0;
  std::vector<std::string> suggested_drop;  // one coefficient per direction the data cannot see
  std::vector<ChannelRms> rms;
  size_t residuals = 0, skipped_samples = 0;
};

// Throws InputError for an unknown coefficient, a channel the trial lacks, or an empty fit.
FitResult fit_coefficients(const Vehicle& v, const std::vector<FitTrial>& trials,
                           const FitSettings& s);

// The residual block of one trial as the fit builds it (for the gradient checker), and the
// scaled parameters x of the vehicle's current values (x_j = c_j/|c_j|, so ±1).
ceres::CostFunction* trial_cost_function(const Vehicle& v, const FitTrial& t, const FitSettings& s,
                                         std::vector<double>* x0);

// The vehicle with the fitted primes (dimensional values recomputed).
Vehicle with_primes(const Vehicle& v, const std::vector<int>& ids, const std::vector<double>& primes);

// The vehicle file's text with the given coefficients' values replaced (comments and every other
// line kept; a coefficient absent from the file is appended to its `coefficients:` section).
std::string fitted_vehicle_yaml(const std::string& original_text, const std::vector<std::string>& names,
                                const std::vector<double>& primes);

}  // namespace subsim

#include <nlohmann/json.hpp>

namespace subsim {

// A coefficient is reported unidentifiable when its standard error exceeds its magnitude (or is
// not finite): the data do not determine it.
bool unidentifiable(const FitResult& r, size_t j);

// report.json (schema in docs/fitting.md) and report.md.
nlohmann::ordered_json fit_report_json(const FitResult& r, const Vehicle& v);
std::string fit_report_markdown(const FitResult& r, const Vehicle& v);

}  // namespace subsim
