// SPDX-License-Identifier: BSD-3-Clause
// Where a run's outputs come from: the command line and its options, subsim's version, and every
// file it read (path, size, SHA-1 of the content), with the vehicle and maneuver named. The
// command line turns the record on; the loaders note what they read; the sidecar of every table
// (table_schema.h) and the reports carry it. Off (and empty) unless enabled.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace subsim {

// Turns recording on for this process, with the command line as typed.
void provenance_enable(const std::string& command_line);
bool provenance_enabled();
// The command's options, name → value, as they ran (defaults included).
void provenance_set_options(const nlohmann::ordered_json& options);
// A file the run read (noted once per path, by its content's hash).
void provenance_note_file(const std::string& path, const std::string& content);
// The role of a file: "vehicle", "maneuver", "sensors", ... (the last noted of a role stands).
void provenance_note_role(const std::string& role, const std::string& path);
// {"subsim_version", "command_line", "options", "vehicle": {path, sha1}, "maneuver": ...,
//  "inputs": [{path, bytes, sha1}]}.
nlohmann::ordered_json provenance_json();

// The provenance of a table written by a program embedding subsim (the Python module):
// {"subsim_version", "written_by", ROLE: {path, bytes, sha1}, ROLE_overrides: [...], "options"}
// for each role ("vehicle", "maneuver") that `source` names by path, in that order; `source` is
// {"vehicle": PATH, "vehicle_overrides": [...], "maneuver": PATH, ..., "options": {...}}.
nlohmann::ordered_json provenance_of(const nlohmann::ordered_json& source, const std::string& written_by);

// SHA-1 of a byte string, 40 hex digits (Boost.Uuid's; an identity for a file, not a signature).
std::string sha1_hex(const std::string& bytes);

}  // namespace subsim
