// SPDX-License-Identifier: BSD-3-Clause
#include "io/maneuver_io.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "io/provenance.h"
#include "io/vehicle_io.h"
#include "model/math.h"

namespace subsim {
namespace {

Schedule read_schedule(MapReader& r, const std::string& key, double scale) {
  auto rows = r.rows(key, 2, 1, false);
  if (rows.empty()) return Schedule();
  std::vector<double> t, y;
  for (auto& row : rows) t.push_back(row[0]), y.push_back(row[1] * scale);
  try {
    return Schedule(t, y);
  } catch (const std::exception& e) {
    r.error(key, std::string("non-monotonic schedule: ") + e.what());
    return Schedule();
  }
}

std::array<double, 3> read_position(MapReader& r, const std::string& key, const Vehicle& v) {
  YAML::Node n = r.node(key);
  if (!n) return v.cg;
  if (n.IsScalar()) {
    if (n.Scalar() == "cg") return v.cg;
    if (n.Scalar() == "cb") return v.cb;
  }
  if (n.IsMap()) {  // {from: cg|cb, offset_lengths: [x, y, z]}: an offset in vehicle lengths
    MapReader m(n, r.file(), key_path(r.path(), key), r.errors());
    const std::string from = m.choice("from", {"cg", "cb"});
    const auto off = m.vector("offset_lengths", 3);
    m.finish();
    std::array<double, 3> a = from == "cb" ? v.cb : v.cg;
    for (size_t i = 0; i < 3; ++i) a[i] += off[i] * v.length;
    return a;
  }
  if (n.IsSequence() && n.size() == 3) {
    std::array<double, 3> a{};
    for (size_t i = 0; i < 3; ++i) a[i] = read_finite(n[i], r.where(key), r.errors()).value_or(0);
    return a;
  }
  r.error(key, "expected cg, cb, a list [x, y, z] or {from: cg|cb, offset_lengths: [x, y, z]}");
  return v.cg;
}

// autopilot: {rate, anti_windup, heading: {target, kp, ki, kd, limit}, depth: {target, kp, ki, kd,
// pitch_limit}, pitch: {target?, kp, ki, kd, limit}, speed: {target, kp, ki, kd, limit}}.
void read_autopilot(MapReader& top, Maneuver& m, const Vehicle& vehicle) {
  auto a = top.map("autopilot");
  if (!a) return;
  Autopilot ap;
  ap.rate = a->positive("rate", 10.0);
  if (ap.rate > 1000)
    a->error("rate", "expected at most 1000 Hz (a sample per millisecond), got " + std::to_string(ap.rate));
  const std::string aw = a->choice("anti_windup", {"clamp", "back_calculation", "none"}, "clamp");
  ap.anti_windup = aw == "none"               ? AntiWindup::None
                   : aw == "back_calculation" ? AntiWindup::BackCalculation
                                              : AntiWindup::Clamp;
  // One loop: target schedule (scaled), gains (scaled), output limit (scaled).
  auto loop = [&](const char* key, double target_unit, double gain_unit, const char* limit_key, double limit_unit,
                  bool target_required) -> std::optional<AutopilotLoop> {
    auto r = a->map(key);
    if (!r) return std::nullopt;
    AutopilotLoop l;
    if (std::string(key) == "depth" && r->has("target_lengths")) {
      // Depth offsets from the initial depth in vehicle lengths (a maneuver for any vehicle).
      if (r->has("target")) r->error("target", "give target or target_lengths, not both");
      const Schedule rel = read_schedule(*r, "target_lengths", vehicle.length);
      std::vector<double> y = rel.values();
      for (auto& z : y) z += m.initial.z;
      if (!rel.empty()) l.target = Schedule(rel.times(), y);
    } else if (r->has("target") || target_required) {
      l.target = read_schedule(*r, "target", target_unit);
      if (l.target.empty() && target_required) r->error("target", "the loop needs a target schedule [[t, value], ...]");
    }
    if (r->has("kp") || r->has("ki") || r->has("kd")) {
      l.gains.emplace();
      read_pid_gains(*r, *l.gains, gain_unit);
    }
    if (r->has(limit_key)) l.limit = r->positive(limit_key) * limit_unit;
    if (std::string(key) == "depth" && r->has("prefilter")) l.prefilter = r->positive("prefilter");
    if (std::string(key) == "pitch" && r->has("kw")) l.kw = r->number("kw");
    r->finish();
    return l;
  };
  ap.heading = loop("heading", kDegToRad, 1.0, "limit", kDegToRad, true);
  ap.depth = loop("depth", 1.0, kDegToRad, "pitch_limit", kDegToRad, true);
  ap.pitch = loop("pitch", kDegToRad, 1.0, "limit", kDegToRad, false);
  ap.speed = loop("speed", 1.0, 1.0, "limit", 1.0, true);
  ap.roll = loop("roll", kDegToRad, 1.0, "limit", kDegToRad, true);
  if (ap.pitch && ap.pitch->target.empty() && !ap.depth)
    a->error("pitch", "without a depth loop the pitch loop needs its own target");
  if (ap.pitch && !ap.pitch->target.empty() && ap.depth)
    a->error("pitch", "with a depth loop the pitch target comes from it; remove pitch.target");
  if (ap.depth && !ap.pitch) ap.pitch = AutopilotLoop{};  // the inner loop, on the vehicle's gains
  if (!ap.heading && !ap.depth && !ap.pitch && !ap.speed && !ap.roll)
    a->error("rate", "an autopilot needs at least one loop (heading, depth, pitch, speed, roll)");
  a->finish();
  m.autopilot = ap;
}

// A speed given by --set replaces the file's (u, u_kt and u_lengths_per_s exclude each other, and
// u_design_fraction goes with u_lengths_per_s only): `--set maneuver.initial.u_kt=8` runs every
// maneuver at 8 kt, whichever way its file states the speed.
void drop_overridden_speed(YAML::Node& root, const std::vector<Override>& overrides) {
  const std::vector<std::string> speed_keys = {"u", "u_kt", "u_lengths_per_s", "u_design_fraction"};
  std::optional<std::string> speed_set;
  for (const auto& o : overrides)
    if (o.document == "maneuver" && o.path.size() == 2 && o.path[0] == "initial" &&
        std::find(speed_keys.begin(), speed_keys.end(), o.path[1]) != speed_keys.end())
      speed_set = o.path[1];
  if (speed_set && root["initial"] && root["initial"].IsMap()) {
    YAML::Node in = root["initial"];
    for (const auto& k : speed_keys)
      if (k != *speed_set && !(*speed_set == "u_lengths_per_s" && k == "u_design_fraction") &&
          !(*speed_set == "u_design_fraction" && k == "u_lengths_per_s"))
        in.remove(k);
  }
}

// `initial:`: the state at t = 0 (angles in degrees), the speed in one of its forms.
void read_initial(MapReader& in, const Vehicle& vehicle, Maneuver& m, ErrorList& errors) {
  auto& s = m.initial;
  for (const char* k : {"u", "u_kt", "u_lengths_per_s", "u_design_fraction", "v", "w", "p", "q", "r", "x", "y", "z",
                        "phi", "theta", "psi", "rpm"})
    if (in.has(k)) m.initial_keys.push_back(k);
  s.u = in.number("u", 0.0);
  // Forward speed in knots or in vehicle lengths per second, for maneuvers shared by vehicles
  // of either unit system and of any size.
  const int given = in.has("u") + in.has("u_kt") + in.has("u_lengths_per_s");
  if (given > 1) in.error("u", "give only one of u, u_kt, u_lengths_per_s");
  if (in.has("u_kt")) s.u = in.number("u_kt") * vehicle.constants.knot;
  if (in.has("u_lengths_per_s")) {
    const double l = in.number("u_lengths_per_s");
    if (!(l >= 0 && l <= 5))
      in.error("u_lengths_per_s",
               "expected 0 to 5 vehicle lengths per second ahead (for a run astern give u), got " + std::to_string(l));
    s.u = l * vehicle.length;
  }
  // A fraction of the vehicle's design speed; with u_lengths_per_s beside it, that is the
  // speed of a vehicle that states no design speed.
  if (in.has("u_design_fraction")) {
    const double f = in.number("u_design_fraction");
    if (!(f >= 0 && f <= 3))
      in.error("u_design_fraction", "expected 0 to 3 times the design speed, got " + std::to_string(f));
    else if (in.has("u") || in.has("u_kt"))
      in.error("u_design_fraction", "give u_design_fraction alone or with u_lengths_per_s, not with u or u_kt");
    else if (vehicle.design_speed > 0)
      s.u = f * vehicle.design_speed;
    else if (!in.has("u_lengths_per_s"))
      in.error("u_design_fraction",
               "the vehicle (" + vehicle.file + ") has no design_speed; add u_lengths_per_s as the fallback");
  }
  s.v = in.number("v", 0.0);
  s.w = in.number("w", 0.0);
  s.p = in.number("p", 0.0) * kDegToRad;
  s.q = in.number("q", 0.0) * kDegToRad;
  s.r = in.number("r", 0.0) * kDegToRad;
  s.x = in.number("x", 0.0);
  s.y = in.number("y", 0.0);
  s.z = in.number("z", 0.0);
  s.phi = in.number("phi", 0.0) * kDegToRad;
  s.theta = in.number("theta", 0.0) * kDegToRad;
  s.psi = in.number("psi", 0.0) * kDegToRad;
  if (in.has("rpm")) {
    YAML::Node n = in.node("rpm");
    if (!(n.IsScalar() && n.Scalar() == "steady")) s.rpm = read_finite(n, in.where("rpm"), errors);
  }
  if (std::abs(s.theta) > 89.0 * kDegToRad)
    in.error("theta", "initial pitch must lie within ±89° (Euler angles are singular at ±90°)");
  in.finish();
}

// `controls:`: the surfaces' schedules (degrees).
void read_controls(MapReader& c, Maneuver& m) {
  m.rudder = read_schedule(c, "rudder", kDegToRad);
  Schedule both = read_schedule(c, "stern_planes", kDegToRad);
  m.stern_starboard = read_schedule(c, "stern_starboard", kDegToRad);
  m.stern_port = read_schedule(c, "stern_port", kDegToRad);
  if (!both.empty()) {
    if (!m.stern_starboard.empty() || !m.stern_port.empty())
      c.error("stern_planes", "give either stern_planes or stern_starboard/stern_port");
    m.stern_starboard = both;
    m.stern_port = both;
  }
  m.bow = read_schedule(c, "bow_planes", kDegToRad);
  c.finish();
}

// `propulsion:`: the motor command and its table, as the vehicle's propulsion model takes them.
void read_propulsion(MapReader& p, const Vehicle& vehicle, Maneuver& m, ErrorList& errors) {
  const std::string cmd = p.choice("command", {"torque", "power", "rpm", "rpm_ratio", "speed"}, "rpm");
  m.motor = cmd == "torque"  ? MotorCommand::Torque
            : cmd == "power" ? MotorCommand::Power
            : cmd == "speed" ? MotorCommand::Speed
                             : MotorCommand::Rpm;
  m.command = read_schedule(p, "table", 1.0);
  m.rpm_ratio = cmd == "rpm_ratio";
  if (m.command.empty() && m.motor != MotorCommand::Rpm)
    p.error("table", "a " + cmd + " command needs a table [[t, value], ...]");
  if (m.rpm_ratio && m.command.empty()) p.error("table", "an rpm_ratio command needs a table [[t, ratio], ...]");
  p.finish();
  const auto kind = vehicle.propulsion.kind;
  if (m.motor != MotorCommand::Rpm && kind != PropulsionKind::Rihsim) {
    // Models without a shaft: a torque command of zero means no drive (the propeller is
    // stopped and unloaded, as a free-wheeling propeller nearly is); anything else is an error.
    bool zero_torque = m.motor == MotorCommand::Torque;
    for (double y : m.command.values()) zero_torque = zero_torque && y == 0.0;
    if (zero_torque) {
      m.motor = MotorCommand::Rpm;
      m.command = Schedule(0.0);
      m.initial.rpm = 0.0;
    } else {
      errors.add(p.where() + ": command `" + cmd +
                 "` needs the rihsim propulsion model; this vehicle's propulsion takes rpm "
                 "(or a zero torque: no drive)");
    }
  }
  if (m.motor == MotorCommand::Speed && !vehicle.propulsion.rihsim.has_fxp)
    errors.add(p.where() + ": command `speed` needs propulsion.rihsim.command_speed in the vehicle");
}

// `buoyancy_steps:`: changes of buoyancy at given times and places.
void read_buoyancy_steps(MapReader& top, const std::string& path, const Vehicle& vehicle, Maneuver& m,
                         ErrorList& errors) {
  YAML::Node seq = top.node("buoyancy_steps");
  if (!seq.IsSequence()) {
    top.error("buoyancy_steps", "expected a list of {t, fraction_of_weight | delta, at}");
  } else {
    for (size_t i = 0; i < seq.size(); ++i) {
      MapReader b(seq[i], path, "buoyancy_steps[" + std::to_string(i) + "]", errors);
      BuoyancyStep s;
      s.t = b.number("t");
      const bool frac = b.has("fraction_of_weight"), abs = b.has("delta");
      if (frac == abs) b.error("fraction_of_weight", "give exactly one of fraction_of_weight, delta");
      if (frac) s.delta = b.number("fraction_of_weight") * vehicle.weight;
      if (abs) s.delta = b.number("delta");
      s.at = read_position(b, "at", vehicle);
      if (s.t < 0) b.error("t", "must be >= 0");
      b.finish();
      m.buoyancy_steps.push_back(s);
    }
  }
}

// `events:`: the zig-zag (on the rudder, or on the stern planes in the vertical plane).
void read_events(MapReader& top, const std::string& path, Maneuver& m, ErrorList& errors) {
  YAML::Node seq = top.node("events");
  if (!seq.IsSequence()) {
    top.error("events", "expected a list of events");
  } else {
    for (size_t i = 0; i < seq.size(); ++i) {
      MapReader e(seq[i], path, "events[" + std::to_string(i) + "]", errors);
      const std::string type = e.choice("type", {"zigzag", "vertical_zigzag"});
      if (type == "zigzag" || type == "vertical_zigzag") {
        const bool vertical = type == "vertical_zigzag";
        if (m.zigzag) e.error("type", "only one zigzag or vertical_zigzag event per maneuver");
        ZigZag z;
        z.plane = vertical ? ZigZagPlane::Vertical : ZigZagPlane::Horizontal;
        const char* surface = vertical ? "stern_planes" : "rudder";
        z.angle = e.number(surface) * kDegToRad;
        z.check = e.positive(vertical ? "pitch" : "heading") * kDegToRad;
        z.start = e.number("start", 0.0);
        if (z.angle == 0)
          e.error(surface, std::string("the zig-zag ") + (vertical ? "plane" : "rudder") + " angle must not be 0");
        if (vertical && z.check >= 0.5 * kPi) e.error("pitch", "the check pitch must be below 90 degrees");
        if (!vertical && !m.rudder.empty()) e.error("type", "a zigzag event drives the rudder; remove controls.rudder");
        if (vertical && (!m.stern_starboard.empty() || !m.stern_port.empty()))
          e.error("type", "a vertical_zigzag event drives the stern planes; remove controls.stern_planes");
        m.zigzag = z;
      }
      e.finish();
    }
  }
}

// An autopilot drives its channels alone: no table or zig-zag of the same channel beside it.
void check_autopilot_channels(MapReader& top, const Maneuver& m, ErrorList& errors) {
  if (!m.autopilot) return;
  const auto& ap = *m.autopilot;
  const bool zz_h = m.zigzag && !m.zigzag->vertical(), zz_v = m.zigzag && m.zigzag->vertical();
  if (ap.heading && (!m.rudder.empty() || zz_h))
    errors.add(top.where("autopilot") +
               ": the heading autopilot drives the rudder; remove controls.rudder and any zigzag event");
  if ((ap.pitch || ap.roll) && (!m.stern_starboard.empty() || !m.stern_port.empty() || zz_v))
    errors.add(top.where("autopilot") +
               ": the depth and pitch autopilots drive the stern planes; remove controls.stern_planes and any "
               "vertical_zigzag event (the roll loop drives them too)");
  if (ap.speed && (!m.command.empty() || m.motor != MotorCommand::Rpm))
    errors.add(top.where("autopilot") + ": the speed autopilot drives the rpm; remove the propulsion table");
}

}  // namespace

Maneuver load_maneuver(const std::string& path, const Vehicle& vehicle) { return load_maneuver(path, vehicle, {}); }

Maneuver load_maneuver(const std::string& path, const Vehicle& vehicle, const std::vector<Override>& overrides) {
  YAML::Node root = load_yaml_file(path);
  provenance_note_role("maneuver", path);
  ErrorList errors;
  drop_overridden_speed(root, overrides);
  apply_overrides(root, overrides, "maneuver", errors);
  errors.throw_if_any();

  Maneuver m;
  m.file = path;
  MapReader top(root, path, "", errors);
  m.name = top.string("name");
  m.description = top.string("description", std::string());
  m.duration = top.positive("duration");
  m.dt = top.positive("dt", 0.05);
  m.output_dt = top.positive("output_dt", 0.5);
  if (top.has("model"))
    m.model = top.choice("model", {"revised", "augmented"}) == "augmented" ? ModelKind::Augmented : ModelKind::Revised;

  if (auto in = top.map("initial", true)) read_initial(*in, vehicle, m, errors);

  if (auto c = top.map("controls")) read_controls(*c, m);

  if (auto p = top.map("propulsion")) read_propulsion(*p, vehicle, m, errors);

  if (top.has("buoyancy_steps")) read_buoyancy_steps(top, path, vehicle, m, errors);

  if (top.has("events")) read_events(top, path, m, errors);

  read_autopilot(top, m, vehicle);
  check_autopilot_channels(top, m, errors);

  if (auto c = top.map("current")) {
    m.current = {c->number("north", 0.0), c->number("east", 0.0), c->number("down", 0.0)};
    c->finish();
  }

  if (auto o = top.map("options")) {  // typed here, once: the simulator reads no YAML
    read_model_options(*o, m.options.values);
    for (const auto& k : model_option_keys())
      if (o->has(k)) m.options.given.push_back(k);
    o->finish();
  }
  if (m.dt > m.duration) top.error("dt", "the time step exceeds the duration");
  top.finish();
  errors.throw_if_any();
  return m;
}

}  // namespace subsim
