// SPDX-License-Identifier: BSD-3-Clause
// A trial's set-up for a fit, in one place: the inputs that drive it, the simulated span and the
// mapping of its sample times to output rows, the start taken from the log, the free set and
// the trial's own parameters.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "fitting/fit_internal.h"
#include "io/input.h"

namespace subsim {

std::vector<Column> input_channels(const FitTrial& t, const FitSettings& s) {
  const std::vector<Column> all = s.inputs ? *s.inputs : std::vector<Column>{cDr, cDss, cDsp, cDb};
  std::vector<Column> out;
  for (Column c : all)
    if (std::find(t.data.channels.begin(), t.data.channels.end(), c) != t.data.channels.end()) out.push_back(c);
  return out;
}

Maneuver driven_maneuver(const FitTrial& t, const FitSettings& s) {
  Maneuver m = t.maneuver;
  const auto& d = t.data;
  const auto inputs = input_channels(t, s);
  const bool both_planes_logged =
      std::count(inputs.begin(), inputs.end(), cDss) + std::count(inputs.begin(), inputs.end(), cDsp) == 2;
  for (Column c : inputs) {
    const size_t k = static_cast<size_t>(std::find(d.channels.begin(), d.channels.end(), c) - d.channels.begin());
    std::vector<double> ts, ys;
    const double unit = c == cRpm ? 1.0 : M_PI / 180;  // control angles are logged in degrees
    for (size_t i = 0; i < d.t.size(); ++i)
      if (!std::isnan(d.values[k][i])) ts.push_back(d.t[i]), ys.push_back(d.values[k][i] * unit);
    if (ts.empty())
      throw InputError({"fit: trial `" + t.name + "`: input column `" + column_names()[c] + "` has no samples"});
    Schedule sch(ts, ys);
    // A logged input replaces what drove that channel in the maneuver: the table, the automatic
    // zig-zag, or the autopilot loop (`inputs: none` keeps the autopilot flying the trial).
    auto& ap = m.autopilot;
    switch (c) {
      case cDr:
        m.rudder = sch, m.logged[0] = true;
        if (m.zigzag && !m.zigzag->vertical()) m.zigzag.reset();
        if (ap) ap->heading.reset();
        break;
      case cDss:
      case cDsp:
        (c == cDss ? m.stern_starboard : m.stern_port) = sch;
        m.logged[c == cDss ? 1 : 2] = true;
        if (ap && ap->roll && !both_planes_logged)
          throw InputError({"fit: trial `" + t.name +
                            "`: the maneuver's roll loop moves the stern planes apart, so one "
                            "logged plane cannot stand for both; log dss and dsp (or neither)"});
        if (ap) ap->roll.reset();
        if ((ap && ap->pitch) || (m.zigzag && m.zigzag->vertical())) {
          // The autopilot or the vertical zig-zag moved both planes together: one logged plane
          // moves both.
          if (!both_planes_logged) m.stern_starboard = m.stern_port = sch, m.logged[1] = m.logged[2] = true;
          if (ap) ap->pitch.reset(), ap->depth.reset();
          m.zigzag.reset();
        }
        break;
      case cDb:
        m.bow = sch, m.logged[3] = true;
        break;
      case cRpm:
        m.motor = MotorCommand::Rpm;
        m.command = sch;
        m.rpm_ratio = false;
        m.initial.rpm = ys.front();
        m.logged[4] = true;
        if (ap) ap->speed.reset();
        break;
      default:
        throw InputError(
            {std::string("fit: `") + column_names()[c] + "` cannot drive a simulation (inputs: dr dss dsp db rpm)"});
    }
  }
  // Logged targets drive the loops that still fly the trial, held from each sample to the next
  // (a sampled command); a loop that a logged surface replaced ignores its target.
  for (size_t k = 0; k < d.targets.size(); ++k) {
    const Target tg = d.targets[k];
    auto& ap = m.autopilot;
    std::optional<AutopilotLoop>* loop = !ap                     ? nullptr
                                         : tg == Target::Heading ? &ap->heading
                                         : tg == Target::Depth   ? &ap->depth
                                         : tg == Target::Pitch   ? &ap->pitch
                                                                 : &ap->speed;
    const bool replaced = (tg == Target::Heading && m.logged[0]) ||
                          ((tg == Target::Depth || tg == Target::Pitch) && m.logged[1]) ||
                          (tg == Target::Speed && m.logged[4]);
    if (replaced) continue;
    if (!loop || !*loop)
      throw InputError({"fit: trial `" + t.name + "`: the log has `" + target_name(tg) + "`, but the maneuver `" +
                        m.name + "` has no autopilot " +
                        std::string(target_name(tg)).substr(0, std::string(target_name(tg)).size() - 4) +
                        " loop for it to drive (add one under autopilot:, or drop the column)"});
    if (tg == Target::Pitch && ap->depth)
      throw InputError({"fit: trial `" + t.name +
                        "`: the log has `pitch_cmd`, but the maneuver's pitch loop takes its "
                        "target from the depth loop; log depth_cmd instead"});
    const double unit = tg == Target::Heading || tg == Target::Pitch ? M_PI / 180 : 1.0;
    std::vector<double> ts, ys;  // a step at each change: the old value to here, the new one from here
    for (size_t i = 0; i < d.t.size(); ++i) {
      const double y = d.target_values[k][i] * unit;
      if (std::isnan(y) || (!ys.empty() && y == ys.back())) continue;
      if (!ys.empty()) ts.push_back(d.t[i]), ys.push_back(ys.back());
      ts.push_back(d.t[i]), ys.push_back(y);
    }
    if (ts.empty())
      throw InputError({"fit: trial `" + t.name + "`: target column `" + target_name(tg) + "` has no samples"});
    (*loop)->target = Schedule(ts, ys);
  }
  if (m.autopilot && !m.autopilot->heading && !m.autopilot->depth && !m.autopilot->pitch && !m.autopilot->speed &&
      !m.autopilot->roll)
    m.autopilot.reset();
  return m;
}

namespace fit_detail {
namespace {

std::string num(double x, int digits = 6) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, x);
  return b;
}

double sigma_of(const FitSettings& s, Column c) {
  const auto it = s.sigma.find(c);
  return it == s.sigma.end() ? 1.0 : it->second;
}

const std::array<double, 3>* position_of(const FitSettings& s, Column c) {
  const auto it = s.sensor_position.find(c);
  return it == s.sensor_position.end() ? nullptr : &it->second;
}

// The heading and position at t = 0 from the log's first sample of each (within its first 2 s,
// carried back to t = 0 along the maneuver's initial velocity and yaw rate), where the maneuver
// does not give them and the log disagrees with the maneuver's value by more than 3σ of the
// channel (a log that agrees within its noise keeps the exact start). ψ comes first, so that
// x and y are carried back along the log's heading.
void start_from_log(const FitTrial& t, const FitSettings& s, Maneuver& m, TrialSummary& sum) {
  const auto& d = t.data;
  struct Item {
    Column c;
    const char* key;
    double* state;
    double unit;  // output unit → state unit
  };
  InitialState& st = m.initial;
  const Item items[] = {
      {cPsi, "psi", &st.psi, M_PI / 180}, {cX, "x", &st.x, 1.0}, {cY, "y", &st.y, 1.0}, {cZ, "z", &st.z, 1.0}};
  for (const auto& it : items) {
    if (std::find(m.initial_keys.begin(), m.initial_keys.end(), it.key) != m.initial_keys.end()) continue;
    const auto ch = std::find(d.channels.begin(), d.channels.end(), it.c);
    if (ch == d.channels.end()) continue;
    const auto& vals = d.values[static_cast<size_t>(ch - d.channels.begin())];
    for (size_t i = 0; i < d.t.size() && d.t[i] <= 2.0; ++i) {
      if (std::isnan(vals[i]) || d.t[i] < -1e-9) continue;
      // The rate of the channel at the start: the earth velocity of R(φ, θ, ψ)·(u, v, w) plus
      // the current, or the yaw rate.
      const double cf = std::cos(st.phi), sf = std::sin(st.phi), ct = std::cos(st.theta), sth = std::sin(st.theta);
      const double cp = std::cos(st.psi), sp = std::sin(st.psi);
      double rate = 0;
      if (it.c == cPsi) rate = (sf / ct * st.q + cf / ct * st.r) / it.unit;
      if (it.c == cX)
        rate = cp * ct * st.u + (cp * sth * sf - sp * cf) * st.v + (cp * sth * cf + sp * sf) * st.w + m.current[0];
      if (it.c == cY)
        rate = sp * ct * st.u + (sp * sth * sf + cp * cf) * st.v + (sp * sth * cf - cp * sf) * st.w + m.current[1];
      if (it.c == cZ) rate = -sth * st.u + ct * sf * st.v + ct * cf * st.w + m.current[2];
      // The sensor reads the origin's value plus its offset R·r at the maneuver's attitude.
      std::array<double, kColumnCount> row{};
      row[cPhi] = st.phi * 180 / M_PI, row[cTheta] = st.theta * 180 / M_PI, row[cPsi] = st.psi * 180 / M_PI;
      const double lever = it.c == cPsi ? 0.0 : observed_at_sensor(row, it.c, position_of(s, it.c));
      const double logged = vals[i] - lever - rate * std::max(d.t[i], 0.0);
      const double now = *it.state / it.unit;
      const double diff = wrap_difference(logged - now, it.c);
      if (std::abs(diff) > 3 * sigma_of(s, it.c)) {
        *it.state = (it.c == cPsi ? now + diff : logged) * it.unit;
        sum.initial_from_log.push_back(
            std::string(it.key) + " = " + num(*it.state / it.unit) + (it.c == cPsi ? " deg" : "") +
            " from the log's sample at t = " + num(d.t[i], 4) + " s (the maneuver's start was " + num(now) + ")");
      }
      break;
    }
  }
}

}  // namespace

TrialSetup setup_trial(const FitTrial& t, const FitSettings& s) {
  TrialSetup ts;
  ts.maneuver = driven_maneuver(t, s);
  const auto inputs = input_channels(t, s);
  const auto& d = t.data;
  auto& sum = ts.summary;
  sum.trial = t.name;
  if (d.t.empty()) throw InputError({"fit: trial `" + t.name + "` has no data rows"});
  sum.log_first = d.t.front(), sum.log_last = d.t.back();
  // The simulated span: the log's, unless --duration asks for the first S seconds.
  const double T = s.sim.duration.value_or(d.t.back());
  if (!(T > 0))
    throw InputError({"fit: trial `" + t.name + "`: the log spans " + num(sum.log_first) + " to " + num(sum.log_last) +
                      " s, so nothing of it lies after t = 0 where the maneuver starts; shift its time "
                      "(--time-zero first, or map t=TIME-OFFSET)"});
  sum.duration = T;
  ts.sim = s.sim;
  ts.sim.duration = T;
  ts.sim.mode = Mode::Consistent;
  ts.sim.diagnostics = false;  // the fitted channels are states and controls
  ts.sim.output_times.clear();
  ts.row_of.assign(d.t.size(), kNoRow);
  for (size_t i = 0; i < d.t.size(); ++i) {
    if (d.t[i] < -1e-9 || d.t[i] > T + 1e-9) continue;
    if (d.t[i] > 1e-9) {
      ts.sim.output_times.push_back(std::min(d.t[i], T));
      ts.row_of[i] = ts.sim.output_times.size();
    } else {
      ts.row_of[i] = 0;
    }
  }
  size_t before = 0, after = 0;
  for (size_t k = 0; k < d.channels.size(); ++k) {
    const Column c = d.channels[k];
    if (std::find(inputs.begin(), inputs.end(), c) != inputs.end()) continue;  // drives, not fitted
    const double sig = sigma_of(s, c);
    for (size_t i = 0; i < d.t.size(); ++i) {
      const bool missing = std::isnan(d.values[k][i]);
      if (ts.row_of[i] == kNoRow) {
        if (!missing) (d.t[i] < 0 ? before : after)++;
        continue;
      }
      if (missing) {
        ++sum.missing;
        continue;
      }
      ts.samples.push_back({ts.row_of[i], c, d.values[k][i], sig, d.t[i], position_of(s, c)});
    }
  }
  // Samples after a requested --duration are clipped by that request; any other sample
  // outside the span is an error unless --clip.
  const bool asked = s.sim.duration.has_value();
  if ((before > 0 || (after > 0 && !asked)) && !s.clip) {
    const size_t total = ts.samples.size() + sum.missing + before + after;
    throw InputError({"fit: trial `" + t.name + "`: " + std::to_string(before + after) + " of " +
                      std::to_string(total) + " samples lie outside the simulated span [0, " + num(T) + "] s (" +
                      std::to_string(before) + " before t = 0, " + std::to_string(after) + " after; the log spans " +
                      num(sum.log_first) + " to " + num(sum.log_last) +
                      " s). Shift the log's time (--time-zero first, or map t=TIME-OFFSET), or "
                      "pass --clip to leave them out"});
  }
  sum.clipped = before + after;
  sum.samples = ts.samples.size();
  if (ts.samples.empty())
    throw InputError({"fit: trial `" + t.name + "` has no samples of a fitted channel in [0, " + num(T) + "] s"});
  ts.maneuver.duration = T;
  start_from_log(t, s, ts.maneuver, sum);
  return ts;
}

std::vector<double> FreeSet::dimensional(const Vehicle& v, const double* x) const {
  std::vector<double> c = v.dimensional;
  for (size_t j = 0; j < ids.size(); ++j) c[ids[j]] = x[j] * scale[j];
  for (const auto& f : followers) c[f.id] = x[f.leader] * f.ratio;
  return c;
}

std::vector<JetChunk> jet_plan(size_t n) {
  std::vector<JetChunk> plan;
  for (size_t j0 = 0; j0 < n;) {
    const size_t rest = n - j0;
    const int w = rest > 8 ? 12 : rest > 4 ? 8 : 4;
    plan.push_back({j0, w});
    j0 += static_cast<size_t>(w);
  }
  return plan;
}

FreeSet free_set(const Vehicle& v, const FitSettings& s, const std::vector<double>& start_primes) {
  FreeSet fs;
  ErrorList errs;
  for (size_t j = 0; j < s.free.size(); ++j) {
    const auto id = term_id(s.free[j].name);
    if (!id) {
      errs.add("fit: " + unknown_coefficient_text(s.free[j].name));
      continue;
    }
    for (int prev : fs.ids)
      if (prev == *id) errs.add("fit: coefficient `" + s.free[j].name + "` is free twice");
    fs.ids.push_back(*id);
    const double c0 = start_primes[j] * prime_scale(v, *id);
    // Scale by the initial magnitude (or, for a zero start, by 1e-3 of the prime unit).
    fs.scale.push_back(std::abs(c0) > 0 ? std::abs(c0) : 1e-3 * prime_scale(v, *id));
  }
  for (const auto& t : s.ties) {
    const auto id = term_id(t.coefficient), lid = term_id(t.leader);
    if (!id || !lid) {
      errs.add("fit: tie `" + t.coefficient + " = " + t.leader + "`: unknown coefficient");
      continue;
    }
    size_t leader = fs.ids.size();
    for (size_t j = 0; j < fs.ids.size(); ++j)
      if (fs.ids[j] == *lid) leader = j;
    if (leader == fs.ids.size())
      errs.add("fit: tie `" + t.coefficient + "`: its leader `" + t.leader + "` is not free");
    for (int f : fs.ids)
      if (f == *id) errs.add("fit: tie `" + t.coefficient + "`: a tied coefficient cannot also be free");
    for (const auto& f : fs.followers)
      if (f.id == *id) errs.add("fit: `" + t.coefficient + "` is tied twice");
    if (!std::isfinite(t.factor)) errs.add("fit: tie `" + t.coefficient + "`: factor must be finite");
    if (leader == fs.ids.size()) continue;
    // follower dim = factor · leader prime · ps(F) = x_L · scale_L · factor · ps(F) / ps(L)
    fs.followers.push_back({*id, leader, fs.scale[leader] * t.factor * prime_scale(v, *id) / prime_scale(v, *lid)});
  }
  errs.throw_if_any();
  return fs;
}

TrialExtras trial_extras(const TrialSetup& ts, const FitSettings& s) {
  TrialExtras x;
  x.bias_of.assign(ts.samples.size(), -1);
  x.current_of.assign(ts.samples.size(), -1);
  for (Column c : s.bias_channels) {
    bool has = false;
    for (size_t r = 0; r < ts.samples.size(); ++r)
      if (ts.samples[r].channel == c) x.bias_of[r] = static_cast<int>(x.n_bias), has = true;
    if (has) x.names.push_back(std::string("bias_") + column_names()[c]), ++x.n_bias;
  }
  for (CurrentAxis a : s.current) {
    const Column c = a == CurrentAxis::North ? cX : a == CurrentAxis::East ? cY : cZ;
    bool has = false;
    const int idx = static_cast<int>(x.n_bias + x.n_current);
    for (size_t r = 0; r < ts.samples.size(); ++r)
      if (ts.samples[r].channel == c) x.current_of[r] = idx, has = true;
    if (has) {
      x.names.push_back(a == CurrentAxis::North  ? "current_north"
                        : a == CurrentAxis::East ? "current_east"
                                                 : "current_down");
      ++x.n_current;
    }
  }
  for (StateOffset o : s.initial_offsets) x.names.push_back(std::string("initial_") + state_offset_name(o));
  return x;
}

}  // namespace fit_detail
}  // namespace subsim
