// SPDX-License-Identifier: BSD-3-Clause
// The Wageningen B-series open-water polynomials (Oosterveld & van Oossanen 1975, regression of
// Bernitsas, Ray & Kinley 1981, Re = 2e6): K_T and K_Q of a propeller from its blade count Z,
// expanded area ratio A_E/A_0 and pitch ratio P/D, first quadrant (J >= 0). Valid for
// 2 <= Z <= 7, 0.30 <= A_E/A_0 <= 1.05, 0.5 <= P/D <= 1.4 (Bernitsas et al.).
#pragma once

#include <string>

namespace subsim {

struct BSeries {
  int blades = 4;
  double area_ratio = 0.7;   // A_E/A_0
  double pitch_ratio = 1.0;  // P/D
};

double bseries_kt(const BSeries& p, double j);
double bseries_kq(const BSeries& p, double j);
// The advance ratio where K_T falls to 0 (the end of the first quadrant's useful range).
double bseries_zero_thrust_j(const BSeries& p);
// "" when the propeller lies inside the regression's range, else what lies outside it.
std::string bseries_out_of_range(const BSeries& p);

}  // namespace subsim
