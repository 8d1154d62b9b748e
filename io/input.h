// SPDX-License-Identifier: BSD-3-Clause
// Strict YAML input: error collection with file, key path and line; a reader that marks every
// key it consumes so that unknown keys are errors; `--set PATH=VALUE` overrides; `extends:`.
//
// Loading is three steps (see docs/files.md): parse to a YAML tree (overrides applied there),
// validate while reading into plain structs (every error collected, not just the first), then
// build the runtime model.
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <initializer_list>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/errors.h"

namespace subsim {

// Reads an input file whole: a regular file (or a link to one) of at most 1 GiB; a folder, a
// device (/dev/zero), a pipe or a socket is refused before it is opened (a FIFO with no writer
// would block for ever). Throws InputError naming the path. The path is noted as an input of
// the run (inputs_read), and its content in the provenance record.
std::string read_input_file(const std::string& path);
// The same check without reading: throws InputError unless path is a readable regular file.
void require_regular_file(const std::string& path);
// Every file (and folder, for a fit folder) the run has read so far, as given: an output must
// never replace one of them (atomic_file.h).
void note_input(const std::string& path);
std::vector<std::string> inputs_read();
// Starts a new run's list (a program that runs several, like the Python module, per call).
void forget_inputs();

// Parses a YAML file; follows `extends: OTHER.yaml` (relative to the file) by deep-merging this
// document over the other. Throws InputError on a syntax error (with line and column).
YAML::Node load_yaml_file(const std::string& path);

// One `--set` override: `vehicle.coefficients.YVU=-0.1`.
struct Override {
  std::string document;  // "vehicle" or "maneuver"
  std::vector<std::string> path;
  std::string value;
  std::string text;  // as typed, for messages
};
// Parses "DOC.key.path=VALUE". Throws InputError if malformed or DOC is unknown.
Override parse_override(const std::string& text);
// Applies the overrides of `document` to `root`. Keys that do not exist are created (the
// validator then rejects them, with "unknown key", if the schema does not know them); a path
// through a scalar, or a sequence index out of range, is an error.
void apply_overrides(YAML::Node& root, const std::vector<Override>& overrides, const std::string& document,
                     ErrorList& errors);

// Reads one YAML mapping strictly.
class MapReader {
 public:
  MapReader(YAML::Node node, std::string file, std::string path, ErrorList& errors);
  ~MapReader() = default;

  bool has(const std::string& key) const;
  // Numbers: finite, optionally bounded.
  double number(const std::string& key, std::optional<double> fallback = std::nullopt);
  std::optional<double> optional_number(const std::string& key);
  double positive(const std::string& key, std::optional<double> fallback = std::nullopt);
  int integer(const std::string& key, std::optional<int> fallback = std::nullopt);
  bool boolean(const std::string& key, std::optional<bool> fallback = std::nullopt);
  std::string string(const std::string& key, std::optional<std::string> fallback = std::nullopt);
  // A string from a fixed list.
  std::string choice(const std::string& key, std::initializer_list<const char*> allowed,
                     std::optional<std::string> fallback = std::nullopt);
  std::vector<double> vector(const std::string& key, size_t size);  // fixed size
  // A table: a sequence of rows of `width` numbers. min_rows rows at least.
  std::vector<std::vector<double>> rows(const std::string& key, size_t width, size_t min_rows, bool required = true);
  // A nested mapping (nullopt if absent and not required).
  std::optional<MapReader> map(const std::string& key, bool required = false);
  // Every key of this mapping, each marked as consumed; for open-ended maps (coefficients).
  std::vector<std::string> keys_consuming_all();
  YAML::Node node(const std::string& key);  // raw (marks the key)

  // Reports every key that nobody read.
  void finish();

  std::string where(const std::string& key) const;  // "file:line: path.key"
  std::string where() const;                        // the map itself
  void error(const std::string& key, const std::string& what);
  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  ErrorList& errors() { return *errors_; }

 private:
  YAML::Node node_;
  std::string file_, path_;
  ErrorList* errors_;
  std::map<std::string, bool> used_;
  std::map<std::string, int> line_;  // each key's line, read once
  bool ok_ = true;
};

// Reads a scalar as a finite double; nullopt (and an error) otherwise.
std::optional<double> read_finite(const YAML::Node& n, const std::string& where, ErrorList& errs);

std::string key_path(const std::string& parent, const std::string& key);

// A path named in a file (a fit or study file), relative to that file: unchanged when absolute
// or a bare shipped name (no '/' and no '.'), else resolved against the file's folder.
std::string path_relative_to(const std::string& file, const std::string& p);
int line_of(const YAML::Node& n);  // 1-based, 0 if unknown

// A YAML tree in one canonical text: mappings with their keys sorted, flow style, comments and
// layout dropped; two files that load the same tree have the same text (a fitted vehicle's
// identity in its fit's report).
std::string canonical_yaml(const YAML::Node& node);

// A comma-separated list of names ("YVU,NRU"; spaces around a name are dropped), read strictly:
// an empty name (",", "a,,b", "a,") and a name given twice are errors naming `what`; an empty
// list is an error unless allow_empty.
std::vector<std::string> parse_name_list(const std::string& list, const std::string& what, bool allow_empty = false);

// UTF-8: the length of the well-formed sequence that starts at byte i (1 to 4), or 0 where the
// bytes there are not UTF-8 (overlong forms, surrogates and code points above U+10FFFF included).
size_t utf8_sequence_length(const std::string& s, size_t i);
// The offset of the first byte that is not UTF-8, if any.
std::optional<size_t> first_invalid_utf8(const std::string& s);
// Throws InputError "WHAT: byte N is not UTF-8 (...)" when text is not UTF-8: names, values and
// paths are UTF-8 text throughout subsim (its reports are JSON).
void require_utf8(const std::string& text, const std::string& what);
// "FILE:LINE:COLUMN" of byte offset `at` in a file's text.
std::string text_position(const std::string& file, const std::string& text, size_t at);

}  // namespace subsim
