// SPDX-License-Identifier: BSD-3-Clause
#include "io/trajectory_csv.h"

#include <cmath>
#include <cstdio>

#include "io/atomic_file.h"

namespace subsim {

namespace {

// One row of n numbers, in the given format, with its line end.
void append_row(std::string& out, const double* row, size_t n, CsvNumbers numbers) {
  char buf[64];
  for (size_t i = 0; i < n; ++i) {
    if (i) out += ",";
    if (numbers == CsvNumbers::RoundTrip) {
      if (std::isfinite(row[i])) {
        std::snprintf(buf, sizeof buf, "%.17g", row[i]);
        out += buf;
      }
      continue;
    }
    std::snprintf(buf, sizeof buf, i == 0 ? "%.6f" : "%.9g", row[i]);
    out += buf;
  }
  out += "\n";
}

}  // namespace

std::string csv_text(const Trajectory<double>& tr) {
  std::string out;
  const auto& names = column_names();
  for (int i = 0; i < kColumnCount; ++i) out += std::string(i ? "," : "") + names[i];
  out += "\n";
  for (const auto& row : tr.rows) append_row(out, row.data(), kColumnCount, CsvNumbers::Trajectory);
  return out;
}

std::string table_csv_text(const std::vector<std::string>& names, const double* data, size_t rows, CsvNumbers numbers) {
  std::string out;
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string& n = names[i];
    if (i) out += ",";
    if (n.find_first_of(",\"\r\n") == std::string::npos) {
      out += n;
      continue;
    }
    out += '"';  // RFC 4180: a name with a comma, quote or line break, quoted, its quotes doubled
    for (char ch : n) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    out += '"';
  }
  out += "\n";
  for (size_t r = 0; r < rows; ++r) append_row(out, data + r * names.size(), names.size(), numbers);
  return out;
}

void write_csv(const std::string& path, const Trajectory<double>& tr) { write_file_atomic(path, csv_text(tr)); }

}  // namespace subsim
