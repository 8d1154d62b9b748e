// SPDX-License-Identifier: BSD-3-Clause
#include "estimation/bseries.h"

#include <cmath>
#include <cstdio>

namespace subsim {
namespace {

// C · J^s · (P/D)^t · (A_E/A_0)^u · Z^v: the coefficients of reference_data.md §8.1 and §8.2
// (via MSS LIBRARY/modeling/utiles/WageningData.txt; Bernitsas et al. 1981 Tables 1 and 2).
struct BTerm {
  double c;
  int s, t, u, v;
};
const BTerm kKt[] = {
    {0.00880496, 0, 0, 0, 0},   {-0.204554, 1, 0, 0, 0},    {0.166351, 0, 1, 0, 0},    {0.158114, 0, 2, 0, 0},
    {-0.147581, 2, 0, 1, 0},    {-0.481497, 1, 1, 1, 0},    {0.415437, 0, 2, 1, 0},    {0.0144043, 0, 0, 0, 1},
    {-0.0530054, 2, 0, 0, 1},   {0.0143481, 0, 1, 0, 1},    {0.0606826, 1, 1, 0, 1},   {-0.0125894, 0, 0, 1, 1},
    {0.0109689, 1, 0, 1, 1},    {-0.133698, 0, 3, 0, 0},    {0.00638407, 0, 6, 0, 0},  {-0.00132718, 2, 6, 0, 0},
    {0.168496, 3, 0, 1, 0},     {-0.0507214, 0, 0, 2, 0},   {0.0854559, 2, 0, 2, 0},   {-0.0504475, 3, 0, 2, 0},
    {0.010465, 1, 6, 2, 0},     {-0.00648272, 2, 6, 2, 0},  {-0.00841728, 0, 3, 0, 1}, {0.0168424, 1, 3, 0, 1},
    {-0.00102296, 3, 3, 0, 1},  {-0.0317791, 0, 3, 1, 1},   {0.018604, 1, 0, 2, 1},    {-0.00410798, 0, 2, 2, 1},
    {-0.000606848, 0, 0, 0, 2}, {-0.0049819, 1, 0, 0, 2},   {0.0025983, 2, 0, 0, 2},   {-0.000560528, 3, 0, 0, 2},
    {-0.00163652, 1, 2, 0, 2},  {-0.000328787, 1, 6, 0, 2}, {0.000116502, 2, 6, 0, 2}, {0.000690904, 0, 0, 1, 2},
    {0.00421749, 0, 3, 1, 2},   {5.65229e-05, 3, 6, 1, 2},  {-0.00146564, 0, 3, 2, 2},
};
const BTerm kKq[] = {
    {0.00379368, 0, 0, 0, 0},   {0.00886523, 2, 0, 0, 0},   {-0.032241, 1, 1, 0, 0},   {0.00344778, 0, 2, 0, 0},
    {-0.0408811, 0, 1, 1, 0},   {-0.108009, 1, 1, 1, 0},    {-0.0885381, 2, 1, 1, 0},  {0.188561, 0, 2, 1, 0},
    {-0.00370871, 1, 0, 0, 1},  {0.00513696, 0, 1, 0, 1},   {0.0209449, 1, 1, 0, 1},   {0.00474319, 2, 1, 0, 1},
    {-0.00723408, 2, 0, 1, 1},  {0.00438388, 1, 1, 1, 1},   {-0.0269403, 0, 2, 1, 1},  {0.0558082, 3, 0, 1, 0},
    {0.0161886, 0, 3, 1, 0},    {0.00318086, 1, 3, 1, 0},   {0.015896, 0, 0, 2, 0},    {0.0471729, 1, 0, 2, 0},
    {0.0196283, 3, 0, 2, 0},    {-0.0502782, 0, 1, 2, 0},   {-0.030055, 3, 1, 2, 0},   {0.0417122, 2, 2, 2, 0},
    {-0.0397722, 0, 3, 2, 0},   {-0.00350024, 0, 6, 2, 0},  {-0.0106854, 3, 0, 0, 1},  {0.00110903, 3, 3, 0, 1},
    {-0.000313912, 0, 6, 0, 1}, {0.0035985, 3, 0, 1, 1},    {-0.00142121, 0, 6, 1, 1}, {-0.00383637, 1, 0, 2, 1},
    {0.0126803, 0, 2, 2, 1},    {-0.00318278, 2, 3, 2, 1},  {0.00334268, 0, 6, 2, 1},  {-0.00183491, 1, 1, 0, 2},
    {0.000112451, 3, 2, 0, 2},  {-2.97228e-05, 3, 6, 0, 2}, {0.000269551, 1, 0, 1, 2}, {0.00083265, 2, 0, 1, 2},
    {0.00155334, 0, 2, 1, 2},   {0.000302683, 0, 6, 1, 2},  {-0.0001843, 0, 0, 2, 2},  {-0.000425399, 0, 3, 2, 2},
    {8.69243e-05, 3, 3, 2, 2},  {-0.0004659, 0, 6, 2, 2},   {5.54194e-05, 1, 6, 2, 2},
};

template <size_t N>
double poly(const BTerm (&terms)[N], const BSeries& p, double j) {
  double sum = 0;
  for (const auto& k : terms)
    sum +=
        k.c * std::pow(j, k.s) * std::pow(p.pitch_ratio, k.t) * std::pow(p.area_ratio, k.u) * std::pow(p.blades, k.v);
  return sum;
}

}  // namespace

double bseries_kt(const BSeries& p, double j) { return poly(kKt, p, j); }
double bseries_kq(const BSeries& p, double j) { return poly(kKq, p, j); }

double bseries_zero_thrust_j(const BSeries& p) {
  // K_T falls monotonically over the first quadrant: bisection between J = 0 and 2.
  double lo = 0, hi = 2;
  if (bseries_kt(p, hi) > 0) return hi;
  for (int i = 0; i < 80; ++i) {
    const double m = 0.5 * (lo + hi);
    (bseries_kt(p, m) > 0 ? lo : hi) = m;
  }
  return 0.5 * (lo + hi);
}

std::string bseries_out_of_range(const BSeries& p) {
  std::string why;
  char b[120];
  if (p.blades < 2 || p.blades > 7) {
    std::snprintf(b, sizeof b, "blades %d outside 2-7; ", p.blades);
    why += b;
  }
  if (!(p.area_ratio >= 0.30 && p.area_ratio <= 1.05)) {
    std::snprintf(b, sizeof b, "area_ratio %g outside 0.30-1.05; ", p.area_ratio);
    why += b;
  }
  if (!(p.pitch_ratio >= 0.5 && p.pitch_ratio <= 1.4)) {
    std::snprintf(b, sizeof b, "pitch_ratio %g outside 0.5-1.4; ", p.pitch_ratio);
    why += b;
  }
  if (!why.empty()) why.resize(why.size() - 2);
  return why;
}

}  // namespace subsim
