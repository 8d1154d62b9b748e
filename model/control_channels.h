// SPDX-License-Identifier: BSD-3-Clause
// The controls of a run: per channel (0 rudder, 1 and 2 the starboard and port stern planes,
// 3 the bow planes, 4 the rpm command) the maneuver's table, the zig-zag's command, or an
// actuator's response to either or to the autopilot's samples. The actuators and the autopilot
// are event parts: each sample, each new piece of a table and each switch of an actuator's
// segment is a stop of the integrator (next_stop), where boundary() replans.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "model/actuator.h"
#include "model/autopilot.h"
#include "model/dynamics.h"
#include "model/maneuver.h"
#include "model/schedule.h"
#include "model/step_inputs.h"
#include "model/vehicle.h"
#include "model/zigzag_event.h"

namespace subsim {
namespace detail {

template <typename T>
class ControlChannels {
 public:
  // rpm0: the initial rpm; zz: the run's zig-zag, which the channels read and replan for.
  ControlChannels(const Vehicle& v, const Maneuver& m, double rpm0, double duration, const ZigzagEvent& zz)
      : v_(v), m_(m), rpm0_(rpm0), duration_(duration), zz_(zz) {}
  ControlChannels(const ControlChannels&) = delete;
  ControlChannels& operator=(const ControlChannels&) = delete;

  // The channels that an actuator or the autopilot drives (consistent mode); their tables'
  // times join the breakpoints, which are left sorted and unique. rpm_of_speed: the autopilot's
  // steady rpm at a speed.
  void setup(std::vector<double>& breaks, std::function<double(double)> rpm_of_speed) {
    const Actuators& a = v_.actuators;
    if (m_.autopilot) ap_.emplace(v_, m_, std::move(rpm_of_speed));
    const bool rpm = m_.motor == MotorCommand::Rpm;
    const ActuatorLimits* lim[5] = {&a.rudder, &a.stern, &a.stern, &a.bow, &a.shaft};
    const bool by_ap[5] = {ap_ && ap_->drives_rudder(), ap_ && ap_->drives_stern(), ap_ && ap_->drives_stern(), false,
                           ap_ && ap_->drives_rpm()};
    const Schedule* tables[5] = {&m_.rudder, &m_.stern_starboard, &m_.stern_port, &m_.bow, &m_.command};
    for (size_t k = 0; k < 5; ++k) {
      Channel& c = ch_[k];
      c.lim = *lim[k];
      c.on = (k < 4 || rpm) && ((c.lim.limited() && !m_.logged[k]) || by_ap[k]);
      if (!c.on || by_ap[k] || zz_.drives(k)) continue;
      c.from_table = true;
      if (k == 4) {
        c.table = m_.command.empty() ? Schedule(rpm0_) : m_.command;
        if (m_.rpm_ratio) c.table.scale(rpm0_);
      } else {
        c.table = tables[k]->empty() ? Schedule(0.0) : *tables[k];
      }
      if (std::isfinite(c.lim.max)) c.table = c.table.clamped(c.lim.max);
      for (double t : c.table.times())
        if (t > 0 && t < duration_) breaks.push_back(t);
    }
    std::sort(breaks.begin(), breaks.end());
    breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  }

  // The actuators' phases in force over a step from t.
  void phases_at(double t, StepInputs& s) const {
    for (size_t k = 0; k < ch_.size(); ++k)
      if (ch_[k].on) s.actuator_phase[k] = ch_[k].seg.phase_at(t);
  }

  // The controls at time t of a step whose pieces and phases are in.
  ControlInputs<T> controls(const StepInputs& in, const T& t) const {
    ControlInputs<T> c;
    const auto& ph = in.actuator_phase;
    const T zz(zz_.command());
    c.dr = ch_[0].on ? ch_[0].seg.at(ph[0], t) : zz_.drives(0) ? zz : m_.rudder.eval(in.dr, t);
    c.dss = ch_[1].on ? ch_[1].seg.at(ph[1], t) : zz_.drives(1) ? zz : m_.stern_starboard.eval(in.dss, t);
    c.dsp = ch_[2].on ? ch_[2].seg.at(ph[2], t) : zz_.drives(2) ? zz : m_.stern_port.eval(in.dsp, t);
    c.db = ch_[3].on ? ch_[3].seg.at(ph[3], t) : m_.bow.eval(in.db, t);
    if (ch_[4].on) {
      c.command = ch_[4].seg.at(ph[4], t);
    } else {
      c.command = m_.command.empty() ? T(rpm0_) : m_.command.eval(in.cmd, t);
      if (m_.rpm_ratio) c.command = c.command * rpm0_;
    }
    return c;
  }

  // At the start: every actuated channel at rest at its initial deflection, then the first
  // boundary (the autopilot's first sample, the tables' first pieces).
  void begin(const State<T>& x) {
    for (size_t k = 0; k < ch_.size(); ++k) {
      Channel& c = ch_[k];
      if (!c.on) continue;
      const double d = c.from_table ? c.table(0.0) : (k == 4 ? rpm0_ : 0.0);
      c.seg = ActuatorSegment<T>(c.lim, T(0.0), T(d), T(d), 0.0);
      c.switches.clear();
      c.piece = -2;
    }
    next_sample_ = 0;
    zz_planned_ = false;
    if (ap_) ap_->reset();
    boundary(0.0, x);
  }
  // At a stop: a sample of the autopilot, a new piece of a table, the zig-zag's start.
  void boundary(double t, const State<T>& x) {
    if (ap_ && t < duration_ && std::abs(t - next_sample_ * ap_->sample_dt()) <= 1e-9 * std::max(1.0, t)) {
      const auto o = ap_->sample(t, x);
      ++next_sample_;
      if (o.rudder) replan(0, T(t), *o.rudder, 0.0);
      if (o.stern || o.differential) {  // both planes: the mean from the pitch loop, ± the roll loop's
        const T s = o.stern.value_or(T(0.0)), d = o.differential.value_or(T(0.0));
        replan(1, T(t), T(s + d), 0.0), replan(2, T(t), T(s - d), 0.0);
      }
      if (o.rpm) replan(4, T(t), *o.rpm, 0.0);
    }
    for (size_t k = 0; k < ch_.size(); ++k) {
      Channel& c = ch_[k];
      if (!c.on || !c.from_table) continue;
      const int p = c.table.piece(t);
      if (p != c.piece) {
        replan(k, T(t), c.table.eval(p, T(t)), c.table.slope(p));
        c.piece = p;
      }
    }
    if (zz_actuated() && zz_.active() && !zz_planned_) {
      zz_replan(T(t));
      zz_planned_ = true;
    }
  }
  // The next stop after t that the actuators and the autopilot need (∞ if none).
  double next_stop(double t) const {
    const double eps = 1e-9 * std::max(1.0, t);
    double nxt = std::numeric_limits<double>::infinity();
    if (ap_) nxt = std::min(nxt, next_sample_ * ap_->sample_dt());
    for (const auto& c : ch_)
      for (double s : c.switches)
        if (s > t + eps) nxt = std::min(nxt, s);
    return nxt > t + eps ? nxt : std::numeric_limits<double>::infinity();
  }
  // The controls depend on the state (an autopilot, or an actuator after a zig-zag flip).
  bool state_dependent() const { return ap_.has_value() || zz_actuated(); }

  // The zig-zag's surfaces have an actuator: after a flip they turn from where they are.
  bool zz_actuated() const { return zz_.on() && (zz_.vertical() ? ch_[1].on : ch_[0].on); }
  void zz_replan(const T& t) {
    for (size_t k = 0; k < 3; ++k)
      if (zz_.drives(k) && ch_[k].on) replan(k, t, T(zz_.angle()), 0.0);
  }

 private:
  // A new command for channel k from time t0 (its deflection there is where it starts).
  void replan(size_t k, const T& t0, const T& c0, double slope) {
    Channel& c = ch_[k];
    T cmd = c0;
    if (std::isfinite(c.lim.max)) {
      const double v = value_of(cmd);
      if (v > c.lim.max) cmd = T(c.lim.max);
      if (v < -c.lim.max) cmd = T(-c.lim.max);
    }
    const T d0 = c.seg.left(t0);
    c.seg = ActuatorSegment<T>(c.lim, t0, d0, cmd, slope);
    c.switches.clear();
    c.seg.switch_times(c.switches);
  }

  struct Channel {
    bool on = false, from_table = false;
    ActuatorLimits lim;
    Schedule table;  // the command, clamped at the maximum, when a table drives the channel
    int piece = -2;
    ActuatorSegment<T> seg;
    std::vector<double> switches;
  };
  const Vehicle& v_;
  const Maneuver& m_;
  double rpm0_, duration_;
  const ZigzagEvent& zz_;
  std::array<Channel, 5> ch_;
  std::optional<AutopilotController<T>> ap_;
  long next_sample_ = 0;
  bool zz_planned_ = false;
};

}  // namespace detail
}  // namespace subsim
