// SPDX-License-Identifier: BSD-3-Clause
// Maneuver metrics: the numbers engineers read off a trajectory (docs/sensitivity.md defines
// each). Templated on the scalar so that `sensitivity --method local` differentiates them
// exactly with ceres::Jet: crossing times, extremes and the execute point are interpolated between
// output rows, by cubic Hermite on the rows' values and time derivatives where the trajectory
// carries them (the consistent mode), else linearly (a parabola for an extreme), so a metric
// moves smoothly with the coefficients and does not depend on output_dt to first order.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "model/math.h"
#include "model/simulator.h"
#include "sensitivity/metric_series.h"

namespace subsim {

// What a maneuver is, for the default metrics. Inferred from the maneuver's inputs
// (maneuver_kind) or named with `--kind`.
enum class ManeuverKind {
  Turn,
  TurnReversal,
  ZigZag,
  VerticalZigZag,
  DepthChange,
  Crashback,
  Rise,
  Sink,
  HeadingChange,
  Generic
};
const char* kind_name(ManeuverKind k);
std::optional<ManeuverKind> kind_of_name(const std::string& s);
ManeuverKind maneuver_kind(const Maneuver& m);

enum class Metric : int {
  Advance,
  Transfer,
  TacticalDiameter,
  TurningDiameter,
  TurnRate,
  SpeedLoss,  // turning circle
  ReversalTime,
  SpeedLossMax,  // turn reversal
  Overshoot1,
  Overshoot2,
  Period,
  FirstExecuteTime,  // zig-zag
  PitchOvershoot1,
  PitchOvershoot2,
  DepthOvershoot1,  // vertical zig-zag
  DepthChangeMax,
  DepthOvershoot,
  SettlingTime,
  PitchMax,  // depth change
  RollMax,
  DepthTime90,
  HeadingOvershoot,
  HeadingTime90,  // closed loop
  StoppingTime,
  StoppingDistance,
  HeadingChange,
  OffTrack,  // crashback
  AlphaMax,
  TimeToDepthChange,  // rise and sink
  PositionError,
  AttitudeError,
  VelocityError,  // against nominal
  count
};
constexpr int kMetricCount = static_cast<int>(Metric::count);

struct MetricInfo {
  Metric id;
  const char* name;
  const char* unit;  // "L" lengths of the vehicle's unit, "deg", "s", "deg/s", "1"
  const char* doc;
};
const std::vector<MetricInfo>& metric_table();
// A metric's unit for an axis label: "vehicle lengths" for L, "" for a pure number, else the unit.
inline std::string metric_axis_unit(const MetricInfo& m) {
  const std::string u = m.unit;
  return u == "L" ? "vehicle lengths" : u == "1" ? "" : u;
}
// "turning_diameter (vehicle lengths)", "overshoot1 (deg)", "speed_ratio".
inline std::string metric_axis_label(const MetricInfo& m) {
  const std::string u = metric_axis_unit(m);
  return std::string(m.name) + (u.empty() ? "" : " (" + u + ")");
}
std::optional<Metric> metric_of_name(const std::string& s);
std::vector<Metric> default_metrics(ManeuverKind k);
// The kind's defaults and, for a closed-loop maneuver, what its autopilot is judged by: with a
// depth loop, the depth excursion (depth_change_max), pitch_max and roll_max of a turn, or the
// time to 90 % of a commanded depth change.
std::vector<Metric> default_metrics(ManeuverKind k, const Maneuver& m);
// The error norms need the nominal trajectory; the others are read off one trajectory.
inline bool is_error_norm(Metric m) {
  return m == Metric::PositionError || m == Metric::AttitudeError || m == Metric::VelocityError;
}

// What a metric needs besides the trajectory.
struct MetricContext {
  ManeuverKind kind = ManeuverKind::Generic;
  double length = 1;                            // vehicle length: the distance of `time_to_depth_change`
  double event_time = 0;                        // when the maneuver's input starts (rudder, planes, rpm)
  double reversal_time = 0;                     // turn reversal: when the rudder changes sign
  double zigzag_check = 0;                      // deg, the check heading (or pitch) of a zig-zag
  bool zigzag_vertical = false;                 // the vertical zig-zag: checks on the pitch
  const Trajectory<double>* nominal = nullptr;  // for the error norms
};
MetricContext metric_context(const Vehicle& v, const Maneuver& m);

namespace metric_detail {

// From the execute point to where the heading has changed by 90° (180°): advance, transfer, tactical diameter.
template <typename T>
T track_metric(const Trajectory<T>& tr, Metric m, const MetricContext& ctx) {
  const T nan(std::numeric_limits<double>::quiet_NaN());
  // From the execute point, when the heading has changed by 90° (180° for the diameter).
  // The execute point is the state at the event time itself (interpolated between rows).
  const auto h = heading_change(tr);
  const auto pe = point_at<T>(h.t, ctx.event_time);
  const double sgn = value_of(h.y.back()) < 0 ? -1.0 : 1.0;
  Series<T> hs = h;
  for (auto& y : hs.y) y = T(sgn) * y;
  for (auto& y : hs.d) y = T(sgn) * y;
  const auto c = crossing(hs, m == Metric::TacticalDiameter ? 180.0 : 90.0, ctx.event_time);
  if (!c) return nan;
  const T dx = at_crossing(tr, cX, *c) - at_point(tr, cX, pe);
  const T dy = at_crossing(tr, cY, *c) - at_point(tr, cY, pe);
  const double psi_e = value_of(at_point(tr, cPsi, pe));
  const auto [along, cross] = track(dx, dy, psi_e);
  if (m == Metric::Advance) return along / ctx.length;
  return T(sgn) * cross / ctx.length;
}

// The steady turn's diameter (ITTC), from the track's arc over its heading change.
template <typename T>
T turning_diameter(const Trajectory<T>& tr, Metric, const MetricContext& ctx) {
  using std::sqrt;
  const T nan(std::numeric_limits<double>::quiet_NaN());
  const double t_end = value_of(tr.rows.back()[cT]);
  const auto& first = tr.rows.front();
  // ITTC: the diameter of the horizontal track circle in the steady turn (the last quarter
  // of the run): twice the track's arc length over its heading change. Each chord between
  // rows becomes its arc, chord·(δ/2)/sin(δ/2) with δ the heading change across it, which is
  // exact on a circle whatever the output interval.
  using std::sin;
  const double t0 = value_of(first[cT]) + 0.75 * (t_end - value_of(first[cT]));
  const auto h = heading_change(tr);
  T arc(0.0), turn(0.0);
  for (size_t i = 1; i < tr.rows.size(); ++i) {
    if (h.t[i - 1] < t0) continue;
    const T dx = tr.rows[i][cX] - tr.rows[i - 1][cX], dy = tr.rows[i][cY] - tr.rows[i - 1][cY];
    const T chord = sqrt(dx * dx + dy * dy);
    const T d = (h.y[i] - h.y[i - 1]) * (M_PI / 180);
    arc += std::abs(value_of(d)) > 1e-9 ? T(chord * (0.5 * d) / sin(0.5 * d)) : chord;
    turn += d;
  }
  if (std::abs(value_of(turn)) < 1e-12) return nan;
  return 2.0 * arc / abs_of(turn) / ctx.length;
}

// The steady turn's rate and speed loss; the time to answer a rudder reversal.
template <typename T>
T turn_metric(const Trajectory<T>& tr, Metric m, const MetricContext& ctx) {
  const T nan(std::numeric_limits<double>::quiet_NaN());
  const double t_end = value_of(tr.rows.back()[cT]);
  const auto& first = tr.rows.front();
  switch (m) {
    case Metric::TurnRate: {
      const double t0 = value_of(first[cT]) + 0.75 * (t_end - value_of(first[cT]));
      const auto r = mean_after(series(tr, cR), t0);
      return r ? abs_of(*r) : nan;
    }
    case Metric::SpeedLoss: {
      const double t0 = value_of(first[cT]) + 0.75 * (t_end - value_of(first[cT]));
      const auto u = mean_after(series(tr, cSpeed), t0);
      if (!u || value_of(first[cSpeed]) == 0.0) return nan;
      return 1.0 - *u / first[cSpeed];
    }
    case Metric::SpeedLossMax: {
      const auto u = peak(series(tr, cSpeed), 0.0, t_end, -1.0);
      if (!u || value_of(first[cSpeed]) == 0.0) return nan;
      return 1.0 - *u / first[cSpeed];
    }
    case Metric::ReversalTime: {  // from the rudder reversal until the turn rate changes sign
      const auto c = crossing(series(tr, cR), 0.0, ctx.reversal_time + 1e-9);
      if (!c) return nan;
      return crossing_time(series(tr, cR), *c) - ctx.reversal_time;
    }
    default:
      break;
  }
  return nan;
}

// The zig-zag's overshoots, period and first execute time (heading, or pitch and depth in the vertical plane).
template <typename T>
T zigzag_metric(const Trajectory<T>& tr, Metric m, const MetricContext& ctx) {
  const T nan(std::numeric_limits<double>::quiet_NaN());
  // The checks: where the heading change (the pitch change in a vertical zig-zag) reaches
  // ±(check angle), alternating sides, starting with the side reached first.
  const bool pitch_metric =
      m == Metric::PitchOvershoot1 || m == Metric::PitchOvershoot2 || m == Metric::DepthOvershoot1;
  const bool on_pitch = pitch_metric || ((m == Metric::Period || m == Metric::FirstExecuteTime) && ctx.zigzag_vertical);
  if (pitch_metric != ctx.zigzag_vertical && m != Metric::Period && m != Metric::FirstExecuteTime) return nan;
  const auto h = on_pitch ? pitch_change(tr) : heading_change(tr);
  const double H = ctx.zigzag_check;
  if (H <= 0) return nan;
  std::vector<T> checks;
  double dir = 0, first_dir = 0;
  double t0 = ctx.event_time;
  while (checks.size() < 3) {
    const auto cp = crossing(h, +H, t0), cm = crossing(h, -H, t0);
    std::optional<std::pair<size_t, T>> c;
    if (dir == 0) {
      dir = (cp && (!cm || cp->first <= cm->first)) ? 1.0 : -1.0;
      first_dir = dir;
    } else {
      dir = -dir;
    }
    c = dir > 0 ? cp : cm;
    if (!c) break;
    checks.push_back(crossing_time(h, *c));
    t0 = value_of(checks.back()) + 1e-9;
  }
  if (checks.empty()) return nan;
  if (m == Metric::FirstExecuteTime) return checks[0] - ctx.event_time;
  if (m == Metric::Period) return checks.size() < 3 ? nan : checks[2] - checks[0];
  if (m == Metric::DepthOvershoot1) {
    // From the first check (the first reversal of the planes) the depth goes on changing the
    // way the pitch drove it until it turns: that further change.
    if (checks.size() < 2) return nan;
    const auto pc = point_at<T>(h.t, value_of(checks[0]));
    const T z1 = at_point(tr, cZ, pc);
    Series<T> z = series(tr, cZ);
    // A nose-up pitch (θ > 0) makes the vehicle rise (z falls), so the depth keeps changing
    // with the sign −first_dir.
    const double side = -first_dir;
    const auto p = peak(z, value_of(checks[0]), value_of(checks[1]), side);
    return p ? T(side) * (*p - z1) / ctx.length : nan;
  }
  const size_t k = (m == Metric::Overshoot1 || m == Metric::PitchOvershoot1) ? 0 : 1;
  if (checks.size() < k + 2) return nan;
  const double side = k == 0 ? first_dir : -first_dir;
  const auto p = peak(h, value_of(checks[k]), value_of(checks[k + 1]), side);
  return p ? T(side) * *p - H : nan;
}

// A depth change: its maximum, overshoot, settling time, time to 90 % and to one length.
template <typename T>
T depth_metric(const Trajectory<T>& tr, Metric m, const MetricContext& ctx) {
  const T nan(std::numeric_limits<double>::quiet_NaN());
  const double t_end = value_of(tr.rows.back()[cT]);
  const auto& first = tr.rows.front();
  switch (m) {
    case Metric::DepthChangeMax:
    case Metric::DepthOvershoot:
    case Metric::SettlingTime: {
      Series<T> dz = series(tr, cZ);
      for (auto& y : dz.y) y = y - first[cZ];
      const double sgn = value_of(dz.y.back()) < 0 ? -1.0 : 1.0;
      const auto p = peak(dz, 0.0, t_end, sgn);
      if (!p) return nan;
      const T mx = T(sgn) * *p;
      if (m == Metric::DepthChangeMax) return mx / ctx.length;
      const T end = T(sgn) * dz.y.back();
      if (m == Metric::DepthOvershoot) return (mx - end) / ctx.length;
      // The last time the depth is outside a band of ±5 % of the maximum change around the end.
      const double band = 0.05 * value_of(mx);
      for (size_t i = dz.y.size() - 1; i > 0; --i) {
        const double e = std::abs(value_of(dz.y[i - 1]) - value_of(dz.y.back()));
        if (e > band) {
          Series<T> dev;
          dev.t = {dz.t[i - 1], dz.t[i]};
          dev.y = {abs_of(dz.y[i - 1] - dz.y.back()), abs_of(dz.y[i] - dz.y.back())};
          const auto c = crossing(dev, band, 0.0);
          return c ? crossing_time(dev, *c) - ctx.event_time : T(dz.t[i]) - ctx.event_time;
        }
      }
      return T(0.0);
    }
    case Metric::DepthTime90: {  // from the event until |z − z0| first reaches 90 % of its final value
      Series<T> dz = series(tr, cZ);
      const double sgn = value_of(dz.y.back() - first[cZ]) < 0 ? -1.0 : 1.0;
      for (auto& y : dz.y) y = T(sgn) * (y - first[cZ]);
      for (auto& d : dz.d) d = T(sgn) * d;
      const double level = 0.9 * value_of(dz.y.back());
      if (!(level > 0)) return nan;
      const auto c = crossing(dz, level, ctx.event_time);
      return c ? crossing_time(dz, *c) - ctx.event_time : nan;
    }
    case Metric::TimeToDepthChange: {  // until |z − z0| reaches one vehicle length
      Series<T> dz = series(tr, cZ);
      for (auto& y : dz.y) y = abs_of(T(y - first[cZ]));
      const auto c = crossing(dz, ctx.length, 0.0);
      return c ? crossing_time(dz, *c) : nan;
    }
    default:
      break;
  }
  return nan;
}

// The largest pitch, roll or |α| of the run.
template <typename T>
T angle_peak(const Trajectory<T>& tr, Metric m, const MetricContext&) {
  const T nan(std::numeric_limits<double>::quiet_NaN());
  const double t_end = value_of(tr.rows.back()[cT]);
  switch (m) {
    case Metric::PitchMax: {
      const auto th = series(tr, cTheta);
      const auto hi = peak(th, 0.0, t_end, 1.0), lo = peak(th, 0.0, t_end, -1.0);
      if (!hi || !lo) return nan;
      return std::abs(value_of(*hi)) >= std::abs(value_of(*lo)) ? *hi : *lo;
    }
    case Metric::RollMax: {
      const auto ph = series(tr, cPhi);
      const auto hi = peak(ph, 0.0, t_end, 1.0), lo = peak(ph, 0.0, t_end, -1.0);
      if (!hi || !lo) return nan;
      return std::abs(value_of(*hi)) >= std::abs(value_of(*lo)) ? *hi : *lo;
    }
    case Metric::AlphaMax: {  // |α|: continuous where α itself wraps at ±180° (a tumble)
      Series<T> a = series(tr, cAlpha);
      for (auto& y : a.y) y = abs_of(y);
      const auto hi = peak(a, 0.0, t_end, 1.0);
      return hi ? *hi : nan;
    }
    default:
      break;
  }
  return nan;
}

// A commanded heading change: its overshoot and the time to 90 % of it.
template <typename T>
T heading_step_metric(const Trajectory<T>& tr, Metric m, const MetricContext& ctx) {
  const T nan(std::numeric_limits<double>::quiet_NaN());
  const double t_end = value_of(tr.rows.back()[cT]);
  // a commanded heading change: its overshoot, and 90 % of it
  Series<T> h = heading_change(tr);
  const double sgn = value_of(h.y.back()) < 0 ? -1.0 : 1.0;
  for (auto& y : h.y) y = T(sgn) * y;
  for (auto& d : h.d) d = T(sgn) * d;
  const double final_change = value_of(h.y.back());
  if (!(final_change > 0)) return nan;
  if (m == Metric::HeadingOvershoot) {
    const auto p = peak(h, ctx.event_time, t_end, 1.0);
    return p ? *p - h.y.back() : nan;
  }
  const auto c = crossing(h, 0.9 * final_change, ctx.event_time);
  return c ? crossing_time(h, *c) - ctx.event_time : nan;
}

// A crashback: the time and distance to stop, the heading change and the off-track distance.
template <typename T>
T stopping_metric(const Trajectory<T>& tr, Metric m, const MetricContext& ctx) {
  const T nan(std::numeric_limits<double>::quiet_NaN());
  const auto us = series(tr, cU);
  const auto c = crossing(us, 0.0, ctx.event_time);
  if (!c) return nan;
  const auto pe = point_at<T>(us.t, ctx.event_time);  // the execute point
  if (m == Metric::StoppingTime) return crossing_time(us, *c) - ctx.event_time;
  if (m == Metric::HeadingChange) {
    const auto h = heading_change(tr);
    return interpolate(h, c->first, c->second) - interpolate(h, pe.first, pe.second);
  }
  const T dx = at_crossing(tr, cX, *c) - at_point(tr, cX, pe);
  const T dy = at_crossing(tr, cY, *c) - at_point(tr, cY, pe);
  const auto [along, cross] = track(dx, dy, value_of(at_point(tr, cPsi, pe)));
  if (m == Metric::StoppingDistance) return along / ctx.length;
  return abs_of(cross) / ctx.length;
}

// RMS of position, attitude or velocity against the nominal run.
template <typename T>
T error_metric(const Trajectory<T>& tr, Metric m, const MetricContext& ctx) {
  using std::sqrt;
  const T nan(std::numeric_limits<double>::quiet_NaN());
  // RMS over the output rows against the nominal run
  const auto* nom = ctx.nominal;
  if (!nom || nom->rows.size() != tr.rows.size()) return nan;
  const Column base = m == Metric::PositionError ? cX : m == Metric::AttitudeError ? cPhi : cU;
  T acc(0.0);
  for (size_t i = 0; i < tr.rows.size(); ++i)
    for (int k = 0; k < 3; ++k) {
      T d = tr.rows[i][base + k] - nom->rows[i][base + k];
      if (m == Metric::AttitudeError) {
        while (value_of(d) > 180.0) d -= T(360.0);
        while (value_of(d) < -180.0) d += T(360.0);
      }
      acc += d * d;
    }
  const double unit = m == Metric::AttitudeError ? 1.0 : ctx.length;
  const T ms = acc / double(tr.rows.size());
  return value_of(ms) > 0 ? T(sqrt(ms)) / unit : T(0.0);
}

}  // namespace metric_detail

// One metric of a trajectory; NaN when the trajectory does not define it (a turn that never
// reaches 90°, a crashback that never stops, a zig-zag with too few flips).
template <typename T>
T compute_metric(const Trajectory<T>& tr, Metric m, const MetricContext& ctx) {
  using namespace metric_detail;
  if (tr.rows.size() < 3) return T(std::numeric_limits<double>::quiet_NaN());
  switch (m) {
    case Metric::Advance:
    case Metric::Transfer:
    case Metric::TacticalDiameter:
      return track_metric(tr, m, ctx);
    case Metric::TurningDiameter:
      return turning_diameter(tr, m, ctx);
    case Metric::TurnRate:
    case Metric::SpeedLoss:
    case Metric::SpeedLossMax:
    case Metric::ReversalTime:
      return turn_metric(tr, m, ctx);
    case Metric::Overshoot1:
    case Metric::Overshoot2:
    case Metric::Period:
    case Metric::FirstExecuteTime:
    case Metric::PitchOvershoot1:
    case Metric::PitchOvershoot2:
    case Metric::DepthOvershoot1:
      return zigzag_metric(tr, m, ctx);
    case Metric::DepthChangeMax:
    case Metric::DepthOvershoot:
    case Metric::SettlingTime:
    case Metric::DepthTime90:
    case Metric::TimeToDepthChange:
      return depth_metric(tr, m, ctx);
    case Metric::PitchMax:
    case Metric::RollMax:
    case Metric::AlphaMax:
      return angle_peak(tr, m, ctx);
    case Metric::HeadingOvershoot:
    case Metric::HeadingTime90:
      return heading_step_metric(tr, m, ctx);
    case Metric::StoppingTime:
    case Metric::StoppingDistance:
    case Metric::HeadingChange:
    case Metric::OffTrack:
      return stopping_metric(tr, m, ctx);
    case Metric::PositionError:
    case Metric::AttitudeError:
    case Metric::VelocityError:
      return error_metric(tr, m, ctx);
    case Metric::count:
      break;
  }
  return T(std::numeric_limits<double>::quiet_NaN());
}

}  // namespace subsim
