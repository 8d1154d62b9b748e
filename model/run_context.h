// SPDX-License-Identifier: BSD-3-Clause
// What both runners (the consistent mode's and the listing's) build once per run: the model
// options of the run, the dynamics, the clock, the divergence check, the zig-zag and the initial
// rpm.
#pragma once

#include <vector>

#include "model/divergence_guard.h"
#include "model/dynamics.h"
#include "model/maneuver.h"
#include "model/run_clock.h"
#include "model/trajectory.h"
#include "model/vehicle.h"
#include "model/zigzag_event.h"

namespace subsim {
namespace detail {

template <typename T>
struct RunContext {
  RunContext(const Vehicle& vehicle, const Maneuver& maneuver, const SimSettings& s, const std::vector<T>& coef)
      : v(vehicle),
        m(maneuver),
        opt(options_for(vehicle, maneuver, s.mode, s.model)),
        dyn(vehicle, opt, coef, maneuver.motor),
        clock(maneuver, s),
        guard(vehicle.length, s.interrupted),
        zz(vehicle, maneuver) {
    check_run(maneuver, s);
    clock.breakpoints() = maneuver.breakpoints();
    const double u0 = maneuver.initial.u;
    rpm0 = maneuver.initial.rpm ? *maneuver.initial.rpm : 60.0 * dyn.steady_rps(u0);
  }
  RunContext(const RunContext&) = delete;
  RunContext& operator=(const RunContext&) = delete;

  // The model configurations of spec §3.5 unless a file set the flag; the listing mode is the
  // program as printed (§13).
  static ModelOptions options_for(const Vehicle& v, const Maneuver& m, Mode mode, ModelKind kind) {
    ModelOptions o = effective_options(v, m);
    const bool aug = kind == ModelKind::Augmented;
    if (!o.crosopt_set) o.crosopt = aug ? CrossflowOption::Blended : CrossflowOption::Revised;
    if (!o.race_set) o.race_model = aug;
    if (!o.blend_set) o.blend_max = mode == Mode::Consistent;  // AMBIG-10: continuous unless the listing
    if (!o.passive_set) o.passive = mode == Mode::Consistent;
    if (!o.alpha_fold_set && o.passive) o.alpha_fold_astern = true;  // astern is not high angle
    if (mode == Mode::Listing) {
      o.alpha_rule = AlphaRule::Listing;
      o.eta_rule = EtaRule::Listing;
      o.full_rigid_body = false;
      o.arap_roll_term = true;
      o.passive = false;
    }
    return o;
  }

  const Vehicle& v;
  const Maneuver& m;
  ModelOptions opt;
  Dynamics<T> dyn;
  RunClock clock;
  DivergenceGuard guard;
  ZigzagEvent zz;
  double rpm0 = 0;
};

}  // namespace detail
}  // namespace subsim
