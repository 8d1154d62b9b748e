#include "fitting/fit_config.h"

#include <algorithm>

#include "model/input.h"

namespace subsim {
FitConfig load_fit_config(const std::string& path) {
  YAML::Node root = load_yaml_file(path);
  ErrorList errors;
  FitConfig c;
  c.file = path;
  MapReader top(root, path, "", errors);
  c.vehicle = path_relative_to(path, top.string("vehicle"));
  if (top.has("sensors")) c.sensors = path_relative_to(path, top.string("sensors"));
  if (top.has("model"))
    c.model = top.choice("model", {"revised", "augmented"}) == "augmented" ? ModelKind::Augmented
                                                                          : ModelKind::Revised;
  c.duration = top.optional_number("duration");
  c.huber = top.optional_number("huber");
  if (top.has("max_iterations")) c.max_iterations = top.integer("max_iterations");
  if (auto sg = top.map("sigma")) {
    for (const std::string& k : sg->keys_consuming_all()) {
      const auto col = column_of(k);
      if (!col || *col == cT) {
        sg->error(k, "not a subsim output channel (docs/cli.md)");
        continue;
      }
      const auto v = read_finite(sg->node(k), sg->where(k), errors);
      if (v && !(*v > 0)) sg->error(k, "σ must be positive");
      if (v) c.sigma[*col] = *v;
    }
  }
  if (!top.has("free")) {
    errors.add(top.where() + ": missing required key `free` (a list of coefficients)");
  } else {
    YAML::Node fr = top.node("free");
    if (!fr.IsSequence() || fr.size() == 0) {
      top.error("free", "expected a non-empty list of coefficient names or {name, initial, lower, upper, prior}");
    } else {
      for (size_t i = 0; i < fr.size(); ++i) {
        FreeCoefficient f;
        const std::string where = "free[" + std::to_string(i) + "]";
        if (fr[i].IsScalar()) {
          f.name = fr[i].Scalar();
        } else {
          MapReader m(fr[i], path, where, errors);
          f.name = m.string("name");
          f.initial = m.optional_number("initial");
          f.lower = m.optional_number("lower");
          f.upper = m.optional_number("upper");
          if (auto pr = m.map("prior")) {
            f.prior_mean = pr->number("mean");
            f.prior_sigma = pr->positive("sigma");
            pr->finish();
          }
          m.finish();
        }
        if (!term_id(f.name))
          errors.add(path + ":" + std::to_string(line_of(fr[i])) + ": " + where +
                     ": unknown coefficient `" + f.name + "`");
        if (f.lower && f.upper && !(*f.lower < *f.upper))
          errors.add(path + ":" + std::to_string(line_of(fr[i])) + ": " + where + ": lower must be below upper");
        c.free.push_back(f);
      }
    }
  }
  if (!top.has("trials")) {
    errors.add(top.where() + ": missing required key `trials`");
  } else {
    YAML::Node tr = top.node("trials");
    if (!tr.IsSequence() || tr.size() == 0) {
      top.error("trials", "expected a non-empty list of {maneuver, data, format}");
    } else {
      for (size_t i = 0; i < tr.size(); ++i) {
        MapReader m(tr[i], path, "trials[" + std::to_string(i) + "]", errors);
        FitTrialSpec t;
        t.maneuver = path_relative_to(path, m.string("maneuver"));
        t.data = path_relative_to(path, m.string("data"));
        if (auto f = m.map("format")) {
          t.format.time_column = f->string("time_column", std::string("t"));
          t.format.time_offset = f->number("time_offset", 0.0);
          if (auto cols = f->map("columns")) {
            for (const std::string& src : cols->keys_consuming_all()) {
              MapReader cm(cols->node(src), path, key_path(cols->path(), src), errors);
              ColumnMapping map;
              map.source = src;
              const std::string ch = cm.string("channel");
              const auto col = column_of(ch);
              if (!col || *col == cT) cm.error("channel", "not a subsim output channel: `" + ch + "`");
              else map.channel = *col;
              map.scale = cm.number("scale", 1.0);
              map.offset = cm.number("offset", 0.0);
              cm.finish();
              t.format.mappings.push_back(map);
            }
          }
          f->finish();
        }
        m.finish();
        c.trials.push_back(t);
      }
    }
  }
  if (top.has("ties")) {
    YAML::Node ts = top.node("ties");
    if (!ts.IsSequence()) top.error("ties", "expected a list of {coefficient, to, factor}");
    for (size_t i = 0; ts.IsSequence() && i < ts.size(); ++i) {
      MapReader m(ts[i], path, "ties[" + std::to_string(i) + "]", errors);
      Tie t;
      t.coefficient = m.string("coefficient");
      t.leader = m.string("to");
      t.factor = m.number("factor", 1.0);
      for (const std::string* n : {&t.coefficient, &t.leader})
        if (!term_id(*n)) errors.add(path + ":" + std::to_string(line_of(ts[i])) + ": ties[" + std::to_string(i) +
                                     "]: unknown coefficient `" + *n + "`");
      m.finish();
      c.ties.push_back(t);
    }
  }
  auto name_list = [&](const char* key, auto&& each) {
    if (!top.has(key)) return;
    YAML::Node l = top.node(key);
    if (!l.IsSequence()) {
      top.error(key, "expected a list");
      return;
    }
    for (size_t i = 0; i < l.size(); ++i) {
      const std::string n = l[i].IsScalar() ? l[i].Scalar() : "";
      if (!each(n))
        errors.add(path + ":" + std::to_string(line_of(l[i])) + ": " + key + "[" + std::to_string(i) + "]: `" + n +
                   "` is not " + (std::string(key) == "bias"     ? "an output channel"
                                  : std::string(key) == "inputs" ? "one of dr dss dsp db rpm"
                                                                 : "one of u v w p q r phi theta psi z"));
    }
  };
  name_list("bias", [&](const std::string& n) {
    const auto col = column_of(n);
    if (col && *col != cT) c.bias.push_back(*col);
    return col && *col != cT;
  });
  name_list("initial_state", [&](const std::string& n) {
    const auto o = state_offset_of(n);
    if (o) c.initial_state.push_back(*o);
    return o.has_value();
  });
  if (top.has("inputs")) c.inputs.emplace();
  name_list("inputs", [&](const std::string& n) {
    const auto col = column_of(n);
    const bool ok = col && (*col == cDr || *col == cDss || *col == cDsp || *col == cDb || *col == cRpm);
    if (ok) c.inputs->push_back(*col);
    return ok;
  });
  if (top.has("segment")) c.segment = top.positive("segment");
  if (top.has("multistart")) c.multistart = top.integer("multistart");
  if (top.has("seed")) {
    const int seed = top.integer("seed");
    if (seed < 0) top.error("seed", "expected a seed >= 0");
    c.seed = static_cast<std::uint64_t>(std::max(seed, 0));
  }
  if (c.multistart && *c.multistart < 1) top.error("multistart", "expected at least 1 start");
  if (c.max_iterations && *c.max_iterations < 0) top.error("max_iterations", "expected a count >= 0");
  c.cross_validate = top.boolean("cross_validate", false);
  top.finish();
  errors.throw_if_any();
  return c;
}

}  // namespace subsim
