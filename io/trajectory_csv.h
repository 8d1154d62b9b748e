// SPDX-License-Identifier: BSD-3-Clause
// A trajectory as CSV (docs/formats.md): the columns of column_names(), time to the microsecond
// and every other value to 9 significant digits.
#pragma once

#include <string>

#include "model/simulator.h"

namespace subsim {

std::string csv_text(const Trajectory<double>& tr);
// Writes the trajectory as CSV (atomically: a temporary file renamed into place).
void write_csv(const std::string& path, const Trajectory<double>& tr);

}  // namespace subsim
