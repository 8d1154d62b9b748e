// SPDX-License-Identifier: BSD-3-Clause
// The sidecar of every CSV subsim writes, `NAME.csv.schema.json`: a Frictionless tabular data
// resource (docs/files.md) whose Table Schema gives each column's name, type, unit and meaning,
// with the run's provenance (provenance.h). Columns are recognised by name: the output channels,
// the autopilot targets, CHANNEL_SUFFIX forms (CHANNEL_measured, _fitted, _p95, ...),
// COEFFICIENT:CHANNEL sensitivity series, coefficient names; `extra` describes the rest.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "model/vehicle.h"

namespace subsim {

struct FieldInfo {
  std::string type = "number";  // Table Schema type: number, integer, string
  std::string unit;             // "" for a pure number
  std::string description;
};

using FieldDescriber = std::function<std::optional<FieldInfo>(const std::string& name)>;

// A column subsim knows by its name, in the vehicle's units; nullopt otherwise.
std::optional<FieldInfo> describe_field(const std::string& name, Units units, const FieldDescriber& extra = {});

// The sidecar of the CSV `file_name` whose text is `csv` (its header names the columns). A column
// nobody describes gets the description "undocumented" (the tests look for it). The provenance
// is this run's (provenance_json()) unless one is given (a program embedding subsim, such as
// the Python module, says what made the table: provenance_of()).
std::string table_schema_json(const std::string& file_name, const std::string& csv, Units units,
                              const std::string& title, const FieldDescriber& extra = {},
                              const nlohmann::ordered_json* provenance = nullptr);

// The CSV at `path` and its sidecar PATH.schema.json, each written atomically (the sidecar
// first; it is removed again when the CSV cannot be written). What every command and the Python
// module write a table with.
void write_csv_table(const std::string& path, const std::string& csv, Units units, const std::string& title,
                     const FieldDescriber& extra = {}, const nlohmann::ordered_json* provenance = nullptr);

}  // namespace subsim
