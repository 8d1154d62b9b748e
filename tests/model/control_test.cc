// SPDX-License-Identifier: BSD-3-Clause
// Actuators and autopilots. The actuator's closed-form response against a fine numerical
// integration of its ODE (every phase: ramp, tracking, lag, and their switches); a rate-limited
// step reaching its angle at exactly the rate through the simulator; a clamped table; Jets
// through a closed-loop run and through a rate-limited zig-zag against central differences;
// CVODES against RK4 through the controller's samples; anti-windup bounding the overshoot of a
// saturated depth change; the turning circle at constant depth.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "io/maneuver_io.h"
#include "io/vehicle_io.h"
#include "model/actuator.h"
#include "model/autopilot.h"
#include "model/jets.h"
#include "model/maneuver.h"
#include "model/simulator.h"
#include "test_util.h"
#include "verification/cvodes.h"

namespace subsim {
namespace {

// δ̇ = sat_R((c − δ)/τ), or the pure rate limit, by RK4 with a step of 1e-5 s (an independent
// path: it knows nothing of the phases).
double integrate_actuator(const ActuatorLimits& lim, double d0, double c0, double s, double t) {
  auto f = [&](double tt, double d) {
    const double c = c0 + s * tt;
    if (lim.lag > 0) {
      const double r = (c - d) / lim.lag;
      return std::max(-lim.rate, std::min(lim.rate, r));
    }
    // Pure rate limit: move at R toward c, or follow c once there (|ċ| ≤ R).
    const double e = c - d;
    if (std::abs(e) < 1e-9) return std::max(-lim.rate, std::min(lim.rate, s));
    return e > 0 ? lim.rate : -lim.rate;
  };
  const double h = 1e-5;
  double d = d0, tt = 0;
  const int n = static_cast<int>(std::round(t / h));
  for (int i = 0; i < n; ++i) {
    if (lim.lag > 0) {
      const double k1 = f(tt, d), k2 = f(tt + h / 2, d + h / 2 * k1), k3 = f(tt + h / 2, d + h / 2 * k2),
                   k4 = f(tt + h, d + h * k3);
      d += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    } else {  // the discontinuous right-hand side: Euler, exact on the ramps, and no overshoot
      const double c = c0 + s * (tt + h);
      const double step = f(tt, d) * h;
      d = (std::abs(c - d) <= lim.rate * h && std::abs(s) <= lim.rate) ? c : d + step;
    }
    tt += h;
  }
  return d;
}

TEST(Actuator, ClosedFormEqualsTheIntegratedOde) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  int cases = 0, multi = 0;
  for (int k = 0; k < 400; ++k) {
    ActuatorLimits lim;
    lim.rate = 0.2 + std::abs(U(rng));
    if (k % 2) lim.lag = 0.05 + 0.5 * std::abs(U(rng));
    const double d0 = U(rng), c0 = U(rng), s = 2.0 * U(rng);
    const ActuatorSegment<double> seg(lim, 0.0, d0, c0, s);
    multi += seg.phases() > 1;
    for (double t : {0.1, 0.7, 1.9, 3.0}) {
      const double want = integrate_actuator(lim, d0, c0, s, t);
      ASSERT_NEAR(seg(t), want, lim.lag > 0 ? 1e-8 : 2e-4 * (1 + std::abs(s)))
          << "case " << k << " rate " << lim.rate << " lag " << lim.lag << " d0 " << d0 << " c0 " << c0 << " s " << s
          << " t " << t;
      ++cases;
    }
  }
  EXPECT_GT(multi, 200);  // most cases switch phase at least once
  std::printf("%d points, %d of 400 segments with a switch\n", cases, multi);
}

TEST(Actuator, ARateLimitedStepReachesItsAngleAtExactlyTheRate) {
  ActuatorLimits lim;
  lim.rate = 5.0 * kDegToRad;
  const ActuatorSegment<double> seg(lim, 2.0, 0.0, 20.0 * kDegToRad, 0.0);
  std::vector<double> sw;
  seg.switch_times(sw);
  ASSERT_EQ(sw.size(), 1u);
  EXPECT_NEAR(sw[0], 2.0 + 4.0, 1e-12);  // 20° at 5°/s
  EXPECT_NEAR(seg(4.0), 10.0 * kDegToRad, 1e-15);
  EXPECT_NEAR(seg(6.5), 20.0 * kDegToRad, 1e-15);
  // The lag alone is the exponential; with both, the ramp meets the exponential with the same slope.
  ActuatorLimits lag;
  lag.lag = 0.5;
  EXPECT_NEAR(ActuatorSegment<double>(lag, 0.0, 0.0, 1.0, 0.0)(0.5), 1 - std::exp(-1.0), 1e-15);
  ActuatorLimits both = lim;
  both.lag = 0.5;
  const ActuatorSegment<double> b(both, 0.0, 0.0, 20.0 * kDegToRad, 0.0);
  std::vector<double> bs;
  b.switch_times(bs);
  ASSERT_EQ(bs.size(), 1u);
  const double t1 = bs[0], h = 1e-6;
  EXPECT_NEAR(t1, (20.0 - 5.0 * 0.5) / 5.0, 1e-12);  // ramps until the error is R·τ
  EXPECT_NEAR((b(t1 + h) - b(t1)) / h, (b(t1) - b(t1 - h)) / h, 1e-5);
}

Vehicle nps() { return load_vehicle(test::vehicle_path("nps_auv2")); }

// A maneuver from text, through a file of its own per test (ctest runs the tests of this file in
// parallel processes: a shared name would race).
Maneuver maneuver_of(const std::string& yaml, const Vehicle& v) {
  const std::string p =
      testing::TempDir() + "/control_test_" + testing::UnitTest::GetInstance()->current_test_info()->name() + ".yaml";
  std::ofstream(p) << yaml;
  return load_maneuver(p, v);
}

TEST(Actuator, TheSimulatorTurnsARateLimitedRudderAtItsRateAndClampsATable) {
  Vehicle v = nps();
  v.actuators.rudder.rate = 5.0 * kDegToRad;
  v.actuators.rudder.max = 15.0 * kDegToRad;
  const Maneuver m = maneuver_of(
      "name: step\nduration: 10\noutput_dt: 0.25\ninitial: {u: 1.5, z: 30, rpm: steady}\n"
      "controls: {rudder: [[0, 0], [2, 0], [2, 40]]}\n",
      v);
  const auto tr = simulate(v, m, SimSettings{});
  for (const auto& row : tr.rows) {
    const double t = row[cT], want = t <= 2 ? 0.0 : std::min(15.0, 5.0 * (t - 2));
    EXPECT_NEAR(row[cDr], want, 1e-9) << "t = " << t;  // 15° (the clamp) reached at t = 5 s
  }
  // Without limits the table's step is the rudder.
  const auto free = simulate(nps(), m, SimSettings{});
  EXPECT_NEAR(free.rows.back()[cDr], 40.0, 1e-12);
}

const char* kDepthChange =
    "name: depth_change_autopilot\nduration: 150\noutput_dt: 0.5\n"
    "initial: {u: 1.5, z: 30, rpm: steady}\n"
    "autopilot:\n  rate: 10\n  anti_windup: %s\n"
    "  depth: {target: [[0, 30], [2, 30], [2, 45]], kp: 3.0, ki: 0.4, kd: 2.0, pitch_limit: 12}\n"
    "  pitch: {kp: 2.0, ki: 0.1, kd: 1.0}\n"
    "  heading: {target: [[0, 0]], kp: 1.5, ki: 0.02, kd: 4.0}\n";

std::string depth_change(const char* aw) {
  char b[1024];
  std::snprintf(b, sizeof b, kDepthChange, aw);
  return b;
}

TEST(Autopilot, AntiWindupBoundsTheOvershootOfASaturatedDepthChange) {
  const Vehicle v = nps();
  double over[3];
  const char* kinds[3] = {"none", "clamp", "back_calculation"};
  for (int k = 0; k < 3; ++k) {
    const auto tr = simulate(v, maneuver_of(depth_change(kinds[k]), v), SimSettings{});
    double zmax = 0, thmin = 0;
    for (const auto& r : tr.rows) zmax = std::max(zmax, r[cZ]), thmin = std::min(thmin, r[cTheta]);
    over[k] = zmax - 45.0;
    std::printf("anti-windup %-16s overshoot %.3f m, pitch down to %.2f deg\n", kinds[k], over[k], thmin);
    EXPECT_GE(thmin, -12.0 - 1.5) << kinds[k];  // the pitch command saturates at 12°
  }
  EXPECT_LT(over[1], 0.5 * over[0]);
  EXPECT_LT(over[2], 0.5 * over[0]);
}

TEST(Autopilot, JetsThroughTheLoopEqualCentralDifferences) {
  Vehicle v = nps();
  v.actuators.stern.rate = 10.0 * kDegToRad;
  v.actuators.rudder.rate = 8.0 * kDegToRad;
  v.actuators.stern.lag = 0.3;
  const Maneuver m = maneuver_of(depth_change("back_calculation"), v);
  SimSettings s;
  s.duration = 30;
  using J = ceres::Jet<double, 2>;
  const int a = *term_id("MQU"), b = *term_id("ZWU");
  std::vector<J> c = coefficients_as<J>(v);
  c[a].v[0] = 1.0, c[b].v[1] = 1.0;
  const auto tj = simulate<J>(v, m, s, c);
  for (int which = 0; which < 2; ++which) {
    const int id = which ? b : a;
    const double h = 1e-6 * std::abs(v.dimensional[id]);
    std::vector<double> cp = v.dimensional, cm = v.dimensional;
    cp[id] += h, cm[id] -= h;
    const auto tp = simulate<double>(v, m, s, cp), tm = simulate<double>(v, m, s, cm);
    double worst = 0, scale = 0;
    for (size_t i = 0; i < tj.rows.size(); ++i)
      for (Column col : {cZ, cTheta, cQ, cW, cDss}) {
        const double fd = (tp.rows[i][col] - tm.rows[i][col]) / (2 * h);
        worst = std::max(worst, std::abs(tj.rows[i][col].v[which] - fd));
        scale = std::max(scale, std::abs(fd));
      }
    std::printf("closed loop d/d%s: largest |Jet - central difference| %.3g of %.3g\n", which ? "ZWU" : "MQU", worst,
                scale);
    EXPECT_LT(worst, 1e-5 * scale);
  }
}

// d(channel)/d(coefficient) by a one-component Jet against central differences over every row
// and the given columns: the largest difference, the largest derivative, and the + run.
struct JetCheck {
  double worst = 0, scale = 0;
  Trajectory<double> plus;
};
JetCheck jet_against_central(const Vehicle& v, const Maneuver& m, const SimSettings& s, const char* name,
                             std::initializer_list<Column> cols) {
  using J = ceres::Jet<double, 1>;
  const int id = *term_id(name);
  std::vector<J> c = coefficients_as<J>(v);
  c[id].v[0] = 1.0;
  const auto tj = simulate<J>(v, m, s, c);
  const double h = 1e-6 * std::abs(v.dimensional[id]);
  std::vector<double> cp = v.dimensional, cm = v.dimensional;
  cp[id] += h, cm[id] -= h;
  JetCheck r;
  r.plus = simulate<double>(v, m, s, cp);
  const auto tm = simulate<double>(v, m, s, cm);
  for (size_t i = 0; i < tj.rows.size(); ++i)
    for (Column col : cols) {
      const double fd = (r.plus.rows[i][col] - tm.rows[i][col]) / (2 * h);
      r.worst = std::max(r.worst, std::abs(tj.rows[i][col].v[0] - fd));
      r.scale = std::max(r.scale, std::abs(fd));
    }
  return r;
}

TEST(Actuator, JetsThroughARateLimitedZigzagEqualCentralDifferences) {
  Vehicle v = nps();
  v.actuators.rudder.rate = 6.0 * kDegToRad;
  const Maneuver m = load_maneuver(test::maneuver_path("zigzag20"), v);
  SimSettings s;
  s.duration = 60;
  const JetCheck r = jet_against_central(v, m, s, "NRU", {cPsi, cR, cV, cDr});
  ASSERT_FALSE(r.plus.event_times.empty());
  std::printf("rate-limited zig-zag d/dNRU: largest |Jet - central difference| %.3g of %.3g (%zu flips)\n", r.worst,
              r.scale, r.plus.event_times.size());
  EXPECT_LT(r.worst, 1e-4 * r.scale);
}

TEST(Autopilot, CvodesAgreesWithRk4ThroughTheControllerSamples) {
  Vehicle v = nps();
  v.actuators.stern.rate = 10.0 * kDegToRad;
  v.actuators.rudder.rate = 8.0 * kDegToRad;
  v.actuators.stern.lag = 0.3;
  const Maneuver m = maneuver_of(depth_change("clamp"), v);
  CvodesSettings cs;
  cs.rtol = 1e-11, cs.atol = 1e-13;
  SimSettings s;
  s.duration = 30;
  const auto cv = simulate_cvodes(v, m, s, cs);
  double err[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    s.dt = k ? 0.01 : 0.05;
    const auto rk = simulate(v, m, s);
    ASSERT_EQ(rk.rows.size(), cv.rows.size());
    for (size_t i = 0; i < rk.rows.size(); ++i)
      for (Column col : {cZ, cTheta, cDss, cU, cPsi}) {
        err[k] = std::max(err[k], std::abs(rk.rows[i][col] - cv.rows[i][col]));
      }
  }
  // RK4 converges to CVODES through the samples and the actuators' switches (at dt 0.01 to
  // CVODES's own tolerance).
  std::printf("closed loop: largest |RK4 - CVODES| %.3g at dt 0.05, %.3g at dt 0.01\n", err[0], err[1]);
  EXPECT_LT(err[1], 5e-8);
  EXPECT_LT(err[0], 1e-6);
}

TEST(Autopilot, TheTurningCircleHoldsItsDepth) {
  for (const char* name : {"nps_auv2", "remus100", "uuv_representative", "nps_auv2_actuated", "remus100_actuated"}) {
    const Vehicle v = load_vehicle(test::vehicle_path(name));
    const Maneuver m = load_maneuver(test::maneuver_path("turning_circle_constant_depth"), v);
    const auto tr = simulate(v, m, SimSettings{});
    double dz = 0;
    for (const auto& r : tr.rows) dz = std::max(dz, std::abs(r[cZ] - tr.rows.front()[cZ]));
    std::printf("%s: turning circle at constant depth, largest depth excursion %.3f (%.4f L)\n", name, dz,
                dz / v.length);
    EXPECT_LT(dz, 0.2 * v.length) << name;
  }
}

TEST(Autopilot, ListingModeIsRefusedAndMissingGainsComeFromTheTuningRule) {
  Vehicle v = nps();
  const Maneuver m = maneuver_of(depth_change("clamp"), v);
  SimSettings listing;
  listing.mode = Mode::Listing;
  EXPECT_THROW(simulate(v, m, listing), InputError);
  // A loop without gains, on a vehicle without autopilot_gains, runs on the tuning rule's: the
  // same trajectory as with those gains written out.
  const Maneuver bare = maneuver_of(
      "name: bare\nduration: 40\ninitial: {u: 1.5, z: 30, rpm: steady}\nautopilot: {heading: {target: [[0, 0], [2, 0], "
      "[2, 30]]}}\n",
      v);
  v.autopilot_gains = AutopilotGains{};
  const auto a = simulate(v, bare, SimSettings{});
  const AutopilotGains rule = tuned_autopilot_gains(v, 1.5);
  ASSERT_TRUE(rule.heading.has_value());
  v.autopilot_gains.heading = rule.heading;
  const auto b = simulate(v, bare, SimSettings{});
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (size_t i = 0; i < a.rows.size(); ++i) EXPECT_EQ(a.rows[i][cPsi], b.rows[i][cPsi]);
  EXPECT_NEAR(a.rows.back()[cPsi], 30.0, 1.0);  // and it turns to the new heading
  // A vehicle whose rudder has no yaw moment cannot be steered: a clear error.
  Vehicle inert = nps();
  inert.prime[*term_id("NDR")] = 0, inert.prime[*term_id("YDR")] = 0;
  convert_primes(inert);
  try {
    simulate(inert, bare, SimSettings{});
    FAIL() << "an autopilot steered a rudder without a yaw moment";
  } catch (const InputError& e) {
    bool named = false;
    for (const auto& msg : e.messages()) named |= msg.find("NDR = 0") != std::string::npos;
    EXPECT_TRUE(named) << e.messages().front();
  }
}

// The vertical zig-zag: both stern planes at ±angle, reversed exactly where the pitch has
// changed by ±check from its initial value, alternating sides.
TEST(VerticalZigzag, ThePlanesReverseAtTheCheckPitch) {
  for (const char* name : {"nps_auv2", "suboff", "uuv_representative"}) {
    const Vehicle v = load_vehicle(test::vehicle_path(name));
    const Maneuver m = load_maneuver(test::maneuver_path("vertical_zigzag10"), v);
    const auto tr = simulate(v, m, SimSettings{});
    ASSERT_GE(tr.event_times.size(), 4u) << name;
    double side = 0;
    for (size_t i = 0; i < 4; ++i) {
      SimSettings upto;  // the run stopped at the flip: the state there, to the root's tolerance
      upto.duration = tr.event_times[i];
      const auto part = simulate(v, m, upto);
      const double dtheta = part.rows.back()[cTheta] - m.initial.theta * kRadToDeg;
      EXPECT_NEAR(std::abs(dtheta), 10.0, 1e-7) << name << " flip " << i;
      if (i > 0) {
        EXPECT_LT(dtheta * side, 0.0) << name << ": flip " << i << " on the same side";
      }
      side = dtheta;
    }
    // Between flips the planes sit at ±10° together, the rudder at 0.
    for (const auto& r : tr.rows) {
      if (r[cT] <= 2.0 + 1e-9) continue;
      EXPECT_NEAR(std::abs(r[cDss]), 10.0, 1e-12) << name << " t = " << r[cT];
      EXPECT_EQ(r[cDss], r[cDsp]);
      EXPECT_EQ(r[cDr], 0.0);
    }
  }
}

TEST(VerticalZigzag, JetsThroughRateLimitedPlanesEqualCentralDifferences) {
  Vehicle v = nps();
  v.actuators.stern.rate = 5.0 * kDegToRad;
  const Maneuver m = load_maneuver(test::maneuver_path("vertical_zigzag10"), v);
  SimSettings s;
  s.duration = 60;
  const JetCheck r = jet_against_central(v, m, s, "MQU", {cTheta, cQ, cZ, cW, cDss});
  const auto& tp = r.plus;
  ASSERT_GE(tp.event_times.size(), 2u);
  double slew = 0;
  for (size_t i = 1; i < tp.rows.size(); ++i)
    slew = std::max(slew, std::abs(tp.rows[i][cDss] - tp.rows[i - 1][cDss]) / (tp.rows[i][cT] - tp.rows[i - 1][cT]));
  std::printf("rate-limited vertical zig-zag d/dMQU: largest |Jet - central difference| %.3g of %.3g (%zu flips)\n",
              r.worst, r.scale, tp.event_times.size());
  EXPECT_LT(r.worst, 1e-4 * r.scale);
  EXPECT_LE(slew, 5.0 + 1e-9);  // the planes turn at 5°/s at most
  EXPECT_GT(slew, 4.0);
}

TEST(VerticalZigzag, BadEventsAreRefusedNamingTheKey) {
  const Vehicle v = nps();
  auto message_of = [&](const std::string& yaml) {
    try {
      maneuver_of(yaml, v);
    } catch (const InputError& e) {
      std::string all;
      for (const auto& msg : e.messages()) all += msg + "\n";
      return all;
    }
    return std::string("no error");
  };
  const std::string head = "name: vz\nduration: 10\ninitial: {u: 1.5, z: 30, rpm: steady}\n";
  EXPECT_NE(
      message_of(head +
                 "controls: {stern_planes: [[0, 5]]}\nevents: [{type: vertical_zigzag, stern_planes: 10, pitch: 10}]\n")
          .find("drives the stern planes"),
      std::string::npos);
  EXPECT_NE(message_of(head + "events: [{type: vertical_zigzag, stern_planes: 10}]\n").find("pitch"),
            std::string::npos);
  EXPECT_NE(message_of(head + "events: [{type: vertical_zigzag, stern_planes: 0, pitch: 10}]\n").find("stern_planes"),
            std::string::npos);
  EXPECT_NE(message_of(head + "events: [{type: vertical_zigzag, stern_planes: 10, pitch: 95}]\n").find("below 90"),
            std::string::npos);
  EXPECT_NE(message_of(head + "events: [{type: vertical_zigzag, stern_planes: 10, pitch: 10}]\n"
                              "autopilot: {depth: {target: [[0, 30]]}}\n")
                .find("vertical_zigzag"),
            std::string::npos);
  // A heading autopilot may hold the course through a vertical zig-zag.
  EXPECT_EQ(message_of(head + "events: [{type: vertical_zigzag, stern_planes: 10, pitch: 10}]\n"
                              "autopilot: {heading: {target: [[0, 0]]}}\n"),
            "no error");
}

// PythonVehicleSimulator's remus100 depthHeadingAutopilot, its depth part with its gains: a
// first-order filter on the depth command (ω = 0.02 rad/s, T = 50 s), an outer PI (Kp_z = 0.1
// rad/m, T_z = 100 s) giving θ_d, an inner PID on θ (Kp 5, Kd 2, Ki 0.3) with heave-velocity
// feedback K_w = 5, sampled at 50 Hz, no anti-windup; planes at most 15° through a 0.1 s lag. On
// this project's REMUS (Prestero's model, not PVS's) the loop follows its filtered command: the
// depth reaches 90 % of the 20 m change within 10 s of the command itself, overshoots by less
// than 0.5 % and keeps the planes off their limits once the command is smooth.
TEST(Autopilot, RemusDepthChangeOnPythonVehicleSimulatorsGains) {
  Vehicle v = load_vehicle(test::vehicle_path("remus100"));
  v.actuators.stern.max = 15.0 * kDegToRad, v.actuators.stern.lag = 0.1;
  const Maneuver m = maneuver_of(
      "name: pvs_depth\nduration: 400\ndt: 0.02\noutput_dt: 1\ninitial: {u: 1.54, z: 10, rpm: steady}\n"
      "autopilot:\n  rate: 50\n  anti_windup: none\n"
      "  depth: {target: [[0, 10], [1, 10], [1, 30]], kp: 5.729578, ki: 0.05729578, kd: 0, prefilter: 50, pitch_limit: "
      "45}\n"
      "  pitch: {kp: 5.0, ki: 0.3, kd: 2.0, kw: 5.0}\n  heading: {target: [[0, 0]]}\n",
      v);
  const auto tr = simulate(v, m, SimSettings{});
  // The filtered command, as the controller forms it at its samples.
  double zf = 10, t90_cmd = -1;
  const double a = std::exp(-0.02 / 50);
  for (long k = 0; k * 0.02 <= 400; ++k) {
    zf = a * zf + (1 - a) * (k * 0.02 >= 1 ? 30.0 : 10.0);
    if (t90_cmd < 0 && zf >= 28) t90_cmd = k * 0.02;
  }
  double t90 = -1, zmax = 0, thmax = 0, late_planes = 0;
  for (const auto& r : tr.rows) {
    if (t90 < 0 && r[cZ] >= 28) t90 = r[cT];
    zmax = std::max(zmax, r[cZ]), thmax = std::max(thmax, std::abs(r[cTheta]));
    if (r[cT] > 20) late_planes = std::max(late_planes, std::abs(r[cDss]));
  }
  std::printf(
      "REMUS on PVS depth gains: 90 %% at %.1f s (the filtered command at %.1f s), overshoot %.3f m, "
      "largest pitch %.2f deg, planes after 20 s within %.2f deg, end z %.3f m\n",
      t90, t90_cmd, zmax - 30, thmax, late_planes, tr.rows.back()[cZ]);
  ASSERT_GT(t90, 0);
  EXPECT_NEAR(t90, t90_cmd, 10.0);
  EXPECT_LT(zmax - 30, 0.1);
  EXPECT_LT(late_planes, 14.0);
  EXPECT_NEAR(tr.rows.back()[cZ], 30.0, 0.1);
}

// The roll loop on differential stern planes: the representative UUV rolls to a steady angle
// under its propeller's torque; given planes with a differential roll moment (K'_δss = −K'_δsp),
// the loop on the tuning rule's gains holds it level, the planes moving apart about a zero mean.
// A vehicle whose planes have no differential moment is refused naming the coefficients.
TEST(Autopilot, TheRollLoopHoldsTheVehicleLevelOnDifferentialPlanes) {
  Vehicle v = load_vehicle(test::vehicle_path("uuv_representative"));
  v.prime[*term_id("KDSS")] = 2e-4, v.prime[*term_id("KDSP")] = -2e-4;
  convert_primes(v);
  const std::string yaml =
      "name: roll\nduration: 500\noutput_dt: 1\ninitial: {u_lengths_per_s: 0.3, z: 100, rpm: steady}\n"
      "autopilot: {rate: 10, roll: {target: [[0, 0]]}%s}\n";
  char open_loop[512];
  std::snprintf(open_loop, sizeof open_loop, yaml.c_str(), ", heading: {target: [[0, 0]]}");
  const Maneuver free_roll = maneuver_of(open_loop, v);
  Maneuver no_roll = free_roll;
  no_roll.autopilot->roll.reset();
  const auto a = simulate(v, no_roll, SimSettings{}), b = simulate(v, free_roll, SimSettings{});
  const double phi_open = a.rows.back()[cPhi], phi_closed = b.rows.back()[cPhi];
  const auto& e = b.rows.back();
  std::printf("roll loop: steady roll %.4f deg open, %.2e deg held; planes %+.3f / %+.3f deg\n", phi_open, phi_closed,
              e[cDss], e[cDsp]);
  ASSERT_GT(std::abs(phi_open), 0.05);
  EXPECT_LT(std::abs(phi_closed), 1e-3);  // the integral settles with a ~50 s time constant
  EXPECT_NEAR(e[cDss], -e[cDsp], 1e-9);   // no pitch loop: the planes' mean is zero
  EXPECT_GT(std::abs(e[cDss]), 1e-3);     // and they hold the torque
  EXPECT_TRUE(tuned_autopilot_gains(v, 0.3 * v.length).roll.has_value());
  const Vehicle plain = load_vehicle(test::vehicle_path("uuv_representative"));
  try {
    simulate(plain, maneuver_of(open_loop, plain), SimSettings{});
    FAIL() << "a roll loop without a differential plane moment was accepted";
  } catch (const InputError& err) {
    bool named = false;
    for (const auto& msg : err.messages()) named |= msg.find("KDSS − KDSP = 0") != std::string::npos;
    EXPECT_TRUE(named) << err.messages().front();
  }
}

}  // namespace
}  // namespace subsim
