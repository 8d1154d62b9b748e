// SPDX-License-Identifier: BSD-3-Clause
// A run stopped by the program that asked for it (SimSettings::interrupted: the Python module's
// Ctrl-C). Not a failed run: sweeps and fits pass it on to their caller.
#pragma once

#include <stdexcept>

namespace subsim {

class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

}  // namespace subsim
