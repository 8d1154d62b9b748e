// SPDX-License-Identifier: BSD-3-Clause
#include "io/provenance.h"

#include <boost/uuid/detail/sha1.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <vector>

#include "io/version.h"

namespace subsim {
namespace {

struct Record {
  bool enabled = false;
  std::string command_line;
  nlohmann::ordered_json options = nlohmann::ordered_json::object();
  struct File {
    std::string path, sha1;
    size_t bytes = 0;
  };
  std::vector<File> files;
  std::vector<std::pair<std::string, std::string>> roles;  // role, path (in the order noted)
  std::mutex mu;
};

Record& record() {
  static Record r;
  return r;
}

std::string canonical(const std::string& path) {
  std::error_code ec;
  const auto p = std::filesystem::weakly_canonical(path, ec);
  return ec ? path : p.string();
}

}  // namespace

std::string sha1_hex(const std::string& bytes) {
  boost::uuids::detail::sha1 h;
  h.process_bytes(bytes.data(), bytes.size());
  boost::uuids::detail::sha1::digest_type d;
  h.get_digest(d);
  std::string out;
  char buf[9];
  for (unsigned w : d) {
    std::snprintf(buf, sizeof buf, "%08x", w);
    out += buf;
  }
  return out;
}

void provenance_enable(const std::string& command_line) {
  Record& r = record();
  std::lock_guard<std::mutex> lk(r.mu);
  r.enabled = true;
  r.command_line = command_line;
}

bool provenance_enabled() { return record().enabled; }

void provenance_set_options(const nlohmann::ordered_json& options) {
  Record& r = record();
  std::lock_guard<std::mutex> lk(r.mu);
  r.options = options;
}

void provenance_note_file(const std::string& path, const std::string& content) {
  Record& r = record();
  if (!r.enabled) return;
  const std::string p = canonical(path);
  std::lock_guard<std::mutex> lk(r.mu);
  for (const auto& f : r.files)
    if (f.path == p) return;
  r.files.push_back({p, sha1_hex(content), content.size()});
}

void provenance_note_role(const std::string& role, const std::string& path) {
  Record& r = record();
  if (!r.enabled) return;
  const std::string p = canonical(path);
  std::lock_guard<std::mutex> lk(r.mu);
  for (auto& [ro, pa] : r.roles)
    if (ro == role) {
      pa = p;
      return;
    }
  r.roles.emplace_back(role, p);
}

nlohmann::ordered_json provenance_json() {
  Record& r = record();
  std::lock_guard<std::mutex> lk(r.mu);
  nlohmann::ordered_json j;
  j["subsim_version"] = subsim_version();
  j["command_line"] = r.command_line;
  j["options"] = r.options;
  for (const auto& [role, path] : r.roles) {
    nlohmann::ordered_json e = {{"path", path}};
    for (const auto& f : r.files)
      if (f.path == path) e["sha1"] = f.sha1;
    j[role] = e;
  }
  j["inputs"] = nlohmann::ordered_json::array();
  for (const auto& f : r.files) j["inputs"].push_back({{"path", f.path}, {"bytes", f.bytes}, {"sha1", f.sha1}});
  return j;
}

nlohmann::ordered_json provenance_of(const nlohmann::ordered_json& source, const std::string& written_by) {
  nlohmann::ordered_json p;
  p["subsim_version"] = subsim_version();
  p["written_by"] = written_by;
  for (const char* role : {"vehicle", "maneuver"}) {
    if (!source.contains(role)) continue;
    const std::string path = source[role].get<std::string>();
    std::ifstream in(path, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    const std::string content = bytes.str();
    p[role] = {{"path", std::filesystem::weakly_canonical(path).string()},
               {"bytes", content.size()},
               {"sha1", sha1_hex(content)}};
    const std::string ov = std::string(role) + "_overrides";
    p[ov] = source.contains(ov) ? source[ov] : nlohmann::ordered_json::array();
  }
  if (source.contains("options")) p["options"] = source["options"];
  return p;
}

}  // namespace subsim
