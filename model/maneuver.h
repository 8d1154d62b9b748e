// SPDX-License-Identifier: BSD-3-Clause
// A maneuver: initial state, control schedules, buoyancy steps, events, run settings
// (docs/files.md). Angles in the file are degrees; here they are radians.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "model/errors.h"
#include "model/schedule.h"
#include "model/vehicle.h"

namespace subsim {

enum class MotorCommand { Torque = 1, Power = 2, Rpm = 3, Speed = 4 };  // PROPOPT 1..4

struct InitialState {
  double u = 0, v = 0, w = 0;          // speed units
  double p = 0, q = 0, r = 0;          // rad/s
  double x = 0, y = 0, z = 0;          // earth, z down
  double phi = 0, theta = 0, psi = 0;  // rad
  std::optional<double> rpm;           // nullopt: steady rpm at the initial speed
};

// A step change of buoyancy (spec §10): B += delta at time t, acting at `at` (body coordinates).
struct BuoyancyStep {
  double t = 0;
  double delta = 0;  // force units
  std::array<double, 3> at{};
};

// Automatic zig-zag (spec §9.4): rudder ±`angle` flipped when the heading change reaches
// ±`check` from the initial heading; starts at `start` with +angle. The vertical zig-zag
// (vertical overshoot) is its analogue in the vertical plane: both stern planes at ±`angle`,
// flipped when the pitch change from the initial pitch reaches ±`check`.
enum class ZigZagPlane { Horizontal, Vertical };
struct ZigZag {
  ZigZagPlane plane = ZigZagPlane::Horizontal;
  double angle = 0;  // rad, signed: the first deflection of the rudder (or the stern planes)
  double check = 0;  // rad, > 0: the heading (or pitch) change at which the surface reverses
  double start = 0;  // s
  bool vertical() const { return plane == ZigZagPlane::Vertical; }
};

// A sampled PID autopilot (docs/maneuvers.md): loops on heading (rudder), depth (a pitch
// command for the pitch loop), pitch (stern planes) and speed (rpm), each a PID with the
// derivative on the measurement, its output saturated at the actuator's limit and an anti-windup,
// sampled at `rate` and held between samples.
enum class AntiWindup { None, Clamp, BackCalculation };
struct AutopilotLoop {
  Schedule target;                // rad (heading, pitch), length units (depth), speed units (speed)
  std::optional<PidGains> gains;  // nullopt: the vehicle's autopilot_gains
  double limit = 0;               // output saturation (0: the default, docs/maneuvers.md)
  double prefilter = 0;           // depth loop: time constant of a first-order filter on the target, s (0: none)
  double kw = 0;                  // pitch loop: heave-velocity feedback, rad of plane per speed unit of w
};
struct Autopilot {
  double rate = 10;  // Hz
  AntiWindup anti_windup = AntiWindup::Clamp;
  std::optional<AutopilotLoop> heading, depth, pitch, speed;
  std::optional<AutopilotLoop> roll;  // differential stern planes: δss = δs + δd, δsp = δs − δd
  double sample_dt() const { return 1.0 / rate; }
};

enum class ModelKind { Revised, Augmented };
enum class Mode { Consistent, Listing };

struct Maneuver {
  std::string name, file, description;
  double duration = 0, dt = 0.05, output_dt = 0.5;
  InitialState initial;
  std::vector<std::string> initial_keys;  // the keys the file gave under `initial:`
  // A constant water current in earth axes (north, east, down), in speed units. The state's
  // u v w are velocities through the water, which the hydrodynamics use; x y z are over ground.
  std::array<double, 3> current{};
  Schedule rudder, stern_starboard, stern_port, bow;  // rad
  MotorCommand motor = MotorCommand::Rpm;
  Schedule command;        // torque, power, rpm or speed, per `motor`; empty: hold the initial rpm
  bool rpm_ratio = false;  // rpm command given as a multiple of the initial rpm
  std::vector<BuoyancyStep> buoyancy_steps;
  std::optional<ZigZag> zigzag;
  std::optional<Autopilot> autopilot;
  // Channels whose table is a logged deflection (a fit's inputs): the surface's actual angle, so
  // the vehicle's actuator is not applied to it again. 0 rudder, 1 and 2 the stern planes, 3 the
  // bow planes, 4 the rpm.
  std::array<bool, 5> logged{};
  std::optional<ModelKind> model;  // a default for `simulate --model`
  // Flags set by the maneuver (its `options:`), applied over the vehicle's.
  ModelOptionsOverlay options;
  // All times at which an input is discontinuous in value or slope (the integrators stop there).
  std::vector<double> breakpoints() const;
};

// Vehicle options with the maneuver's `options:` applied over them.
ModelOptions effective_options(const Vehicle& v, const Maneuver& m);

}  // namespace subsim
