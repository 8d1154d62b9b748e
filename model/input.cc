#include "model/input.h"

#include "model/provenance.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace subsim {
namespace {

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "\n" : "") + v[i];
  return s;
}

// Deep merge of `over` onto `base`, in place in `over`: its own nodes (and their line marks)
// are kept; keys only the base has are linked in (they keep the base file's line marks).
YAML::Node merge(const YAML::Node& base, YAML::Node over) {
  if (!base.IsMap() || !over.IsMap()) return over;
  for (auto it = base.begin(); it != base.end(); ++it) {
    if (!it->first.IsScalar()) {  // not a name: kept as it is, for the reader to report
      over[it->first] = it->second;
      continue;
    }
    const std::string key = it->first.Scalar();
    if (!over[key]) {
      over[key] = it->second;
    } else if (it->second.IsMap() && over[key].IsMap()) {
      merge(it->second, over[key]);
    }
  }
  return over;
}

YAML::Node load_rec(const std::string& path, std::vector<std::string> chain) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const std::string id = fs::weakly_canonical(path, ec).string();
  for (const auto& c : chain)
    if (c == id) {
      std::string cycle;
      for (const auto& x : chain) cycle += fs::path(x).filename().string() + " → ";
      throw InputError({path + ": `extends` makes a cycle: " + cycle + fs::path(id).filename().string()});
    }
  chain.push_back(id);
  if (chain.size() > 8) throw InputError({path + ": `extends` chain deeper than 8 files"});
  std::ifstream in(path);
  if (!in) throw InputError({path + ": cannot open file"});
  std::stringstream ss;
  ss << in.rdbuf();
  provenance_note_file(path, ss.str());
  YAML::Node doc;
  try {
    doc = YAML::Load(ss.str());
  } catch (const YAML::Exception& e) {
    std::string why = e.msg;
    if (why == "bad file") {  // yaml-cpp's words for a document nested deeper than it parses
      int depth = 0, deepest = 0;
      for (char c : ss.str()) depth += c == '[' || c == '{' ? 1 : c == ']' || c == '}' ? -1 : 0, deepest = std::max(deepest, depth);
      if (deepest > 500) why = "nested " + std::to_string(deepest) + " levels deep (lists or mappings); no subsim file nests more than 4";
    }
    throw InputError({path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                      ": malformed YAML: " + why});
  }
  if (!doc.IsMap())
    throw InputError({path + ": expected a YAML mapping at the top level"});
  if (doc["extends"]) {
    if (!doc["extends"].IsScalar())
      throw InputError({path + ":" + std::to_string(line_of(doc["extends"])) +
                        ": extends: expected a file name"});
    std::filesystem::path base = std::filesystem::path(path).parent_path() /
                                 doc["extends"].as<std::string>();
    YAML::Node parent = load_rec(base.string(), chain);
    doc.remove("extends");
    return merge(parent, doc);
  }
  return doc;
}

}  // namespace

InputError::InputError(std::vector<std::string> messages)
    : std::runtime_error(join(messages)), messages_(std::move(messages)) {}

int line_of(const YAML::Node& n) {
  if (!n.IsDefined()) return 0;
  const auto m = n.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

std::string key_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

YAML::Node load_yaml_file(const std::string& path) { return load_rec(path, {}); }

Override parse_override(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 > text.size())
    throw InputError({"--set " + text + ": expected PATH=VALUE, e.g. vehicle.coefficients.YVU=-0.1"});
  Override o;
  o.text = text;
  o.value = text.substr(eq + 1);
  std::string path = text.substr(0, eq);
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const auto& p : parts)
    if (p.empty()) throw InputError({"--set " + text + ": empty key in path"});
  if (parts.size() < 2 || (parts[0] != "vehicle" && parts[0] != "maneuver"))
    throw InputError({"--set " + text +
                      ": the path must start with `vehicle.` or `maneuver.` and name a key"});
  o.document = parts[0];
  o.path.assign(parts.begin() + 1, parts.end());
  if (o.value.empty()) throw InputError({"--set " + text + ": empty value"});
  return o;
}

void apply_overrides(YAML::Node& root, const std::vector<Override>& overrides,
                     const std::string& document, ErrorList& errors) {
  for (const auto& o : overrides) {
    if (o.document != document) continue;
    YAML::Node cur = root;
    bool ok = true;
    for (size_t i = 0; i + 1 < o.path.size() && ok; ++i) {
      const std::string& k = o.path[i];
      if (cur.IsSequence()) {
        char* end = nullptr;
        long idx = std::strtol(k.c_str(), &end, 10);
        if (*end != '\0' || idx < 0 || static_cast<size_t>(idx) >= cur.size()) {
          errors.add("--set " + o.text + ": `" + k + "` is not an index of the sequence");
          ok = false;
          break;
        }
        cur.reset(cur[static_cast<size_t>(idx)]);
        continue;
      }
      if (!cur.IsMap()) {
        errors.add("--set " + o.text + ": `" + k + "` is not inside a mapping");
        ok = false;
        break;
      }
      if (!cur[k]) cur[k] = YAML::Node(YAML::NodeType::Map);  // the schema reader judges it
      YAML::Node next = cur[k];
      cur.reset(next);
    }
    if (!ok) continue;
    const std::string& last = o.path.back();
    if (cur.IsSequence()) {
      char* end = nullptr;
      long idx = std::strtol(last.c_str(), &end, 10);
      if (*end != '\0' || idx < 0 || static_cast<size_t>(idx) >= cur.size()) {
        errors.add("--set " + o.text + ": `" + last + "` is not an index of the sequence");
        continue;
      }
      if (!cur[static_cast<size_t>(idx)].IsScalar()) {
        errors.add("--set " + o.text + ": only scalars can be set");
        continue;
      }
      cur[static_cast<size_t>(idx)] = o.value;
      continue;
    }
    if (!cur.IsMap()) {
      errors.add("--set " + o.text + ": the parent of `" + last + "` is not a mapping");
      continue;
    }
    if (cur[last] && !cur[last].IsScalar()) {
      errors.add("--set " + o.text + ": `" + last + "` is not a scalar");
      continue;
    }
    cur[last] = o.value;  // new keys are checked by the schema reader (unknown key -> error)
  }
}

std::optional<double> read_finite(const YAML::Node& n, const std::string& where,
                                  ErrorList& errs) {
  if (!n.IsScalar()) {
    errs.add(where + ": expected a number");
    return std::nullopt;
  }
  const std::string s = n.Scalar();
  const char* begin = s.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (end == begin || *end != '\0') {
    errs.add(where + ": expected a number, got `" + s + "`");
    return std::nullopt;
  }
  if (!std::isfinite(v) || errno == ERANGE) {
    errs.add(where + ": expected a finite number, got `" + s + "`");
    return std::nullopt;
  }
  return v;
}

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
      errors_->add(file_ + (line ? ":" + std::to_string(line) : "") + ": " + key_path(path_, key) + ": given twice (lines " +
                   std::to_string(prev->second) + " and " + std::to_string(line) + "); a key may appear once");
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
  return file_ + (line ? ":" + std::to_string(line) : "") + ": " +
         (path_.empty() ? std::string("(top level)") : path_);
}

void MapReader::error(const std::string& key, const std::string& what) {
  errors_->add(where(key) + ": " + what);
}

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
      errors_->add(where() + ": missing required key `" + key + "` (a list of " +
                   std::to_string(size) + " numbers)");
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

std::vector<std::vector<double>> MapReader::rows(const std::string& key, size_t width,
                                                 size_t min_rows, bool required) {
  std::vector<std::vector<double>> out;
  if (!has(key)) {
    if (required && ok_)
      errors_->add(where() + ": missing required key `" + key + "` (a table of rows of " +
                   std::to_string(width) + " numbers)");
    return out;
  }
  used_[key] = true;
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) {
    error(key, "expected a table: a list of rows of " + std::to_string(width) + " numbers");
    return out;
  }
  if (n.size() < min_rows) {
    error(key, "expected at least " + std::to_string(min_rows) + " rows, got " +
                   std::to_string(n.size()));
    return out;
  }
  bool bad = false;
  for (size_t i = 0; i < n.size(); ++i) {
    const YAML::Node r = n[i];
    const std::string w = file_ + ":" + std::to_string(line_of(r)) + ": " + key_path(path_, key) +
                          "[" + std::to_string(i) + "]";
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

std::string path_relative_to(const std::string& file, const std::string& p) {
  namespace fs = std::filesystem;
  if (p.empty() || fs::path(p).is_absolute()) return p;
  if (p.find('/') == std::string::npos && p.find('.') == std::string::npos) return p;  // shipped name
  return (fs::path(file).parent_path() / p).string();
}

}  // namespace subsim
