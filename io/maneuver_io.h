// SPDX-License-Identifier: BSD-3-Clause
// The maneuver file (docs/formats.md): read into a Maneuver, its options resolved into a typed
// ModelOptionsOverlay at load time.
#pragma once

#include <string>
#include <vector>

#include "io/input.h"
#include "model/maneuver.h"
#include "model/vehicle.h"

namespace subsim {

// Throws InputError listing every problem found. The vehicle is needed to place buoyancy
// steps given "at: cg" and as fractions of the weight.
Maneuver load_maneuver(const std::string& path, const Vehicle& vehicle);
Maneuver load_maneuver(const std::string& path, const Vehicle& vehicle, const std::vector<Override>& overrides);

}  // namespace subsim
