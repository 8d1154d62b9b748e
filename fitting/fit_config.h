// A fit file (`subsim fit --config fit.yaml`): every option of a fit, so that it can be rerun
// exactly. Paths are relative to the fit file; vehicle, maneuver and sensor names may be shipped
// names. Loaded strictly (unknown keys are errors, with file, line and key path).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "fitting/fit.h"
#include "fitting/measurements.h"

namespace subsim {

struct FitTrialSpec {
  std::string maneuver;  // path or shipped name
  std::string data;      // measurement CSV path
  MeasurementFormat format;
};

struct FitConfig {
  std::string file;
  std::string vehicle;
  std::optional<std::string> sensors;  // σ source
  std::optional<ModelKind> model;
  std::optional<double> duration;
  std::optional<double> huber;
  std::optional<int> max_iterations;
  std::map<Column, double> sigma;
  std::vector<FreeCoefficient> free;
  std::vector<FitTrialSpec> trials;
  std::vector<Tie> ties;
  std::vector<Column> bias;
  std::vector<StateOffset> initial_state;
  std::optional<int> multistart;
  std::optional<std::uint64_t> seed;
  bool cross_validate = false;
  std::optional<std::vector<Column>> inputs;
  std::optional<double> segment;
};

// Throws InputError listing every problem found.
FitConfig load_fit_config(const std::string& path);

}  // namespace subsim
