// SPDX-License-Identifier: BSD-3-Clause
// SUNDIALS CVODES as a second integrator of the consistent-mode ODE, with forward
// sensitivities with respect to any coefficients (docs/verification.md).
//
// The same right-hand side as RK4 (detail::Runner<double>::rhs); inputs that are discontinuous
// at known times (schedule rows, buoyancy steps, the zig-zag start) are handled by stopping at
// them and restarting the solver; the zig-zag rudder flip is a root of g = d·(ψ − ψ0) − heading
// found by CVODES's root finding, after which the sensitivities get the event jump
// (f⁻ − f⁺)·dτ/dp. One SUNContext per call, so calls may run in parallel threads.
#pragma once

#include <string>
#include <vector>

#include "model/simulator.h"

namespace subsim {

struct CvodesSettings {
  double rtol = 1e-8;
  double atol = 1e-10;
  bool bdf = true;  // BDF with Newton and a dense linear solver; false: Adams
  long max_steps = 1000000;
};

struct CvodesStats {
  long steps = 0, rhs_evals = 0, jac_evals = 0, error_test_fails = 0, restarts = 0, roots = 0;
};

// Sensitivities of the state at every output row: ds[row][param][state index].
struct StateSensitivities {
  std::vector<int> params;  // term ids
  std::vector<std::vector<std::array<double, kStateSize>>> ds;
};

// Throws DivergenceError if the solver fails (the message names the time and the CVODES flag),
// std::invalid_argument for an unsupported configuration (listing mode, the sail vortex).
Trajectory<double> simulate_cvodes(const Vehicle& v, const Maneuver& m, const SimSettings& s, const CvodesSettings& cs,
                                   CvodesStats* stats = nullptr, const std::vector<int>* sens_params = nullptr,
                                   StateSensitivities* sens = nullptr);

}  // namespace subsim
