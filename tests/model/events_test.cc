// SPDX-License-Identifier: BSD-3-Clause
// The simulator's event parts alone (model/run_clock.h, zigzag_event.h, power_event.h,
// control_channels.h), on a vehicle and maneuvers built in code: the stops a run makes, the
// zig-zag's crossing function and flip, the power limit's crossing and its location against a
// closed-form root, and a rate-limited rudder's switch time and deflection against the closed
// form of a ramp.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "model/control_channels.h"
#include "model/power_event.h"
#include "model/run_clock.h"
#include "model/terms.h"
#include "model/zigzag_event.h"
#include "test_util.h"

namespace subsim {
namespace detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Vehicle vehicle_with(std::initializer_list<std::pair<const char*, double>> primes) {
  return test::vehicle_in_code(primes);
}

TEST(RunClock, StopsAtTheGridOutputsBreakpointsAndTheEnd) {
  Maneuver m;
  m.duration = 1.0, m.dt = 0.1, m.output_dt = 0.25;
  RunClock c(m, SimSettings{});
  c.breakpoints() = {0.33};
  EXPECT_DOUBLE_EQ(c.next_stop(0.0, kInf), 0.1);
  EXPECT_DOUBLE_EQ(c.next_stop(0.2, kInf), 0.25);  // an output time before the next grid point
  EXPECT_DOUBLE_EQ(c.next_stop(0.3, kInf), 0.33);  // a breakpoint
  EXPECT_NEAR(c.next_stop(0.33, kInf), 0.4, 1e-15);
  EXPECT_DOUBLE_EQ(c.next_stop(0.33, 0.37), 0.37);  // an actuator's switch
  EXPECT_DOUBLE_EQ(c.next_stop(0.95, kInf), 1.0);   // the end
  EXPECT_TRUE(c.is_output_time(0.5));
  EXPECT_FALSE(c.is_output_time(0.4));
  EXPECT_TRUE(c.is_output_time(1.0));
  EXPECT_EQ(c.expected_rows(), 6u);  // 0, 0.25, …, 1 and one spare
  EXPECT_TRUE(c.before_end(0.9));
  EXPECT_FALSE(c.before_end(1.0));
}

// A rudder whose yaw moment is negative turns the vehicle to port for a positive deflection:
// the zig-zag's target direction is then −1, and g reaches 0 when the heading has changed by
// −check; the flip reverses both.
TEST(ZigzagEvent, CrossingFunctionFollowsTheRuddersSenseAndFlips) {
  const Vehicle v = vehicle_with({{"NDR", -0.01}});
  Maneuver m;
  m.initial.psi = 0.3;
  ZigZag z;
  z.angle = 0.35, z.check = 0.2, z.start = 5.0;
  m.zigzag = z;
  ZigzagEvent e(v, m);
  EXPECT_EQ(e.direction(), -1.0);
  EXPECT_TRUE(e.drives(0));
  EXPECT_FALSE(e.drives(1));
  e.start_run();
  EXPECT_FALSE(e.active());
  EXPECT_EQ(e.command(), 0.0);  // before its start
  e.activate_after(4.9);
  EXPECT_FALSE(e.active());
  e.activate_after(5.0);
  EXPECT_TRUE(e.active());
  EXPECT_EQ(e.command(), 0.35);
  EXPECT_DOUBLE_EQ(e.g(0.3), -0.2);
  EXPECT_NEAR(e.g(0.3 - 0.2), 0.0, 1e-15);
  EXPECT_NEAR(e.g(0.3 - 0.2 + 2.0 * kPi), 0.0, 1e-12);  // a whole turn later: the same
  e.flip();
  EXPECT_EQ(e.direction(), 1.0);
  EXPECT_EQ(e.command(), -0.35);
  EXPECT_NEAR(e.g(0.3 + 0.2), 0.0, 1e-15);
}

TEST(ZigzagEvent, VerticalZigzagDrivesBothSternPlanesOnPitch) {
  const Vehicle v = vehicle_with({{"MDSS", 0.004}, {"MDSP", 0.004}});
  Maneuver m;
  m.initial.theta = 0.0;
  ZigZag z;
  z.plane = ZigZagPlane::Vertical;
  z.angle = 0.2, z.check = 0.1;
  m.zigzag = z;
  ZigzagEvent e(v, m);
  EXPECT_EQ(e.direction(), 1.0);
  EXPECT_FALSE(e.drives(0));
  EXPECT_TRUE(e.drives(1));
  EXPECT_TRUE(e.drives(2));
  // A state pitched by 0.1 rad (a rotation about y): on the crossing.
  State<double> x{};
  const auto q = quaternion_from_euler(0.0, 0.1, 0.0);
  for (int i = 0; i < 4; ++i) x[kQ0 + i] = q[i];
  EXPECT_NEAR(e.angle_of(x), 0.1, 1e-15);
  EXPECT_NEAR(e.g_of(x), 0.0, 1e-15);
  x[kQ] = 0.05;  // θ̇ = q cos φ at φ = 0
  EXPECT_NEAR(e.rate(x), 0.05, 1e-15);
}

// P over a step written as the stages write it (through sink()): all four on the branch's side
// and far from 0, nothing is evaluated at the end; the end across, a switch (Once); only a stage
// across, Unresolved. The switch of P(c) = 1 − c/0.3 is located at c = 0.3.
TEST(PowerLimitEvent, CrossingOverAStepAndItsLocation) {
  PowerLimitEvent p;
  p.start(true, [] { return 2.0; });
  EXPECT_TRUE(p.on());
  EXPECT_EQ(p.branch(), 1);
  auto stages = [&](double a, double b, double c, double d) {
    const double s[4] = {a, b, c, d};
    for (int i = 0; i < 4; ++i) *p.sink() = s[i], p.note_stage(i);
  };
  int calls = 0;
  stages(2.0, 1.9, 1.9, 1.8);
  EXPECT_EQ(p.crossing([&] { return ++calls, 1.8; }), PowerLimitEvent::Crossing::None);
  EXPECT_EQ(calls, 0);
  stages(0.5, 0.2, 0.2, 0.1);  // ends within one step's change of 0: P at the end is looked at
  EXPECT_EQ(p.crossing([&] { return ++calls, -0.01; }), PowerLimitEvent::Crossing::Once);
  EXPECT_EQ(calls, 1);
  stages(0.5, -0.1, 0.2, 0.4);
  EXPECT_EQ(p.crossing([&] { return 0.4; }), PowerLimitEvent::Crossing::Unresolved);
  const double root = p.locate(
      10.0, 0.5, [] { return 1.0; }, [](double c) { return 1.0 - c / 0.3; });
  EXPECT_NEAR(root, 0.3, 1e-11);
  EXPECT_GE(root, 0.3);  // the right end of the bracket: the new branch holds there
  p.switch_branch();
  EXPECT_EQ(p.branch(), 0);
  PowerLimitEvent off;
  off.start(false, [] { return 2.0; });
  EXPECT_FALSE(off.on());
}

// A rudder step of 0.2 rad at t = 1 s through an actuator of rate 0.1 rad/s: the table's step is
// a breakpoint; from there the surface ramps, reaching the command at t = 3 s, the channel's next
// stop; δ(2 s) = 0.1 rad.
TEST(ControlChannels, RateLimitedRudderRampsAndStopsTheRunWhereItArrives) {
  Vehicle v = vehicle_with({{"NDR", -0.01}});
  v.actuators.rudder.rate = 0.1;
  Maneuver m;
  m.duration = 10;
  m.initial.rpm = 0.0;
  m.rudder = Schedule({0.0, 1.0, 1.0}, {0.0, 0.0, 0.2});
  ZigzagEvent zz(v, m);
  ControlChannels<double> ch(v, m, 0.0, m.duration, zz);
  std::vector<double> breaks;
  ch.setup(breaks, [](double) { return 0.0; });
  EXPECT_EQ(breaks, std::vector<double>{1.0});
  State<double> x{};
  x[kQ0] = 1.0;
  ch.begin(x);
  EXPECT_EQ(ch.next_stop(0.0), kInf);  // at rest on the table's first piece
  ch.boundary(1.0, x);
  EXPECT_NEAR(ch.next_stop(1.0), 3.0, 1e-12);
  auto dr_at = [&](double t) {
    StepInputs in = step_inputs(v, m, t);
    ch.phases_at(t, in);
    return ch.controls(in, t).dr;
  };
  EXPECT_NEAR(dr_at(2.0), 0.1, 1e-12);
  EXPECT_NEAR(dr_at(4.0), 0.2, 1e-12);
  EXPECT_EQ(ch.next_stop(3.0), kInf);
  EXPECT_FALSE(ch.state_dependent());
}

}  // namespace
}  // namespace detail
}  // namespace subsim
