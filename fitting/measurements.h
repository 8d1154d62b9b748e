// Trial measurements: a time column and any subset of the simulator's output channels, at their
// own sample times, with missing samples (NaN or empty). Read from logs that do not use subsim's
// names or units through a column mapping; written by `subsim synthesize`.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "model/simulator.h"

namespace subsim {

struct Measurements {
  std::vector<double> t;                 // strictly increasing, s
  std::vector<Column> channels;          // output columns present
  std::vector<std::vector<double>> values;  // [channel][sample]; NaN: no sample
  size_t missing() const;                // number of NaN samples
};

// How one column of a log becomes a subsim channel: value = sign·scale·(raw) + offset.
struct ColumnMapping {
  std::string source;   // the log's column name
  Column channel = cT;  // the subsim channel
  double scale = 1.0;   // e.g. 57.29578 for a log in radians into degrees
  double offset = 0.0;
};

struct MeasurementFormat {
  std::string time_column = "t";
  double time_offset = 0.0;             // added to the log's time
  std::vector<ColumnMapping> mappings;  // empty: columns named as subsim's are taken as they are
};

// Reads a CSV (header line, comma separated). Throws InputError naming the file, the line and
// the column for: an unknown column name (without a mapping), a non-number, a time that does not
// increase, a row of the wrong width. "nan", "NaN" and empty cells are missing samples.
Measurements load_measurements(const std::string& path, const MeasurementFormat& fmt = {});

// CSV text of measurements (missing samples as empty cells).
std::string measurements_csv(const Measurements& m);

// The channel of an output-column name (nullopt if none).
std::optional<Column> column_of(const std::string& name);

}  // namespace subsim
