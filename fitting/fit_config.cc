#include "fitting/fit_config.h"

#include <filesystem>

#include "model/input.h"

namespace subsim {
namespace {

// A path relative to the fit file, unless absolute or a bare shipped name (no '/' and no '.').
std::string relative_to(const std::string& file, const std::string& p) {
  namespace fs = std::filesystem;
  if (p.empty() || fs::path(p).is_absolute()) return p;
  if (p.find('/') == std::string::npos && p.find('.') == std::string::npos) return p;  // shipped name
  return (fs::path(file).parent_path() / p).string();
}

}  // namespace

FitConfig load_fit_config(const std::string& path) {
  YAML::Node root = load_yaml_file(path);
  ErrorList errors;
  FitConfig c;
  c.file = path;
  MapReader top(root, path, "", errors);
  c.vehicle = relative_to(path, top.string("vehicle"));
  if (top.has("sensors")) c.sensors = relative_to(path, top.string("sensors"));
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
        t.maneuver = relative_to(path, m.string("maneuver"));
        t.data = relative_to(path, m.string("data"));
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
  top.finish();
  errors.throw_if_any();
  return c;
}

}  // namespace subsim
