// SPDX-License-Identifier: BSD-3-Clause
// The thesis maneuvers reproduced (spec §10): the five runs in both models, the behavioural
// claims of the thesis measured on them, and the listing-mode differences. Used by
// `subsim thesis-report` and by the tests of the claims (which assert on the same measurements).
#pragma once

#include <string>
#include <vector>

#include "model/simulator.h"

namespace subsim {

struct ThesisCase {
  std::string maneuver;
  Trajectory<double> revised, augmented;                  // consistent mode
  Trajectory<double> revised_listing, augmented_listing;  // listing mode, same Δt
};

// Runs buoyant_rise, heavy_sink, turn15, zigzag10 and crashback from `maneuvers_dir`.
std::vector<ThesisCase> run_thesis_cases(const Vehicle& v, const std::string& maneuvers_dir);

struct Claim {
  std::string id;  // e.g. "10.1c"
  std::string maneuver;
  std::string statement;  // the thesis's claim, as spec §10 states it
  std::string criterion;  // how it is judged here
  std::string measured;   // the numbers
  bool holds = false;
};

std::vector<Claim> evaluate_thesis_claims(const std::vector<ThesisCase>& cases);

struct ModeDifference {
  std::string maneuver, model;
  double position = 0;  // max |Δ(x, y, z)| over the run
  double attitude = 0;  // max angle between the two attitudes, deg
  double heading = 0;   // max |Δψ| modulo 360°, deg
  double speed = 0;     // max |Δu|
};
std::vector<ModeDifference> mode_differences(const std::vector<ThesisCase>& cases);

// Markdown summary (claims table and mode differences) and a gnuplot script that draws the
// overlaid figures from `<maneuver>_<model>.csv` files in the same folder.
std::string thesis_summary_markdown(const Vehicle& v, const std::vector<Claim>& claims,
                                    const std::vector<ModeDifference>& diffs);
std::string thesis_gnuplot_script(const std::vector<ThesisCase>& cases, Units u);

// Column of a trajectory as a vector (test and report helper).
std::vector<double> column(const Trajectory<double>& tr, Column c);

}  // namespace subsim
