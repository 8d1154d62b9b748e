// SPDX-License-Identifier: BSD-3-Clause
// A trajectory as CSV (docs/formats.md): the columns of column_names(), time to the microsecond
// and every other value to 9 significant digits.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "model/simulator.h"

namespace subsim {

std::string csv_text(const Trajectory<double>& tr);

// A table of any columns as CSV: `data` is rows × names.size(), row-major. Trajectory numbers
// are the trajectory's (the first column to the microsecond, the others to 9 significant
// digits, as csv_text); RoundTrip numbers read back exactly (17 significant digits), a
// non-finite value as an empty cell (a missing sample to the log reader).
enum class CsvNumbers { Trajectory, RoundTrip };
std::string table_csv_text(const std::vector<std::string>& names, const double* data, size_t rows,
                           CsvNumbers numbers = CsvNumbers::Trajectory);
// Writes the trajectory as CSV (atomically: a temporary file renamed into place).
void write_csv(const std::string& path, const Trajectory<double>& tr);

}  // namespace subsim
