// SPDX-License-Identifier: BSD-3-Clause
// What a run is asked for and what it gives: the settings of a run (SimSettings, check_run), the
// output columns, the trajectory and the divergence error. Included by model/simulator.h and by
// the simulator's parts (model/run_clock.h, output_rows.h, ...), which must not include the
// simulator itself.
#pragma once

#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/maneuver.h"
#include "model/vehicle.h"

namespace subsim {

struct SimSettings {
  ModelKind model = ModelKind::Revised;
  Mode mode = Mode::Consistent;
  std::optional<double> dt, output_dt, duration;  // override the maneuver's
  // Output at these times (ascending, in (0, duration]) instead of every output_dt; the first
  // row is always t = 0. The integrator lands on each of them.
  std::vector<double> output_times;
  // false: output rows hold the states and controls only; the diagnostic columns (thrust,
  // crossflow, race, ...) are 0. Saves a right-hand side per row (fits use it).
  bool diagnostics = true;
  // Limits on what one run may ask for, checked before it starts (check_run): output rows
  // (each 47 numbers) and RK4 steps.
  size_t max_rows = 2'000'000;
  double max_steps = 1e8;
  // Polled every 256 RK4 steps (and at every CVODES output row): true stops the run with
  // Interrupted. An embedding program's Ctrl-C (the Python module's).
  std::function<bool()> interrupted;
};

// Throws InputError, before any work, when the run's dt, output_dt or duration is not a finite
// positive number, or when it would make more output rows or RK4 steps than the limits; the
// message gives the numbers asked for and the option that raises the limit.
void check_run(const Maneuver& m, const SimSettings& s);

// Output columns, in order (docs/cli.md lists each with its unit).
enum Column : int {
  cT,
  cX,
  cY,
  cZ,
  cPhi,
  cTheta,
  cPsi,
  cU,
  cV,
  cW,
  cP,
  cQ,
  cR,
  cRpm,
  cDr,
  cDss,
  cDsp,
  cDb,
  cAlpha,
  cBeta,
  cSpeed,
  cThrust,
  cDrag,
  cFxp,
  cQprop,
  cEta,
  cEtaFactor,
  cLofrac,
  cUpfrac,
  cWminusB,
  cCrossY,
  cCrossZ,
  cCrossM,
  cCrossN,
  cRhsZ,
  cRhsM,
  cCr,
  cCs,
  cCr0,
  cCs0,
  cUainf,
  cDre,
  cDsse,
  cDspe,
  cGv,
  cGh,
  cQuatNorm,
  kColumnCount
};
const std::array<const char*, kColumnCount>& column_names();
const std::array<const char*, kColumnCount>& column_units(Units u);

// Time derivatives at each output row of the columns x … r (in their output units: deg/s for
// the angles, deg/s² for the rates) and of the speed: what a metric needs to interpolate between
// rows by cubic Hermite. Index: column − cX for x … r, kRateSpeed for the speed.
constexpr int kRateSpeed = cR - cX + 1;
constexpr int kRateCount = kRateSpeed + 1;

template <typename T>
struct Trajectory {
  std::vector<std::array<T, kColumnCount>> rows;
  // One per row in the consistent mode with diagnostics; empty otherwise (metrics then fall back
  // to linear interpolation).
  std::vector<std::array<T, kRateCount>> rates;
  std::vector<double> event_times;  // zig-zag rudder flips
  ModelKind model = ModelKind::Revised;
  Mode mode = Mode::Consistent;
};

// A run that leaves the physically meaningful range: non-finite state, runaway speed or rates,
// or (listing mode) pitch at ±90° where Euler angles are singular.
class DivergenceError : public std::runtime_error {
 public:
  DivergenceError(double t, const std::string& what) : std::runtime_error(what), time(t) {}
  double time;
};

}  // namespace subsim
