#include "fitting/measurements.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "model/input.h"

namespace subsim {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  for (auto& s : out) {  // trim spaces
    const size_t a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
    s = a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
  }
  return out;
}

}  // namespace

size_t Measurements::missing() const {
  size_t n = 0;
  for (const auto& c : values)
    for (double v : c) n += std::isnan(v);
  return n;
}

std::optional<Column> column_of(const std::string& name) {
  const auto& names = column_names();
  for (int i = 0; i < kColumnCount; ++i)
    if (name == names[i]) return static_cast<Column>(i);
  return std::nullopt;
}

Measurements load_measurements(const std::string& path, const MeasurementFormat& fmt) {
  std::ifstream in(path);
  if (!in) throw InputError({path + ": cannot open file"});
  std::string line;
  if (!std::getline(in, line)) throw InputError({path + ":1: empty file, expected a header line"});
  const auto header = split(line);
  int tcol = -1;
  std::vector<std::pair<int, ColumnMapping>> used;  // source index, mapping
  ErrorList errors;
  for (size_t j = 0; j < header.size(); ++j) {
    const std::string& h = header[j];
    if (h == fmt.time_column) {
      tcol = static_cast<int>(j);
      continue;
    }
    bool mapped = false;
    for (const auto& m : fmt.mappings)
      if (m.source == h) used.push_back({static_cast<int>(j), m}), mapped = true;
    if (mapped) continue;
    if (!fmt.mappings.empty()) continue;  // with a mapping, other columns are ignored
    const auto c = column_of(h);
    if (!c || *c == cT) {
      errors.add(path + ":1: column `" + h + "`: not a subsim output channel (docs/cli.md) and "
                 "no mapping given for it");
      continue;
    }
    ColumnMapping m;
    m.source = h, m.channel = *c;
    used.push_back({static_cast<int>(j), m});
  }
  if (tcol < 0) errors.add(path + ":1: no time column `" + fmt.time_column + "`");
  for (const auto& m : fmt.mappings) {
    bool found = false;
    for (const auto& h : header) found |= h == m.source;
    if (!found) errors.add(path + ":1: mapped column `" + m.source + "` is not in the header");
  }
  errors.throw_if_any();
  Measurements out;
  for (const auto& u : used) out.channels.push_back(u.second.channel);
  out.values.assign(used.size(), {});
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty() || line == "\r") continue;
    const auto cells = split(line);
    const std::string where = path + ":" + std::to_string(lineno);
    if (cells.size() != header.size()) {
      errors.add(where + ": expected " + std::to_string(header.size()) + " columns, got " +
                 std::to_string(cells.size()));
      continue;
    }
    auto number = [&](const std::string& s, const std::string& col, bool allow_missing) -> double {
      if (allow_missing && (s.empty() || s == "nan" || s == "NaN" || s == "NAN")) return NAN;
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(s.c_str(), &end);
      if (s.empty() || *end != '\0' || !std::isfinite(v) || errno == ERANGE) {
        errors.add(where + ": column `" + col + "`: expected a number, got `" + s + "`");
        return NAN;
      }
      return v;
    };
    const double t = number(cells[tcol], fmt.time_column, false) + fmt.time_offset;
    if (!out.t.empty() && !(t > out.t.back())) {
      errors.add(where + ": time " + cells[tcol] + " does not increase");
      continue;
    }
    out.t.push_back(t);
    for (size_t k = 0; k < used.size(); ++k) {
      const auto& m = used[k].second;
      const double raw = number(cells[used[k].first], m.source, true);
      out.values[k].push_back(std::isnan(raw) ? NAN : m.scale * raw + m.offset);
    }
  }
  errors.throw_if_any();
  if (out.t.empty()) throw InputError({path + ": no data rows"});
  return out;
}

std::string measurements_csv(const Measurements& m) {
  std::ostringstream o;
  o << "t";
  for (Column c : m.channels) o << "," << column_names()[c];
  o << "\n";
  char buf[40];
  for (size_t i = 0; i < m.t.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.6f", m.t[i]);
    o << buf;
    for (size_t k = 0; k < m.channels.size(); ++k) {
      o << ",";
      if (!std::isnan(m.values[k][i])) {
        std::snprintf(buf, sizeof buf, "%.9g", m.values[k][i]);
        o << buf;
      }
    }
    o << "\n";
  }
  return o.str();
}

}  // namespace subsim
