// SPDX-License-Identifier: BSD-3-Clause
// The sampled autopilot of a maneuver (docs/maneuvers.md): at every sample time t_k = k/rate it
// reads the state and sets the held commands of the loops it has, which then pass through the
// actuators (actuator.h) until the next sample.
//
//   heading  δr = d_r·(kp e + I − kd ψ̇),        e = ψ_ref − ψ wrapped to (−π, π]
//   depth    θ_ref = −(kp e + I − kd ż),        e = z_ref − z, saturated at ±pitch_limit
//   pitch    δs = d_s·(kp e + I − kd θ̇),        e = θ_ref − θ (from the depth loop, or a schedule)
//   speed    rpm = rpm_steady(u_ref) + kp e + I, e = u_ref − u
//
// d_r = sign(N_δr) and d_s = sign(M_δs) (the vehicle's own sign convention: a positive error
// turns and pitches the way it asks). The derivative acts on the measurement (the state's rate,
// not a difference of samples), so a step of the target gives no kick. Each output is saturated
// at its limit; the integral I (in output units) is updated after the output at each sample by
// forward Euler, with the anti-windup: clamping (no integration while saturated in the error's
// direction), back-calculation (dI = Ts (ki e + (u_sat − u)/T_t), T_t = √(T_i T_d), or T_i
// without a derivative) or none. Templated: with ceres::Jet the commands carry the derivatives
// of the state and of the integrators.
#pragma once

#include <cmath>
#include <functional>
#include <optional>
#include <string>

#include "model/dynamics.h"
#include "model/errors.h"
#include "model/maneuver.h"
#include "model/vehicle.h"

namespace subsim {

// The tuning rule (docs/maneuvers.md): heading, pitch and depth gains from the vehicle's linear
// coefficients at forward speed U (the speed loop has no rule: it needs the propeller's map; its
// gains default to kp = rpm/U per speed unit, ki = kp·U/L). Loops whose control derivative is
// zero get none.
AutopilotGains tuned_autopilot_gains(const Vehicle& v, double U);

template <typename T>
class AutopilotController {
 public:
  struct Output {
    std::optional<T> rudder, stern, rpm;
    std::optional<T> differential;  // the roll loop's δd: δss = δs + δd, δsp = δs − δd
  };

  // rpm_of_speed: the steady rpm at a forward speed (the speed loop's feed-forward).
  AutopilotController(const Vehicle& v, const Maneuver& m, std::function<double(double)> rpm_of_speed)
      : ap_(*m.autopilot), current_down_(m.current[2]), rpm_of_speed_(std::move(rpm_of_speed)) {
    ErrorList errs;
    // The maneuver's gains, else the vehicle's, else the tuning rule at the initial speed.
    const AutopilotGains rule = tuned_autopilot_gains(v, m.initial.u);
    auto gains = [&](const std::optional<AutopilotLoop>& l, const std::optional<PidGains>& vehicle_gains,
                     const std::optional<PidGains>& ruled, const char* name) -> PidGains {
      if (l->gains) return *l->gains;
      if (vehicle_gains) return *vehicle_gains;
      if (ruled) return *ruled;
      errs.add(m.file + ": autopilot." + name + ": no gains; give kp, ki, kd here or autopilot_gains." + name +
               " in the vehicle (" + v.file + "); the tuning rule needs a forward speed and a control derivative");
      return PidGains{};
    };
    const double ndr = v.coefficient("NDR") + v.coefficient("NDRE");
    const double mds = v.coefficient("MDSS") + v.coefficient("MDSP");
    if (ap_.heading) {
      g_heading_ = gains(ap_.heading, v.autopilot_gains.heading, rule.heading, "heading");
      if (ndr == 0) errs.add(m.file + ": autopilot.heading: the vehicle's rudder has no yaw moment (NDR = 0)");
      d_rudder_ = ndr >= 0 ? 1.0 : -1.0;
      lim_rudder_ = limit_of(ap_.heading->limit, v.actuators.rudder.max, 30.0 * kDegToRad);
    }
    if (ap_.depth) {
      g_depth_ = gains(ap_.depth, v.autopilot_gains.depth, rule.depth, "depth");
      lim_pitch_ = ap_.depth->limit > 0 ? ap_.depth->limit : 20.0 * kDegToRad;
    }
    if (ap_.pitch) {
      g_pitch_ = gains(ap_.pitch, v.autopilot_gains.pitch, rule.pitch, "pitch");
      if (mds == 0)
        errs.add(m.file + ": autopilot.pitch: the vehicle's stern planes have no pitch moment (MDSS + MDSP = 0)");
      d_stern_ = mds >= 0 ? 1.0 : -1.0;
      lim_stern_ = limit_of(ap_.pitch->limit, v.actuators.stern.max, 30.0 * kDegToRad);
    }
    if (ap_.roll) {
      g_roll_ = gains(ap_.roll, v.autopilot_gains.roll, rule.roll, "roll");
      const double kd = v.coefficient("KDSS") - v.coefficient("KDSP");
      if (kd == 0)
        errs.add(m.file +
                 ": autopilot.roll: the vehicle's stern planes have no differential roll moment (KDSS − KDSP = 0)");
      d_roll_ = kd >= 0 ? 1.0 : -1.0;
      lim_roll_ = limit_of(ap_.roll->limit, v.actuators.stern.max, 10.0 * kDegToRad);
    }
    if (ap_.speed) {
      std::optional<PidGains> speed_rule;
      if (m.initial.u > 0) {
        const double u0 = m.initial.u, rpm0 = rpm_of_speed_(u0);
        speed_rule = PidGains{rpm0 / u0, rpm0 / u0 * u0 / v.length, 0.0};
      }
      g_speed_ = gains(ap_.speed, v.autopilot_gains.speed, speed_rule, "speed");
      lim_rpm_ = limit_of(ap_.speed->limit, v.actuators.shaft.max, std::numeric_limits<double>::infinity());
    }
    errs.throw_if_any();
  }

  double sample_dt() const { return ap_.sample_dt(); }
  bool drives_rudder() const { return ap_.heading.has_value(); }
  bool drives_stern() const { return ap_.pitch.has_value() || ap_.roll.has_value(); }
  bool drives_rpm() const { return ap_.speed.has_value(); }

  void reset() {
    i_heading_ = i_depth_ = i_pitch_ = i_speed_ = i_roll_ = T(0.0);
    depth_filtered_.reset();
  }

  // The commands at sample time t from the state x (and advances the integrators).
  Output sample(double t, const State<T>& x) {
    Output o;
    const double Ts = ap_.sample_dt();
    Eigen::Matrix<T, 3, 3> R;
    rotation_from_quaternion(x[kQ0], x[kQ1], x[kQ2], x[kQ3], R);
    const std::array<T, 3> e = euler_from_rotation(R);
    using std::cos;
    using std::sin;
    using std::tan;
    const T sp = sin(e[0]), cp = cos(e[0]);
    if (ap_.heading) {
      T err = T(ap_.heading->target(t)) - e[2];
      err -= T(2.0 * kPi * std::round(value_of(err) / (2.0 * kPi)));
      const T psidot = (x[kQ] * sp + x[kR] * cp) / cos(e[1]);
      o.rudder = T(d_rudder_) * pid(g_heading_, i_heading_, err, psidot, lim_rudder_, Ts);
    }
    std::optional<T> theta_ref;
    if (ap_.depth) {
      const T zdot = R(2, 0) * x[kU] + R(2, 1) * x[kV] + R(2, 2) * x[kW] + T(current_down_);
      double zt = ap_.depth->target(t);
      if (ap_.depth->prefilter > 0) {  // z_f ← a z_f + (1 − a) z_ref, a = exp(−Ts/T), from z_ref(0)
        const double a = std::exp(-Ts / ap_.depth->prefilter);
        depth_filtered_ = depth_filtered_ ? a * *depth_filtered_ + (1 - a) * zt : zt;
        zt = *depth_filtered_;
      }
      const T err = T(zt) - x[kZe];
      theta_ref = -pid(g_depth_, i_depth_, err, zdot, lim_pitch_, Ts);
    } else if (ap_.pitch) {
      theta_ref = T(ap_.pitch->target(t));
    }
    if (ap_.pitch) {
      const T thetadot = x[kQ] * cp - x[kR] * sp;
      // δs = d_s·(kp e + I − kd θ̇ − kw w): an optional heave-velocity feedback inside the saturation.
      o.stern =
          T(d_stern_) * pid(g_pitch_, i_pitch_, *theta_ref - e[1], thetadot, lim_stern_, Ts, T(ap_.pitch->kw) * x[kW]);
    }
    if (ap_.roll) {
      const T phidot = x[kP] + (x[kQ] * sp + x[kR] * cp) * tan(e[1]);
      o.differential = T(d_roll_) * pid(g_roll_, i_roll_, T(ap_.roll->target(t)) - e[0], phidot, lim_roll_, Ts);
    }
    if (ap_.speed) {
      const double uref = ap_.speed->target(t);
      const double ff = rpm_of_speed_(uref);
      PidGains g = g_speed_;
      g.kd = 0;                                              // a PI loop (u̇ is not measured)
      const double lo = -lim_rpm_ - ff, hi = lim_rpm_ - ff;  // the limit is on the rpm itself
      o.rpm = T(ff) + pid_asym(g, i_speed_, T(uref) - x[kU], T(0.0), lo, hi, Ts);
    }
    return o;
  }

 private:
  static double limit_of(double loop, double actuator, double fallback) {
    double l = std::isfinite(actuator) ? actuator : fallback;
    if (loop > 0) l = std::min(l, loop);
    return l;
  }
  T pid(const PidGains& g, T& integ, const T& e, const T& dmeas, double lim, double Ts, const T& extra = T(0.0)) const {
    return pid_asym(g, integ, e, dmeas, -lim, lim, Ts, extra);
  }
  // u = kp e + I − kd·(measured rate) − extra, saturated at [lo, hi].
  T pid_asym(const PidGains& g, T& integ, const T& e, const T& dmeas, double lo, double hi, double Ts,
             const T& extra = T(0.0)) const {
    const T u = T(g.kp) * e + integ - T(g.kd) * dmeas - extra;
    const double uv = value_of(u);
    const T us = uv > hi ? T(hi) : uv < lo ? T(lo) : u;
    if (g.ki > 0) {
      switch (ap_.anti_windup) {
        case AntiWindup::None:
          integ += T(g.ki * Ts) * e;
          break;
        case AntiWindup::Clamp: {
          // The integrator moves only as far as the output stays within [lo, hi] on the side
          // it is pushed to: none while the output is at or past that limit, part of the step
          // where the step would cross it. Continuous in the state and the coefficients (an
          // on/off integration would make the trajectory jump as a coefficient moves, which a
          // fit through the loop cannot follow).
          const T step = T(g.ki * Ts) * e;
          const double sv = value_of(step);
          if (sv > 0) {
            if (uv >= hi) break;
            integ += sv > hi - uv ? T(T(hi) - u) : step;
          } else if (sv < 0) {
            if (uv <= lo) break;
            integ += sv < lo - uv ? T(T(lo) - u) : step;
          }
          break;
        }
        case AntiWindup::BackCalculation: {
          const double ti = g.kp / g.ki, td = g.kp > 0 ? g.kd / g.kp : 0.0;
          const double tt = td > 0 ? std::sqrt(ti * td) : (ti > 0 ? ti : Ts);
          integ += T(Ts) * (T(g.ki) * e + (us - u) / tt);
          break;
        }
      }
    }
    return us;
  }

  const ::subsim::Autopilot& ap_;
  double current_down_ = 0;
  std::function<double(double)> rpm_of_speed_;
  PidGains g_heading_, g_depth_, g_pitch_, g_speed_, g_roll_;
  double d_rudder_ = 1, d_stern_ = 1, d_roll_ = 1;
  double lim_rudder_ = 0, lim_pitch_ = 0, lim_stern_ = 0, lim_rpm_ = 0, lim_roll_ = 0;
  T i_heading_{0.0}, i_depth_{0.0}, i_pitch_{0.0}, i_speed_{0.0}, i_roll_{0.0};
  std::optional<double> depth_filtered_;  // the depth loop's filtered target
};

}  // namespace subsim
