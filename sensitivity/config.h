// SPDX-License-Identifier: BSD-3-Clause
// A sensitivity file (`subsim sensitivity --config study.yaml`): every option of a study, so that
// it can be rerun exactly. Paths are relative to the file; vehicle and maneuver may be shipped
// names. Loaded strictly (unknown keys are errors, with file, line and key path).
#pragma once

#include <optional>
#include <string>

#include "sensitivity/sensitivity.h"

namespace subsim {

struct SensConfig {
  std::string file;
  std::optional<std::string> vehicle, maneuver;
  std::optional<ModelKind> model;
  std::optional<double> duration;
  SensSettings settings;  // method, params, bounds, metrics, kind, percent, Morris and Sobol sizes
  bool has_method = false;
};

// Throws InputError listing every problem found.
SensConfig load_sensitivity_config(const std::string& path);

}  // namespace subsim
