// SPDX-License-Identifier: BSD-3-Clause
// Loading a vehicle file (docs/files.md): strict, every error collected with file, key path and
// line, overrides applied before validation.
#pragma once

#include <string>
#include <vector>

#include "io/input.h"
#include "model/vehicle.h"

namespace subsim {

// Throws InputError listing every problem found.
Vehicle load_vehicle(const std::string& path, const std::vector<Override>& overrides = {});

// Reads the model flags of an `options:` mapping into `opt` (shared by vehicle and maneuver).
void read_model_options(MapReader& r, ModelOptions& opt);

// Reads kp, ki, kd (each >= 0, default 0) times `unit` (shared by the vehicle's autopilot_gains
// and a maneuver's autopilot).
void read_pid_gains(MapReader& r, PidGains& g, double unit);

// Where a vehicle file holds a coefficient's prime: `race.k_forward` and `race.k_reversed` for
// the race factor (KFWD, KREV: both or neither, spec §6.2), `coefficients.NAME` for the others.
bool is_race_factor(const std::string& name);
std::string coefficient_key(const std::string& name);

// x as the shortest of %.15g .. %.17g that reads back as x, bit for bit (what the tool writes
// into vehicle files and --set overrides).
std::string round_trip_text(double x);

// Reads an `actuators:` mapping of `top` (rudder, stern_planes, bow_planes in degrees, shaft in
// rpm; docs/files.md) into `a`, if present (shared by the vehicle and geometry files).
void read_actuators(MapReader& top, Actuators& a);
// The limits that are set, as the `actuators:` block of a vehicle file ("" when none is).
std::string actuators_yaml(const Actuators& a);

}  // namespace subsim
