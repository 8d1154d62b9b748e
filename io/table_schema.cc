// SPDX-License-Identifier: BSD-3-Clause
#include "io/table_schema.h"

#include <array>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "io/atomic_file.h"
#include "io/provenance.h"
#include "io/version.h"
#include "model/simulator.h"
#include "model/terms.h"

namespace subsim {
namespace {

// The meaning of each output column (docs/cli.md has the same table).
const std::array<const char*, kColumnCount>& column_meanings() {
  static const std::array<const char*, kColumnCount> m = {"time",
                                                          "earth position north",
                                                          "earth position east",
                                                          "depth (earth z, positive down)",
                                                          "roll angle phi (Euler Z-Y-X)",
                                                          "pitch angle theta (Euler Z-Y-X)",
                                                          "heading psi (Euler Z-Y-X; unwrapped in the consistent mode)",
                                                          "body surge velocity u",
                                                          "body sway velocity v",
                                                          "body heave velocity w",
                                                          "body roll rate p",
                                                          "body pitch rate q",
                                                          "body yaw rate r",
                                                          "shaft speed",
                                                          "rudder angle",
                                                          "starboard stern-plane angle",
                                                          "port stern-plane angle",
                                                          "bow-plane angle",
                                                          "angle of attack atan2(w, u)",
                                                          "sideslip angle asin(-v/U)",
                                                          "speed U = sqrt(u^2+v^2+w^2)",
                                                          "propeller thrust (with thrust deduction)",
                                                          "resistance (EHP table or the eta model's drag)",
                                                          "propulsion force in X, F_xp = thrust - drag",
                                                          "propeller torque",
                                                          "propeller loading ratio eta",
                                                          "multiplier of the eta terms (eta - 1, or Healey's epsilon)",
                                                          "weight of the Revised Standard hydrodynamics (LOFRAC)",
                                                          "weight of the zero-speed hydrodynamics (UPFRAC)",
                                                          "W - B, weight minus buoyancy (buoyancy steps included)",
                                                          "crossflow force Y",
                                                          "crossflow force Z",
                                                          "crossflow moment M",
                                                          "crossflow moment N",
                                                          "total right-hand side of the Z equation",
                                                          "total right-hand side of the M equation",
                                                          "propeller-race velocity at the rudders (signed)",
                                                          "propeller-race velocity at the stern planes (signed)",
                                                          "steady race velocity at the rudders c_r0",
                                                          "steady race velocity at the stern planes c_s0",
                                                          "far-field induced velocity u_ainf",
                                                          "effective angle of attack of the rudder",
                                                          "effective angle of attack of the starboard stern plane",
                                                          "effective angle of attack of the port stern plane",
                                                          "race-corrected vertical stability index G_v(t)",
                                                          "race-corrected horizontal stability index G_h(t)",
                                                          "norm of the attitude quaternion (1 in the listing mode)"};
  return m;
}

std::optional<int> channel_index(const std::string& name) {
  for (int c = 0; c < kColumnCount; ++c)
    if (name == column_names()[c]) return c;
  return std::nullopt;
}

const std::vector<std::pair<const char*, const char*>>& suffixes() {
  static const std::vector<std::pair<const char*, const char*>> s = {
      {"measured", "measured (the trial's log, at its sample times)"},
      {"initial", "simulated with the fit's starting coefficients"},
      {"fitted", "simulated with the fitted coefficients (and the trial's estimated biases and offsets)"},
      {"nominal", "simulated with the fit's estimates"},
      {"p05", "5 % point of the Monte-Carlo prediction band"},
      {"p50", "median of the Monte-Carlo prediction band"},
      {"p95", "95 % point of the Monte-Carlo prediction band"},
      {"linear_p05", "5 % point of the linearised prediction band"},
      {"linear_p95", "95 % point of the linearised prediction band"},
  };
  return s;
}

std::vector<std::string> header_fields(const std::string& csv) {
  std::string line = csv.substr(0, csv.find('\n'));
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',')
      out.push_back(cur), cur.clear();
    else
      cur += c;
  }
  out.push_back(cur);
  return out;
}

}  // namespace

std::optional<FieldInfo> describe_field(const std::string& name, Units units, const FieldDescriber& extra) {
  const auto& unit = column_units(units);
  if (const auto c = channel_index(name)) return FieldInfo{"number", unit[*c], column_meanings()[*c]};
  // The logged autopilot targets (fitting/measurements.h, Target).
  for (const auto& [target, c] :
       {std::pair{"heading_cmd", cPsi}, {"depth_cmd", cZ}, {"pitch_cmd", cTheta}, {"speed_cmd", cU}})
    if (name == target)
      return FieldInfo{"number", unit[c], std::string("autopilot target: commanded ") + column_meanings()[c]};
  // CHANNEL_SUFFIX, the longest suffix first (linear_p05 before p05).
  for (const auto& [suf, what] : suffixes()) {
    const std::string s = std::string("_") + suf;
    if (name.size() <= s.size() || name.compare(name.size() - s.size(), s.size(), s) != 0) continue;
    const std::string base = name.substr(0, name.size() - s.size());
    if (base.size() > 7 && base.compare(base.size() - 7, 7, "_linear") == 0) continue;  // X_linear_p05 below
    if (const auto c = channel_index(base))
      return FieldInfo{"number", unit[*c], std::string(column_meanings()[*c]) + ", " + what};
  }
  for (const char* lin : {"_linear_p05", "_linear_p95"}) {
    const std::string s = lin;
    if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0)
      if (const auto c = channel_index(name.substr(0, name.size() - s.size())))
        return FieldInfo{"number", unit[*c],
                         std::string(column_meanings()[*c]) + (s == "_linear_p05" ? ", 5 %" : ", 95 %") +
                             " point of the linearised prediction band"};
  }
  // COEFFICIENT:CHANNEL, a local sensitivity series d channel / d ln c.
  if (const auto colon = name.find(':'); colon != std::string::npos) {
    const auto id = term_id(name.substr(0, colon));
    const auto c = channel_index(name.substr(colon + 1));
    if (id && c)
      return FieldInfo{"number", unit[*c],
                       "d " + std::string(column_names()[*c]) + " / d ln " + name.substr(0, colon) +
                           ": the change of " + column_meanings()[*c] + " per unit relative change of the coefficient"};
  }
  if (const auto id = term_id(name))
    return FieldInfo{"number", "",
                     "coefficient " + name + " (prime, as in the vehicle file): " + std::string(term_table()[*id].doc)};
  if (name == "sample") return FieldInfo{"integer", "", "sample number"};
  if (name == "status") return FieldInfo{"string", "", "ok, or diverged (the run left the model's range)"};
  if (extra)
    if (auto e = extra(name)) return e;
  return std::nullopt;
}

std::string table_schema_json(const std::string& file_name, const std::string& csv, Units units,
                              const std::string& title, const FieldDescriber& extra,
                              const nlohmann::ordered_json* provenance) {
  nlohmann::ordered_json fields = nlohmann::ordered_json::array();
  for (const auto& f : header_fields(csv)) {
    const auto info = describe_field(f, units, extra);
    nlohmann::ordered_json j = {{"name", f}, {"type", info ? info->type : "number"}};
    if (info && !info->unit.empty() && info->unit != "-") j["unit"] = info->unit;
    j["description"] = info ? info->description : "undocumented";
    fields.push_back(j);
  }
  const std::string base = std::filesystem::path(file_name).filename().string();
  nlohmann::ordered_json j;
  j["profile"] = "tabular-data-resource";
  j["name"] = std::filesystem::path(base).stem().string();
  j["path"] = base;
  j["title"] = title;
  j["format"] = "csv";
  j["mediatype"] = "text/csv";
  j["encoding"] = "utf-8";
  j["dialect"] = {{"delimiter", ","}, {"header", true}};
  j["schema"] = {{"fields", fields}, {"missingValues", {"", "nan"}}};
  j["units"] = units == Units::SI ? "si (m, kg, s, N)" : "fss (ft, slug, s, lbf)";
  if (provenance) {
    j["provenance"] = *provenance;
  } else {
    j["provenance"] = provenance_json();
    if (!provenance_enabled()) j["provenance"]["note"] = "written by a program embedding subsim; no inputs recorded";
  }
  j["subsim_version"] = subsim_version();
  return j.dump(2) + "\n";
}

void write_csv_table(const std::string& path, const std::string& csv, Units units, const std::string& title,
                     const FieldDescriber& extra, const nlohmann::ordered_json* provenance) {
  const std::string schema = path + ".schema.json";
  write_file_atomic(schema, table_schema_json(path, csv, units, title, extra, provenance));
  try {
    write_file_atomic(path, csv);
  } catch (...) {
    std::remove(schema.c_str());
    throw;
  }
}

}  // namespace subsim
