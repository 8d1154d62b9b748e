// SPDX-License-Identifier: BSD-3-Clause
// Running a maneuver: the fixed-step RK4 integrators of both modes (spec §9, §13), control
// schedules, buoyancy steps, the zig-zag event, divergence detection and the output table.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/dynamics.h"
#include "model/interrupt.h"
#include "model/maneuver.h"
#include "model/trajectory.h"
#include "model/vehicle.h"

namespace subsim {

// Runs the maneuver with the given dimensional coefficients (size term_count()).
template <typename T>
Trajectory<T> simulate(const Vehicle& v, const Maneuver& m, const SimSettings& s, const std::vector<T>& coefficients);

// As simulate(), into tr: its earlier rows are dropped and their storage kept, so that a caller
// that reruns a maneuver (a fit's Jacobians) does not allocate and fault in a new buffer per
// run (for Jets, megabytes).
template <typename T>
void simulate_into(Trajectory<T>& tr, const Vehicle& v, const Maneuver& m, const SimSettings& s,
                   const std::vector<T>& coefficients);

// Runs the maneuver with the vehicle's own coefficients.
Trajectory<double> simulate(const Vehicle& v, const Maneuver& m, const SimSettings& s);

// The vehicle's dimensional coefficients as scalars of type T.
template <typename T>
std::vector<T> coefficients_as(const Vehicle& v) {
  std::vector<T> c;
  c.reserve(v.dimensional.size());
  for (double d : v.dimensional) c.push_back(T(d));
  return c;
}

extern template Trajectory<double> simulate<double>(const Vehicle&, const Maneuver&, const SimSettings&,
                                                    const std::vector<double>&);

}  // namespace subsim

#include "model/simulator_impl.h"
