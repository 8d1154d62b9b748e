// SPDX-License-Identifier: BSD-3-Clause
#include "io/trajectory_csv.h"

#include <cstdio>

#include "io/atomic_file.h"

namespace subsim {

std::string csv_text(const Trajectory<double>& tr) {
  std::string out;
  const auto& names = column_names();
  for (int i = 0; i < kColumnCount; ++i) out += std::string(i ? "," : "") + names[i];
  out += "\n";
  char buf[64];
  for (const auto& row : tr.rows) {
    for (int i = 0; i < kColumnCount; ++i) {
      std::snprintf(buf, sizeof buf, i == 0 ? "%.6f" : "%.9g", row[i]);
      if (i) out += ",";
      out += buf;
    }
    out += "\n";
  }
  return out;
}

void write_csv(const std::string& path, const Trajectory<double>& tr) { write_file_atomic(path, csv_text(tr)); }

}  // namespace subsim
