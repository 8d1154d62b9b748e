// SPDX-License-Identifier: BSD-3-Clause
#include "sensitivity/config.h"

#include <algorithm>

#include "io/input.h"

namespace subsim {
SensConfig load_sensitivity_config(const std::string& path) {
  YAML::Node root = load_yaml_file(path);
  ErrorList errors;
  SensConfig c;
  c.file = path;
  auto& s = c.settings;
  MapReader top(root, path, "", errors);
  if (top.has("vehicle")) c.vehicle = path_relative_to(path, top.string("vehicle"));
  if (top.has("maneuver")) c.maneuver = path_relative_to(path, top.string("maneuver"));
  if (top.has("model"))
    c.model = top.choice("model", {"revised", "augmented"}) == "augmented" ? ModelKind::Augmented : ModelKind::Revised;
  c.duration = top.optional_number("duration");
  if (top.has("method")) {
    s.method = *method_of_name(top.choice("method", {"oat", "local", "morris", "sobol"}, std::string("oat")));
    c.has_method = true;
  }
  if (top.has("kind")) {
    const auto k = top.choice("kind",
                              {"turn", "turn_reversal", "zigzag", "vertical_zigzag", "depth_change", "crashback",
                               "rise", "sink", "heading_change", "generic"},
                              std::string("generic"));
    s.kind = kind_of_name(k);
  }
  if (top.has("percent")) s.percent = top.positive("percent");
  if (top.has("trajectories")) s.trajectories = top.integer("trajectories");
  if (top.has("levels")) s.levels = top.integer("levels");
  if (top.has("samples")) {
    const int n = top.integer("samples");
    if (n < 8) top.error("samples", "expected at least 8 base samples");
    s.samples = static_cast<size_t>(std::max(n, 8));
  }
  if (top.has("bootstrap")) s.bootstrap = top.integer("bootstrap");
  if (top.has("replicates")) {
    s.replicates = top.integer("replicates");
    if (s.replicates < 1) top.error("replicates", "expected a count >= 1");
  }
  if (top.has("seed")) {
    const int seed = top.integer("seed");
    if (seed < 0) top.error("seed", "expected a seed >= 0");
    s.seed = static_cast<uint64_t>(std::max(seed, 0));
  }
  if (top.has("threads")) s.threads = top.integer("threads");
  if (top.has("metrics")) {
    YAML::Node ms = top.node("metrics");
    if (!ms.IsSequence() || ms.size() == 0) {
      top.error("metrics", "expected a non-empty list of metric names (docs/sensitivity.md)");
    } else {
      for (size_t i = 0; i < ms.size(); ++i) {
        const std::string n = ms[i].IsScalar() ? ms[i].Scalar() : "";
        if (!metric_of_name(n))
          errors.add(path + ":" + std::to_string(line_of(ms[i])) + ": metrics[" + std::to_string(i) +
                     "]: unknown metric `" + n + "` (docs/sensitivity.md lists them)");
        s.metrics.push_back(n);
      }
    }
  }
  if (top.has("params")) {
    YAML::Node ps = top.node("params");
    if (!ps.IsSequence() || ps.size() == 0) {
      top.error("params", "expected a non-empty list of coefficient names or {name, lower, upper}");
    } else {
      for (size_t i = 0; i < ps.size(); ++i) {
        const std::string where = "params[" + std::to_string(i) + "]";
        std::string name;
        if (ps[i].IsScalar()) {
          name = ps[i].Scalar();
        } else {
          MapReader m(ps[i], path, where, errors);
          name = m.string("name");
          const auto lo = m.optional_number("lower"), hi = m.optional_number("upper");
          if (lo.has_value() != hi.has_value()) m.error("lower", "give both lower and upper, or neither");
          if (lo && hi) {
            if (!(*lo < *hi)) m.error("lower", "lower must be below upper");
            s.bounds[name] = {*lo, *hi};
          }
          m.finish();
        }
        if (!term_id(name))
          errors.add(path + ":" + std::to_string(line_of(ps[i])) + ": " + where + ": " +
                     unknown_coefficient_text(name));
        s.params.push_back(name);
      }
    }
  }
  if (s.threads < 0) top.error("threads", "expected 0 (every core) or a positive count");
  if (s.bootstrap < 0) top.error("bootstrap", "expected a count >= 0");
  if (s.trajectories < 2) top.error("trajectories", "expected at least 2");
  if (s.levels < 2 || s.levels % 2) top.error("levels", "expected an even number >= 2");
  top.finish();
  errors.throw_if_any();
  return c;
}

}  // namespace subsim
