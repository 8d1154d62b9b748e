// SPDX-License-Identifier: BSD-3-Clause
#include "io/input.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "io/provenance.h"

namespace subsim {
namespace {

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
  const std::string text = read_input_file(path);
  if (const auto bad = first_invalid_utf8(text))
    throw InputError({text_position(path, text, *bad) + ": byte 0x" + [&] {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%02X", static_cast<unsigned char>(text[*bad]));
      return std::string(hex);
    }() + " is not UTF-8 (YAML files are UTF-8 text)"});
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    std::string why = e.msg;
    if (why == "bad file") {  // yaml-cpp's words for a document nested deeper than it parses
      int depth = 0, deepest = 0;
      for (char c : text)
        depth += c == '[' || c == '{' ? 1 : c == ']' || c == '}' ? -1 : 0, deepest = std::max(deepest, depth);
      if (deepest > 500)
        why =
            "nested " + std::to_string(deepest) + " levels deep (lists or mappings); no subsim file nests more than 4";
    }
    throw InputError({path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                      ": malformed YAML: " + why});
  }
  if (!doc.IsMap()) throw InputError({path + ": expected a YAML mapping at the top level"});
  if (doc["extends"]) {
    if (!doc["extends"].IsScalar())
      throw InputError({path + ":" + std::to_string(line_of(doc["extends"])) + ": extends: expected a file name"});
    std::filesystem::path base = std::filesystem::path(path).parent_path() / doc["extends"].as<std::string>();
    YAML::Node parent = load_rec(base.string(), chain);
    doc.remove("extends");
    return merge(parent, doc);
  }
  return doc;
}

}  // namespace

namespace {
std::mutex g_inputs_mu;
std::vector<std::string> g_inputs;
}  // namespace

void note_input(const std::string& path) {
  std::lock_guard<std::mutex> lk(g_inputs_mu);
  for (const auto& p : g_inputs)
    if (p == path) return;
  g_inputs.push_back(path);
}

void forget_inputs() {
  std::lock_guard<std::mutex> lk(g_inputs_mu);
  g_inputs.clear();
}

std::vector<std::string> inputs_read() {
  std::lock_guard<std::mutex> lk(g_inputs_mu);
  return g_inputs;
}

void require_regular_file(const std::string& path) {
  struct stat st {};
  if (path.empty()) throw InputError({"expected a file name, got an empty string"});
  if (::stat(path.c_str(), &st) != 0) throw InputError({path + ": cannot open file: " + std::strerror(errno)});
  if (S_ISDIR(st.st_mode)) throw InputError({path + ": is a folder; expected a file"});
  if (!S_ISREG(st.st_mode))
    throw InputError(
        {path + ": is not a regular file (a device, a pipe or a socket); subsim reads only regular files"});
  if (st.st_size > (off_t{1} << 30))
    throw InputError({path + ": " + std::to_string(st.st_size) + " bytes; subsim reads input files of at most 1 GiB"});
}

std::string read_input_file(const std::string& path) {
  require_regular_file(path);
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw InputError({path + ": cannot open file: " + std::strerror(errno)});
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {  // replaced between the two looks
    ::close(fd);
    throw InputError({path + ": is not a regular file"});
  }
  std::string text;
  char buf[65536];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      throw InputError({path + ": read failed: " + why});
    }
    if (n == 0) break;
    text.append(buf, static_cast<size_t>(n));
    if (text.size() > (size_t{1} << 30)) {
      ::close(fd);
      throw InputError({path + ": more than 1 GiB; subsim reads input files of at most 1 GiB"});
    }
  }
  ::close(fd);
  note_input(path);
  provenance_note_file(path, text);
  return text;
}

int line_of(const YAML::Node& n) {
  if (!n.IsDefined()) return 0;
  const auto m = n.Mark();
  return m.line >= 0 ? m.line + 1 : 0;
}

std::string key_path(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

YAML::Node load_yaml_file(const std::string& path) { return load_rec(path, {}); }

namespace {
void canonical_into(const YAML::Node& n, std::string& out) {
  auto scalar = [&](const std::string& t) {
    out += '"';
    for (char c : t) {
      if (c == '"' || c == '\\') out += '\\';
      out += c;
    }
    out += '"';
  };
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      // Key and value as text before sorting (a YAML::Node's assignment writes through to the
      // node it refers to: sorting nodes would rewrite the tree).
      std::vector<std::pair<std::string, std::string>> items;
      for (auto it = n.begin(); it != n.end(); ++it) {
        std::string k, v;
        canonical_into(it->first, k);
        canonical_into(it->second, v);
        items.emplace_back(std::move(k), std::move(v));
      }
      std::sort(items.begin(), items.end());
      out += '{';
      for (size_t i = 0; i < items.size(); ++i) {
        if (i) out += ',';
        out += items[i].first + ':' + items[i].second;
      }
      out += '}';
      break;
    }
    case YAML::NodeType::Sequence:
      out += '[';
      for (size_t i = 0; i < n.size(); ++i) {
        if (i) out += ',';
        canonical_into(n[i], out);
      }
      out += ']';
      break;
    case YAML::NodeType::Scalar:
      scalar(n.Scalar());
      break;
    default:
      out += "~";
      break;
  }
}
}  // namespace

std::string canonical_yaml(const YAML::Node& node) {
  std::string out;
  canonical_into(node, out);
  return out;
}

std::vector<std::string> parse_name_list(const std::string& list, const std::string& what, bool allow_empty) {
  std::vector<std::string> out;
  const bool blank = list.find_first_not_of(' ') == std::string::npos;
  if (blank) {
    if (allow_empty) return out;
    throw InputError({what + ": expected a comma-separated list of names, got an empty one"});
  }
  size_t start = 0;
  while (true) {
    const size_t comma = list.find(',', start);
    std::string name = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const size_t a = name.find_first_not_of(' '), b = name.find_last_not_of(' ');
    name = a == std::string::npos ? std::string() : name.substr(a, b - a + 1);
    if (name.empty())
      throw InputError({what + ": `" + list + "` has an empty name (two commas in a row, or a comma at an end)"});
    if (std::find(out.begin(), out.end(), name) != out.end())
      throw InputError({what + ": `" + name + "` is named twice in `" + list + "`"});
    out.push_back(name);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

size_t utf8_sequence_length(const std::string& s, size_t i) {
  auto at = [&](size_t k) { return k < s.size() ? static_cast<unsigned char>(s[k]) : 0u; };
  const unsigned c = at(i);
  auto cont = [&](size_t k) { return (at(k) & 0xC0u) == 0x80u; };
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) return cont(i + 1) ? 2 : 0;
  if (c >= 0xE0 && c <= 0xEF) {
    const unsigned c1 = at(i + 1);
    if (c == 0xE0 && c1 < 0xA0) return 0;   // overlong
    if (c == 0xED && c1 >= 0xA0) return 0;  // UTF-16 surrogates
    return cont(i + 1) && cont(i + 2) ? 3 : 0;
  }
  if (c >= 0xF0 && c <= 0xF4) {
    const unsigned c1 = at(i + 1);
    if (c == 0xF0 && c1 < 0x90) return 0;   // overlong
    if (c == 0xF4 && c1 >= 0x90) return 0;  // above U+10FFFF
    return cont(i + 1) && cont(i + 2) && cont(i + 3) ? 4 : 0;
  }
  return 0;
}

std::optional<size_t> first_invalid_utf8(const std::string& s) {
  for (size_t i = 0; i < s.size();) {
    const size_t n = utf8_sequence_length(s, i);
    if (n == 0) return i;
    i += n;
  }
  return std::nullopt;
}

void require_utf8(const std::string& text, const std::string& what) {
  const auto bad = first_invalid_utf8(text);
  if (!bad) return;
  char hex[8];
  std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned char>(text[*bad]));
  throw InputError({what + ": byte " + std::to_string(*bad + 1) + " (" + hex +
                    ") is not UTF-8; subsim reads names, values and paths as UTF-8 text"});
}

std::string text_position(const std::string& file, const std::string& text, size_t at) {
  size_t line = 1, col = 1;
  for (size_t k = 0; k < at && k < text.size(); ++k) {
    if (text[k] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return file + ":" + std::to_string(line) + ":" + std::to_string(col);
}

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
    throw InputError({"--set " + text + ": the path must start with `vehicle.` or `maneuver.` and name a key"});
  o.document = parts[0];
  o.path.assign(parts.begin() + 1, parts.end());
  if (o.value.empty()) throw InputError({"--set " + text + ": empty value"});
  return o;
}

void apply_overrides(YAML::Node& root, const std::vector<Override>& overrides, const std::string& document,
                     ErrorList& errors) {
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

std::optional<double> read_finite(const YAML::Node& n, const std::string& where, ErrorList& errs) {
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

std::string path_relative_to(const std::string& file, const std::string& p) {
  namespace fs = std::filesystem;
  if (p.empty() || fs::path(p).is_absolute()) return p;
  if (p.find('/') == std::string::npos && p.find('.') == std::string::npos) return p;  // shipped name
  return (fs::path(file).parent_path() / p).string();
}

}  // namespace subsim
