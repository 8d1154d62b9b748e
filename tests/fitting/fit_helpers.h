// SPDX-License-Identifier: BSD-3-Clause
// Helpers shared by the fit tests.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "fitting/fit.h"
#include "fitting/sensors.h"
#include "io/maneuver_io.h"
#include "io/vehicle_io.h"
#include "test_util.h"

namespace subsim::test {

// Free coefficients started at factor × the truth.
inline std::vector<FreeCoefficient> free_scaled(const Vehicle& truth,
                                                const std::vector<std::pair<std::string, double>>& start) {
  std::vector<FreeCoefficient> out;
  for (const auto& [n, f] : start) {
    FreeCoefficient c;
    c.name = n;
    c.initial = truth.prime_of(n) * f;
    out.push_back(c);
  }
  return out;
}

// The shipped navigation suite (datasets/sensors/ins_dvl_depth.yaml) for this vehicle.
inline SensorModel shipped_suite(const Vehicle& v) {
  return load_sensors(std::string(SUBSIM_DATASETS) + "/sensors/ins_dvl_depth.yaml", v);
}

// Noisy trials of the truth: each shipped maneuver run for `duration` s and sampled by the
// sensors with the seed.
inline std::vector<FitTrial> noisy_trials(const Vehicle& truth, std::initializer_list<const char*> maneuvers,
                                          const SensorModel& sensors, std::uint64_t seed, double duration) {
  std::vector<FitTrial> out;
  for (const char* name : maneuvers) {
    FitTrial t;
    t.name = name;
    t.maneuver = load_maneuver(maneuver_path(name), truth);
    t.maneuver.duration = duration;
    t.data = synthesize(truth, t.maneuver, SimSettings{}, sensors, seed);
    out.push_back(std::move(t));
  }
  return out;
}

// Fit settings with each channel's σ from the sensors.
inline FitSettings sensor_sigmas(const SensorModel& s) {
  FitSettings f;
  for (const auto& c : s.channels) f.sigma[c.channel] = c.sigma;
  return f;
}

}  // namespace subsim::test
