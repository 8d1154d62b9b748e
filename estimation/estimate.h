// SPDX-License-Identifier: BSD-3-Clause
// Coefficients from a vehicle's geometry by the semi-empirical methods Prestero (2001) applied
// to REMUS 100 (docs/estimation.md): strip-theory added mass with the fin-body sections, the
// equivalent ellipsoid's axial added mass, the Kirchhoff cross terms, Hoerner's body lift and
// crossflow drag, lifting-line fin lift, a friction line with a form factor for the axial drag.
// Each estimate names its method and source; `subsim estimate` writes them as a vehicle file.
#pragma once

#include <string>
#include <vector>

#include "estimation/geometry.h"

namespace subsim {

struct CoefficientEstimate {
  std::string name;        // subsim's coefficient (YVU, ...)
  std::string symbol;      // the dimensional quantity in Prestero's notation (Yuv, ...)
  double dimensional = 0;  // SI or fss, as the geometry's units
  double prime = 0;        // dimensional / ((ρ/2) l^k)
  std::string method;      // how, with its source
  // The prior: σ = sigma_fraction · |prime|, the method's error where it was measured
  // (docs/estimation.md), with where that figure comes from.
  double sigma_fraction = 0;
  double sigma = 0;  // prime
  std::string sigma_source;
};

// The method classes' prior σ as a fraction of the estimate, and their source: the SUBOFF
// comparison with Roddy's (1990) captive-model derivatives where it measures the class, a stated
// assumption where nothing public measures it.
struct PriorRule {
  const char* what;
  std::vector<std::string> names;
  double fraction;
  const char* source;
};
const std::vector<PriorRule>& prior_rules();

struct Estimates {
  std::vector<CoefficientEstimate> coefficients;
  // Terms these methods cannot give (a fit or a captive test must supply them); left at 0.
  std::vector<std::string> not_estimated;
  std::string zero_required;  // comma-separated required terms the methods do not give (written as 0)
  double volume = 0, frontal_area = 0, planform_area = 0, wetted_area = 0;  // of the hull
  double lift_slope = 0;                                                    // the fins' dC_L/dα used
  // The propulsion block written: the geometry's own, or the B-series propeller's rihsim block
  // (open water from the polynomials, self propulsion from the estimated resistance), and the
  // race areas of the fins in the propeller's disc (with a propeller).
  YAML::Node propulsion, race;
  std::vector<std::string> propeller_notes;  // the design point, for the file's comments
};

// The B-series propeller's rihsim block from the geometry and the resistance −Xuu V² (Xuu the
// dimensional estimate): the open-water rows of the first quadrant, and the self-propulsion
// table at 0 to twice the design speed, where the thrust (1 − t) balances the resistance.
YAML::Node bseries_propulsion(const Geometry& g, double xuu, std::vector<std::string>* notes);

Estimates estimate_coefficients(const Geometry& g);

// Lamb's axial added-mass coefficient k1 of a prolate spheroid of length l, diameter d < l.
double prolate_spheroid_k1(double l, double d);

// The ITTC 1957 model-ship correlation line C_F = 0.075 / (log10 Re − 2)².
double ittc1957_cf(double re);

// The vehicle file: the geometry's mass, hull offsets and propulsion, and every estimate with a
// comment naming its method (loads with load_vehicle).
std::string estimated_vehicle_yaml(const Geometry& g, const Estimates& e);

}  // namespace subsim
