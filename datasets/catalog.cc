#include "datasets/catalog.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

namespace subsim {
namespace fs = std::filesystem;

std::string datasets_dir() {
  if (const char* env = std::getenv("SUBSIM_DATASETS")) return env;
  return SUBSIM_DATASETS_DIR;
}

namespace {

std::vector<CatalogEntry> list(const std::string& sub) {
  std::vector<CatalogEntry> out;
  const fs::path dir = fs::path(datasets_dir()) / sub;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".yaml") continue;
    CatalogEntry c{e.path().stem().string(), e.path().string(), ""};
    try {
      YAML::Node n = YAML::LoadFile(c.path);
      if (n["description"]) {
        c.description = n["description"].as<std::string>();
        c.description = c.description.substr(0, c.description.find('\n'));
      }
    } catch (const std::exception&) {
      c.description = "(unreadable)";
    }
    out.push_back(c);
  }
  std::sort(out.begin(), out.end(), [](auto& a, auto& b) { return a.name < b.name; });
  return out;
}

std::string resolve(const std::string& arg, const std::string& sub) {
  if (fs::exists(arg)) return arg;
  const fs::path p = fs::path(datasets_dir()) / sub / (arg + ".yaml");
  if (fs::exists(p)) return p.string();
  return arg;
}

}  // namespace

std::vector<CatalogEntry> shipped_vehicles() { return list("vehicles"); }
std::vector<CatalogEntry> shipped_maneuvers() { return list("maneuvers"); }
std::string resolve_vehicle(const std::string& arg) { return resolve(arg, "vehicles"); }
std::string resolve_maneuver(const std::string& arg) { return resolve(arg, "maneuvers"); }
std::string resolve_sensors(const std::string& arg) { return resolve(arg, "sensors"); }

}  // namespace subsim
