// SPDX-License-Identifier: BSD-3-Clause
// A vehicle's geometry file (docs/estimation.md): the hull (a Myring profile or offsets), a
// cruciform fin set, the mass properties and what the geometry cannot say (the propulsion block,
// copied into the vehicle). Loaded strictly, with file, line and key in every error.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <string>
#include <vector>

#include "estimation/bseries.h"
#include "model/vehicle.h"

namespace subsim {

struct MyringHull {
  double a = 0, a_offset = 0, b = 0, c = 0, c_offset = 0, n = 2, theta = 0, d = 0;  // Myring 1976
  double length() const { return a - a_offset + b + c - c_offset; }
  double radius(double s) const;  // s from the nose
};

// Four identical stern fins (two rudders, two stern planes; or an X of four at 45°), or the same
// description of a sail (one surface on top) and a bow-plane pair.
struct FinSet {
  enum class Layout { Cross, X } layout = Layout::Cross;
  double span = 0;               // a_fin: the fin tip's height above the centreline
  double area = 0;               // planform area of one fin
  double x_post = 0;             // the fins' axis of rotation (from the origin, positive forward)
  double x_fore = 0, x_aft = 0;  // the fin section's ends (from the origin)
  double lift_slope = 0;         // dC_L/dα per rad; 0: from the effective aspect ratio
  double aspect_ratio = 0;       // effective aspect ratio (for the lift slope)
  double crossflow_cd = 0.56;    // the fin's crossflow drag coefficient (Hoerner)
  double effectiveness = 1.0;    // multiplies the fin lift (Prestero's 0.902 for REMUS's fins)
};

// A B-series propeller (docs/estimation.md): written as the vehicle's rihsim propulsion, its
// open-water table from the polynomials and its self-propulsion table from the estimated
// resistance.
struct PropellerGeometry {
  bool present = false;
  double x = 0;  // from the origin
  double diameter = 0;
  BSeries series;
  double wake_fraction = 0, thrust_deduction = 0;
  double shaft_efficiency = 1.0, shaft_inertia = 0;
};

// One item of a mass breakdown: a point mass, a solid cylinder or a thin-walled tube along x.
struct MassPart {
  enum class Kind { Point, Cylinder, Tube } kind = Kind::Point;
  std::string name;
  double mass = 0;
  std::array<double, 3> at{};  // a point's position; a cylinder's (y, z) in at[1], at[2]
  double x_fore = 0, x_aft = 0, radius = 0;
};

struct Geometry {
  std::string file, name, description;
  Units units = Units::SI;
  double rho = 1025, g = 9.81, nu = 1.19e-6;
  double length = 0;            // the primes' reference length (default: the hull's)
  double origin_from_nose = 0;  // body-axis origin aft of the nose
  double design_speed = 0;
  // the hull: offsets [s from the nose, r], ascending in s (a Myring profile is sampled to them)
  std::vector<std::array<double, 2>> offsets;
  double hull_length = 0, diameter = 0;
  double hull_crossflow_cd = 1.1;  // Hoerner's circular cylinder
  double axial_cd = 0;             // 0: from the friction line and form factor
  // The friction line of the axial drag: ITTC 1957 at the design speed's Reynolds number on the
  // hull's wetted area (the default), or Prestero's constant C_sf on π l d (his REMUS method).
  enum class Friction { Ittc1957, Prestero } friction = Friction::Ittc1957;
  FinSet fins;
  bool sail_present = false, bow_planes_present = false;
  FinSet sail;        // x_post is the sail's lift centre
  double sail_z = 0;  // the sail's lift centre height (negative: above the axis)
  FinSet bow_planes;
  double weight = 0, buoyancy = 0;
  std::array<double, 3> cg{}, cb{};
  double ixx = 0, iyy = 0, izz = 0, ixy = 0, iyz = 0, ixz = 0;  // about the origin
  std::vector<MassPart> parts;  // when the mass is given as a breakdown (weight, CG, inertia summed)
  bool buoyancy_from_hull = false, cb_from_hull = false;
  YAML::Node propulsion;  // copied into the vehicle file as it is (or made from `propeller`)
  Actuators actuators;    // the vehicle file's `actuators:` limits, written into it as given
  PropellerGeometry propeller;
  double x_prop = 0;

  // r(x) at x from the origin (positive forward), by linear interpolation; 0 off the hull
  double radius_at(double x) const;
};

// Throws InputError listing every problem found.
Geometry load_geometry(const std::string& path);

// Fills what the file leaves to the geometry: the buoyancy (ρ g × the hull's volume) and the CB
// (its centroid) when not given, and the weight, CG and inertias from `parts`.
void resolve_mass(Geometry& g);

}  // namespace subsim
