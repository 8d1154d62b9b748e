// SPDX-License-Identifier: BSD-3-Clause
// `subsim verify`: evidence that a trajectory and its derivatives are the solution of the model,
// not artefacts of the step size (docs/verification.md).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "model/simulator.h"
#include "verification/cvodes.h"

namespace subsim {

struct VerifySettings {
  SimSettings sim;                  // model and overrides (mode is set per check)
  std::vector<std::string> params;  // coefficients for the sensitivity check
  std::vector<double> dts = {0.4, 0.2, 0.1, 0.05, 0.025, 0.0125};
  std::vector<double> rtols = {1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10};
  // The reference: CVODES Adams at rtol 1e-12. (At the BDF rtol 1e-10 the reference's own error,
  // 1.6e-8 m on the NPS AUV II turning circle, hides RK4's below Δt = 0.1 s.)
  double ref_rtol = 1e-12, ref_atol = 1e-14;
  bool ref_bdf = false;
};

struct VerifyReport {
  nlohmann::ordered_json json;  // everything, machine-readable (schema in docs/verification.md)
  std::string markdown;
  std::string convergence_dat, work_precision_dat, plots_gp;
  std::string slope_title;  // the convergence figure's statement of the observed slope
};

VerifyReport run_verification(const Vehicle& v, const Maneuver& m, const VerifySettings& s);

// Largest absolute difference of a channel between two trajectories on the same output times.
double max_difference(const Trajectory<double>& a, const Trajectory<double>& b, Column c);
double rms_difference(const Trajectory<double>& a, const Trajectory<double>& b, Column c);

}  // namespace subsim
