// SPDX-License-Identifier: BSD-3-Clause
#include "sensitivity/metrics.h"

#include <algorithm>

namespace subsim {

namespace {

struct KindName {
  ManeuverKind kind;
  const char* name;
};
constexpr KindName kKinds[] = {
    {ManeuverKind::Turn, "turn"},
    {ManeuverKind::TurnReversal, "turn_reversal"},
    {ManeuverKind::ZigZag, "zigzag"},
    {ManeuverKind::DepthChange, "depth_change"},
    {ManeuverKind::Crashback, "crashback"},
    {ManeuverKind::Rise, "rise"},
    {ManeuverKind::Sink, "sink"},
    {ManeuverKind::HeadingChange, "heading_change"},
    {ManeuverKind::VerticalZigZag, "vertical_zigzag"},
    {ManeuverKind::Generic, "generic"},
};

// First time a schedule leaves its initial value (0 if it starts away from zero, or never).
double first_change(const Schedule& s) {
  const auto& t = s.times();
  const auto& y = s.values();
  if (y.empty()) return 0;
  for (size_t i = 1; i < y.size(); ++i)
    if (y[i] != y[0]) return t[i - 1];
  return 0;
}

bool has_both_signs(const Schedule& s) {
  const auto& y = s.values();
  return std::any_of(y.begin(), y.end(), [](double v) { return v > 0; }) &&
         std::any_of(y.begin(), y.end(), [](double v) { return v < 0; });
}

bool changes(const Schedule& s) {
  for (double y : s.values())
    if (y != s.values().front()) return true;
  return false;
}

bool nonzero(const Schedule& s) {
  const auto& y = s.values();
  return std::any_of(y.begin(), y.end(), [](double v) { return v != 0; });
}

}  // namespace

const char* kind_name(ManeuverKind k) {
  for (const auto& e : kKinds)
    if (e.kind == k) return e.name;
  return "generic";
}

std::optional<ManeuverKind> kind_of_name(const std::string& s) {
  for (const auto& e : kKinds)
    if (s == e.name) return e.kind;
  return std::nullopt;
}

ManeuverKind maneuver_kind(const Maneuver& m) {
  if (m.zigzag) return m.zigzag->vertical() ? ManeuverKind::VerticalZigZag : ManeuverKind::ZigZag;
  if (!m.buoyancy_steps.empty()) {
    double net = 0;
    for (const auto& b : m.buoyancy_steps) net += b.delta;
    return net > 0 ? ManeuverKind::Rise : ManeuverKind::Sink;
  }
  const auto& c = m.command.values();
  if (!c.empty() && c.front() > 0 && std::any_of(c.begin(), c.end(), [](double v) { return v < 0; }))
    return ManeuverKind::Crashback;
  if (has_both_signs(m.rudder)) return ManeuverKind::TurnReversal;
  if (nonzero(m.rudder)) return ManeuverKind::Turn;
  if (nonzero(m.stern_starboard) || nonzero(m.stern_port) || nonzero(m.bow)) return ManeuverKind::DepthChange;
  if (m.autopilot && m.autopilot->depth && changes(m.autopilot->depth->target)) return ManeuverKind::DepthChange;
  if (m.autopilot && m.autopilot->heading && changes(m.autopilot->heading->target)) return ManeuverKind::HeadingChange;
  return ManeuverKind::Generic;
}

std::vector<Metric> default_metrics(ManeuverKind k, const Maneuver& m) {
  std::vector<Metric> out = default_metrics(k);
  if (!m.autopilot || !m.autopilot->depth) return out;
  auto add = [&](Metric x) {
    if (std::find(out.begin(), out.end(), x) == out.end()) out.push_back(x);
  };
  if (k == ManeuverKind::Turn || k == ManeuverKind::TurnReversal || k == ManeuverKind::ZigZag) {
    add(Metric::DepthChangeMax), add(Metric::PitchMax), add(Metric::RollMax);
  } else if (k == ManeuverKind::DepthChange) {
    add(Metric::DepthTime90);
  }
  return out;
}

const std::vector<MetricInfo>& metric_table() {
  static const std::vector<MetricInfo> t = {
      {Metric::Advance, "advance", "L",
       "distance along the approach course from the rudder execute to a 90° heading change"},
      {Metric::Transfer, "transfer", "L", "distance across the approach course at a 90° heading change"},
      {Metric::TacticalDiameter, "tactical_diameter", "L",
       "distance across the approach course at a 180° heading change"},
      {Metric::TurningDiameter, "turning_diameter", "L",
       "diameter of the horizontal track circle in the steady turn (the last quarter of the run)"},
      {Metric::TurnRate, "turn_rate", "deg/s", "mean |r| over the last quarter of the run"},
      {Metric::SpeedLoss, "speed_loss", "1", "1 − U/U0, U the mean speed over the last quarter of the run"},
      {Metric::ReversalTime, "reversal_time", "s", "from the rudder reversal until the turn rate r changes sign"},
      {Metric::SpeedLossMax, "speed_loss_max", "1", "1 − min(U)/U0 over the run"},
      {Metric::Overshoot1, "overshoot1", "deg", "heading change beyond the check heading after the first check"},
      {Metric::Overshoot2, "overshoot2", "deg", "heading change beyond the check heading after the second check"},
      {Metric::Period, "period", "s", "time from the first check to the third (one full cycle)"},
      {Metric::FirstExecuteTime, "first_check_time", "s", "time from the start of the zig-zag to the first check"},
      {Metric::PitchOvershoot1, "pitch_overshoot1", "deg",
       "vertical zig-zag: pitch change beyond the check pitch after the first check"},
      {Metric::PitchOvershoot2, "pitch_overshoot2", "deg",
       "vertical zig-zag: pitch change beyond the check pitch after the second check"},
      {Metric::DepthOvershoot1, "depth_overshoot1", "L",
       "vertical zig-zag: the further depth change from the first check (the planes' first reversal) to the depth's "
       "turning point"},
      {Metric::DepthChangeMax, "depth_change_max", "L", "largest |z − z0| over the run"},
      {Metric::DepthOvershoot, "depth_overshoot", "L", "largest |z − z0| less the final |z − z0|"},
      {Metric::SettlingTime, "settling_time", "s",
       "from the first plane movement to the last time z is outside ±5 % of the largest change around its final value"},
      {Metric::PitchMax, "pitch_max", "deg", "pitch angle of largest magnitude (signed)"},
      {Metric::RollMax, "roll_max", "deg", "roll angle of largest magnitude (signed)"},
      {Metric::DepthTime90, "depth_time_90", "s",
       "from the depth command (or the first plane movement) until |z − z0| first reaches 90 % of its final value"},
      {Metric::HeadingOvershoot, "heading_overshoot", "deg",
       "largest heading change beyond the final one, after the heading command"},
      {Metric::HeadingTime90, "heading_time_90", "s",
       "from the heading command until the heading change first reaches 90 % of its final value"},
      {Metric::StoppingTime, "stopping_time", "s", "from the first rpm change until u = 0"},
      {Metric::StoppingDistance, "stopping_distance", "L",
       "distance along the approach course from the first rpm change until u = 0"},
      {Metric::HeadingChange, "heading_change", "deg", "heading change from the first rpm change until u = 0"},
      {Metric::OffTrack, "off_track", "L", "|distance across the approach course| when u = 0"},
      {Metric::AlphaMax, "alpha_max", "deg",
       "largest |α| over the run (|α| in [0°, 180°], continuous through a tumble)"},
      {Metric::TimeToDepthChange, "time_to_depth_change", "s", "time until |z − z0| reaches one vehicle length"},
      {Metric::PositionError, "position_error", "L", "RMS over the output rows of |(x, y, z) − nominal|"},
      {Metric::AttitudeError, "attitude_error", "deg", "RMS over the output rows of |(φ, θ, ψ) − nominal|"},
      {Metric::VelocityError, "velocity_error", "L/s", "RMS over the output rows of |(u, v, w) − nominal|"},
  };
  return t;
}

std::optional<Metric> metric_of_name(const std::string& s) {
  for (const auto& m : metric_table())
    if (s == m.name) return m.id;
  return std::nullopt;
}

std::vector<Metric> default_metrics(ManeuverKind k) {
  std::vector<Metric> m;
  switch (k) {
    case ManeuverKind::Turn:
      m = {Metric::Advance,         Metric::Transfer, Metric::TacticalDiameter,
           Metric::TurningDiameter, Metric::TurnRate, Metric::SpeedLoss};
      break;
    case ManeuverKind::TurnReversal:
      m = {Metric::ReversalTime, Metric::SpeedLossMax, Metric::TurnRate, Metric::PitchMax};
      break;
    case ManeuverKind::ZigZag:
      m = {Metric::Overshoot1, Metric::Overshoot2, Metric::Period, Metric::FirstExecuteTime};
      break;
    case ManeuverKind::VerticalZigZag:
      m = {Metric::PitchOvershoot1, Metric::PitchOvershoot2, Metric::DepthOvershoot1, Metric::Period,
           Metric::FirstExecuteTime};
      break;
    case ManeuverKind::DepthChange:
      m = {Metric::DepthChangeMax, Metric::DepthOvershoot, Metric::SettlingTime, Metric::PitchMax};
      break;
    case ManeuverKind::Crashback:
      m = {Metric::StoppingTime, Metric::StoppingDistance, Metric::HeadingChange, Metric::OffTrack};
      break;
    case ManeuverKind::HeadingChange:
      m = {Metric::HeadingOvershoot, Metric::HeadingTime90, Metric::RollMax};
      break;
    case ManeuverKind::Rise:
    case ManeuverKind::Sink:
      m = {Metric::PitchMax, Metric::AlphaMax, Metric::TimeToDepthChange};
      break;
    case ManeuverKind::Generic:
      break;
  }
  m.push_back(Metric::PositionError);
  m.push_back(Metric::AttitudeError);
  m.push_back(Metric::VelocityError);
  return m;
}

MetricContext metric_context(const Vehicle& v, const Maneuver& m) {
  MetricContext c;
  c.kind = maneuver_kind(m);
  c.length = v.length;
  switch (c.kind) {
    case ManeuverKind::Turn:
    case ManeuverKind::TurnReversal:
      c.event_time = first_change(m.rudder);
      break;
    case ManeuverKind::ZigZag:
    case ManeuverKind::VerticalZigZag:
      c.event_time = m.zigzag->start;
      break;
    case ManeuverKind::DepthChange: {
      double t = 1e300;
      for (const Schedule* s : {&m.stern_starboard, &m.stern_port, &m.bow})
        if (nonzero(*s)) t = std::min(t, first_change(*s));
      if (m.autopilot && m.autopilot->depth && changes(m.autopilot->depth->target))
        t = std::min(t, first_change(m.autopilot->depth->target));
      c.event_time = t;
      break;
    }
    case ManeuverKind::Crashback:
      c.event_time = first_change(m.command);
      break;
    case ManeuverKind::HeadingChange:
      c.event_time = first_change(m.autopilot->heading->target);
      break;
    default:
      c.event_time = 0;
  }
  if (c.kind == ManeuverKind::TurnReversal) {
    const auto& t = m.rudder.times();
    const auto& y = m.rudder.values();
    for (size_t i = 1; i < y.size(); ++i)
      if ((y[i] > 0) != (y[i - 1] > 0) && y[i] != 0 && y[i - 1] != 0) {
        c.reversal_time = t[i];
        break;
      }
    if (c.reversal_time == 0)  // a ramp through zero: when it crosses
      for (size_t i = 1; i < y.size(); ++i)
        if (y[i - 1] != 0 && (y[i] == 0 || (y[i] > 0) != (y[i - 1] > 0))) {
          c.reversal_time = y[i] == 0 ? t[i] : t[i - 1] + (t[i] - t[i - 1]) * y[i - 1] / (y[i - 1] - y[i]);
          break;
        }
  }
  if (m.zigzag) {
    c.zigzag_check = std::abs(m.zigzag->check) * 180 / M_PI;
    c.zigzag_vertical = m.zigzag->vertical();
  }
  return c;
}

}  // namespace subsim
