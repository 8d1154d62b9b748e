// SPDX-License-Identifier: BSD-3-Clause
// MapReader (io/input.h): one YAML mapping read strictly, each key once, every problem collected
// with the file, line and key path.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "io/input.h"

namespace subsim {

MapReader::MapReader(YAML::Node node, std::string file, std::string path, ErrorList& errors)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)), errors_(&errors) {
  if (!node_.IsMap()) {
    errors_->add(where() + ": expected a mapping");
    ok_ = false;
    return;
  }
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (!it->first.IsScalar()) {  // `{a: 1}: x` or `[a]: x`: YAML allows it, no subsim file does
      const int line = line_of(it->first);
      errors_->add(file_ + (line ? ":" + std::to_string(line) : "") + ": " + (path_.empty() ? "(top level)" : path_) +
                   ": a key must be a plain name, not a list or a mapping");
      continue;
    }
    const std::string key = it->first.Scalar();
    const int line = line_of(it->second) ? line_of(it->second) : line_of(it->first);
    if (const auto prev = line_.find(key); prev != line_.end()) {
      // YAML forbids it, and yaml-cpp would quietly keep the first value.
      errors_->add(file_ + (line ? ":" + std::to_string(line) : "") + ": " + key_path(path_, key) +
                   ": given twice (lines " + std::to_string(prev->second) + " and " + std::to_string(line) +
                   "); a key may appear once");
      continue;
    }
    used_[key] = false;
    line_[key] = line;
  }
}

std::string MapReader::where(const std::string& key) const {
  int line = 0;
  if (const auto it = line_.find(key); it != line_.end()) line = it->second;  // no linear look-up per key
  if (line == 0) line = line_of(node_);
  return file_ + (line ? ":" + std::to_string(line) : "") + ": " + key_path(path_, key);
}

std::string MapReader::where() const {
  const int line = line_of(node_);
  return file_ + (line ? ":" + std::to_string(line) : "") + ": " + (path_.empty() ? std::string("(top level)") : path_);
}

void MapReader::error(const std::string& key, const std::string& what) { errors_->add(where(key) + ": " + what); }

bool MapReader::has(const std::string& key) const { return ok_ && node_[key].IsDefined(); }

YAML::Node MapReader::node(const std::string& key) {
  if (!ok_) return YAML::Node();
  used_[key] = true;
  return node_[key];
}

std::optional<double> MapReader::optional_number(const std::string& key) {
  if (!has(key)) return std::nullopt;
  used_[key] = true;
  return read_finite(node_[key], where(key), *errors_);
}

double MapReader::number(const std::string& key, std::optional<double> fallback) {
  if (!has(key)) {
    if (fallback) return *fallback;
    if (ok_) errors_->add(where() + ": missing required key `" + key + "` (a number)");
    return 0.0;
  }
  return optional_number(key).value_or(0.0);
}

double MapReader::positive(const std::string& key, std::optional<double> fallback) {
  if (!has(key)) return number(key, fallback);
  const auto v = optional_number(key);  // reports a non-number itself
  if (v && !(*v > 0)) error(key, "expected a positive number, got " + std::to_string(*v));
  return v.value_or(fallback.value_or(0.0));
}

int MapReader::integer(const std::string& key, std::optional<int> fallback) {
  if (!has(key)) {
    if (fallback) return *fallback;
    if (ok_) errors_->add(where() + ": missing required key `" + key + "` (an integer)");
    return 0;
  }
  used_[key] = true;
  auto v = read_finite(node_[key], where(key), *errors_);
  if (!v) return 0;
  if (std::floor(*v) != *v) {
    error(key, "expected an integer");
    return 0;
  }
  if (std::abs(*v) > 2147483647.0) {  // beyond int: converting it would be undefined
    error(key, "expected an integer of at most 2147483647 in magnitude");
    return 0;
  }
  return static_cast<int>(*v);
}

bool MapReader::boolean(const std::string& key, std::optional<bool> fallback) {
  if (!has(key)) {
    if (fallback) return *fallback;
    if (ok_) errors_->add(where() + ": missing required key `" + key + "` (true or false)");
    return false;
  }
  used_[key] = true;
  const YAML::Node n = node_[key];
  if (n.IsScalar()) {
    const std::string s = n.Scalar();
    if (s == "true" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "no" || s == "off") return false;
  }
  error(key, "expected true or false");
  return false;
}

std::string MapReader::string(const std::string& key, std::optional<std::string> fallback) {
  if (!has(key)) {
    if (fallback) return *fallback;
    if (ok_) errors_->add(where() + ": missing required key `" + key + "` (a string)");
    return {};
  }
  used_[key] = true;
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) {
    error(key, "expected a string");
    return {};
  }
  return n.Scalar();
}

std::string MapReader::choice(const std::string& key, std::initializer_list<const char*> allowed,
                              std::optional<std::string> fallback) {
  const bool present = has(key);
  std::string s = string(key, fallback);
  if (!present) return s;
  for (const char* a : allowed)
    if (s == a) return s;
  std::string list;
  for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
  error(key, "expected one of " + list + ", got `" + s + "`");
  return fallback.value_or(*allowed.begin());
}

std::vector<double> MapReader::vector(const std::string& key, size_t size) {
  std::vector<double> out(size, 0.0);
  if (!has(key)) {
    if (ok_)
      errors_->add(where() + ": missing required key `" + key + "` (a list of " + std::to_string(size) + " numbers)");
    return out;
  }
  used_[key] = true;
  const YAML::Node n = node_[key];
  if (!n.IsSequence() || n.size() != size) {
    error(key, "expected a list of " + std::to_string(size) + " numbers");
    return out;
  }
  for (size_t i = 0; i < size; ++i) {
    auto v = read_finite(n[i], where(key) + "[" + std::to_string(i) + "]", *errors_);
    out[i] = v.value_or(0.0);
  }
  return out;
}

std::vector<std::vector<double>> MapReader::rows(const std::string& key, size_t width, size_t min_rows, bool required) {
  std::vector<std::vector<double>> out;
  if (!has(key)) {
    if (required && ok_)
      errors_->add(where() + ": missing required key `" + key + "` (a table of rows of " + std::to_string(width) +
                   " numbers)");
    return out;
  }
  used_[key] = true;
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) {
    error(key, "expected a table: a list of rows of " + std::to_string(width) + " numbers");
    return out;
  }
  if (n.size() < min_rows) {
    error(key, "expected at least " + std::to_string(min_rows) + " rows, got " + std::to_string(n.size()));
    return out;
  }
  bool bad = false;
  for (size_t i = 0; i < n.size(); ++i) {
    const YAML::Node r = n[i];
    const std::string w =
        file_ + ":" + std::to_string(line_of(r)) + ": " + key_path(path_, key) + "[" + std::to_string(i) + "]";
    if (!r.IsSequence() || r.size() != width) {
      errors_->add(w + ": expected a row of " + std::to_string(width) + " numbers");
      bad = true;
      continue;
    }
    std::vector<double> row(width);
    for (size_t j = 0; j < width; ++j) {
      auto v = read_finite(r[j], w, *errors_);
      if (!v) bad = true;
      row[j] = v.value_or(0.0);
    }
    out.push_back(row);
  }
  if (bad) out.clear();
  return out;
}

std::optional<MapReader> MapReader::map(const std::string& key, bool required) {
  if (!has(key)) {
    if (required && ok_) errors_->add(where() + ": missing required section `" + key + "`");
    return std::nullopt;
  }
  used_[key] = true;
  return MapReader(node_[key], file_, key_path(path_, key), *errors_);
}

std::vector<std::string> MapReader::keys_consuming_all() {
  std::vector<std::string> keys;
  if (!ok_) return keys;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (!it->first.IsScalar()) continue;  // reported by the constructor
    keys.push_back(it->first.Scalar());
    used_[keys.back()] = true;
  }
  return keys;
}

void MapReader::finish() {
  if (!ok_) return;
  for (const auto& [k, used] : used_)
    if (!used) error(k, "unknown key");
}

}  // namespace subsim
