// SPDX-License-Identifier: BSD-3-Clause
// A channel of a trajectory as a series, and what the metrics read off it (sensitivity/metrics.h):
// interpolation between output rows (cubic Hermite where the trajectory carries the rows' time
// derivatives, else linear), the first crossing of a level, a point's time and value, the
// largest value over a window. Templated on the scalar, so that Jets carry derivatives through.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "model/math.h"
#include "model/trajectory.h"

namespace subsim {

namespace metric_detail {

// One channel of a trajectory: times, values and, when the trajectory has them
// (Trajectory::rates), the time derivatives at the rows. Between rows a channel is the cubic
// Hermite interpolant of values and derivatives (third order in the output interval, so that a
// metric does not depend on output_dt to first order), else the straight line.
template <typename T>
struct Series {
  std::vector<double> t;
  std::vector<T> y;
  std::vector<T> d;  // dy/dt per row, or empty
};

inline int rate_index(Column c) {
  if (c >= cX && c <= cR) return c - cX;
  if (c == cSpeed) return kRateSpeed;
  return -1;
}

template <typename T>
Series<T> series(const Trajectory<T>& tr, Column c) {
  Series<T> s;
  for (const auto& r : tr.rows) s.t.push_back(value_of(r[cT])), s.y.push_back(r[c]);
  const int k = rate_index(c);
  if (k >= 0 && tr.rates.size() == tr.rows.size())
    for (const auto& r : tr.rates) s.d.push_back(r[k]);
  return s;
}

// Heading change from the first row, unwrapped across ±180°, in degrees.
template <typename T>
Series<T> heading_change(const Trajectory<T>& tr) {
  Series<T> s;
  T acc(0.0);
  for (size_t i = 0; i < tr.rows.size(); ++i) {
    if (i > 0) {
      T d = tr.rows[i][cPsi] - tr.rows[i - 1][cPsi];
      if (value_of(d) > 180.0) d -= T(360.0);
      if (value_of(d) < -180.0) d += T(360.0);
      acc += d;
    }
    s.t.push_back(value_of(tr.rows[i][cT]));
    s.y.push_back(acc);
  }
  if (tr.rates.size() == tr.rows.size())
    for (const auto& r : tr.rates) s.d.push_back(r[cPsi - cX]);
  return s;
}

// Pitch change from the first row, in degrees.
template <typename T>
Series<T> pitch_change(const Trajectory<T>& tr) {
  Series<T> s = series(tr, cTheta);
  const T y0 = s.y.front();
  for (auto& y : s.y) y = y - y0;
  if (tr.rates.size() == tr.rows.size()) {
    s.d.clear();
    for (const auto& r : tr.rates) s.d.push_back(r[cTheta - cX]);
  }
  return s;
}

// The channel on the interval [t_{i-1}, t_i] at fraction f, and its derivative in f.
template <typename T, typename F>
T interpolate(const Series<T>& s, size_t i, const F& f) {
  const T &y0 = s.y[i - 1], &y1 = s.y[i];
  if (s.d.empty()) return y0 + (y1 - y0) * f;
  const double h = s.t[i] - s.t[i - 1];
  const F f2 = f * f, f3 = f2 * f;
  return (2.0 * f3 - 3.0 * f2 + 1.0) * y0 + (f3 - 2.0 * f2 + f) * (h * s.d[i - 1]) + (3.0 * f2 - 2.0 * f3) * y1 +
         (f3 - f2) * (h * s.d[i]);
}
template <typename T, typename F>
T slope_in_f(const Series<T>& s, size_t i, const F& f) {
  const T &y0 = s.y[i - 1], &y1 = s.y[i];
  if (s.d.empty()) return y1 - y0;
  const double h = s.t[i] - s.t[i - 1];
  const F f2 = f * f;
  return (6.0 * f2 - 6.0 * f) * (y0 - y1) + (3.0 * f2 - 4.0 * f + 1.0) * (h * s.d[i - 1]) +
         (3.0 * f2 - 2.0 * f) * (h * s.d[i]);
}

// A point inside the row interval [t_{i-1}, t_i]: the row index i and the fraction f.
template <typename T>
using Point = std::pair<size_t, T>;

// The first crossing of `level` by y at or after t0, or nullopt. The interval is the first whose
// end rows straddle the level; inside it the root of the interpolant, found in double and then
// carried to T by one Newton step (exact to first order in the Jet's dual part).
template <typename T>
std::optional<Point<T>> crossing(const Series<T>& s, double level, double t0) {
  for (size_t i = 1; i < s.y.size(); ++i) {
    if (s.t[i] < t0) continue;
    const double a = value_of(s.y[i - 1]) - level, b = value_of(s.y[i]) - level;
    if (a == 0.0 && s.t[i - 1] >= t0) return Point<T>(i, T(0.0));
    if (!((a < 0) != (b < 0) || b == 0.0)) continue;
    if (s.d.empty()) return Point<T>(i, (T(level) - s.y[i - 1]) / (s.y[i] - s.y[i - 1]));
    double lo = 0, hi = 1;
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (lo + hi);
      const double ym = value_of(interpolate(s, i, mid)) - level;
      if ((ym < 0) == (a < 0) && ym != 0.0)
        lo = mid;
      else
        hi = mid;
    }
    const double f = 0.5 * (lo + hi);
    const T g = slope_in_f(s, i, f);
    if (value_of(g) == 0.0) return Point<T>(i, T(f));
    return Point<T>(i, T(f) - (interpolate(s, i, f) - T(level)) / g);
  }
  return std::nullopt;
}

// The row interval that holds time t (clamped to the run), as a point.
template <typename T>
Point<T> point_at(const std::vector<double>& t, double at) {
  size_t i = 1;
  while (i + 1 < t.size() && t[i] < at) ++i;
  const double f = std::clamp((at - t[i - 1]) / (t[i] - t[i - 1]), 0.0, 1.0);
  return Point<T>(i, T(f));
}

// Time of a point.
template <typename T>
T time_at(const Series<T>& s, const Point<T>& c) {
  return T(s.t[c.first - 1]) + (s.t[c.first] - s.t[c.first - 1]) * c.second;
}
template <typename T>
T crossing_time(const Series<T>& s, const Point<T>& c) {
  return time_at(s, c);
}

// A channel of the trajectory at a point: the interpolant of the two rows around it alone (no
// copy of the whole channel).
template <typename T>
T at_point(const Trajectory<T>& tr, Column col, const Point<T>& c) {
  const size_t i = c.first;
  Series<T> s;
  s.t = {value_of(tr.rows[i - 1][cT]), value_of(tr.rows[i][cT])};
  s.y = {tr.rows[i - 1][col], tr.rows[i][col]};
  const int k = rate_index(col);
  if (k >= 0 && tr.rates.size() == tr.rows.size()) s.d = {tr.rates[i - 1][k], tr.rates[i][k]};
  return interpolate(s, 1, c.second);
}
template <typename T>
T at_crossing(const Trajectory<T>& tr, Column col, const Point<T>& c) {
  return at_point(tr, col, c);
}

// The largest value of sign·y over t in [t0, t1]: the best row, refined inside its two
// neighbouring intervals by the interpolant's stationary point (cubic Hermite) or the parabola
// through the three rows (no derivatives). Returns sign·peak, or nullopt for an empty window.
template <typename T>
std::optional<T> peak(const Series<T>& s, double t0, double t1, double sign = 1.0) {
  std::optional<size_t> best;
  for (size_t i = 0; i < s.y.size(); ++i)
    if (s.t[i] >= t0 && s.t[i] <= t1 && (!best || sign * value_of(s.y[i]) > sign * value_of(s.y[*best]))) best = i;
  if (!best) return std::nullopt;
  const size_t m = *best;
  T p = T(sign) * s.y[m];
  if (!s.d.empty()) {
    // Stationary points of the cubic on the intervals either side of row m: the roots of its
    // quadratic derivative in f; the value there (exact in T: the slope is 0).
    for (size_t i : {m, m + 1}) {
      if (i < 1 || i >= s.y.size() || s.t[i - 1] < t0 || s.t[i] > t1) continue;
      const double h = s.t[i] - s.t[i - 1];
      const double y0 = value_of(s.y[i - 1]), y1 = value_of(s.y[i]);
      const double d0 = h * value_of(s.d[i - 1]), d1 = h * value_of(s.d[i]);
      const double A = 6 * (y0 - y1) + 3 * d0 + 3 * d1, B = -6 * (y0 - y1) - 4 * d0 - 2 * d1, C = d0;
      std::vector<double> roots;
      if (std::abs(A) < 1e-14 * (std::abs(B) + std::abs(C) + 1e-300)) {
        if (B != 0) roots.push_back(-C / B);
      } else {
        const double disc = B * B - 4 * A * C;
        if (disc >= 0) {
          const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
          if (q != 0) roots.push_back(q / A), roots.push_back(C / q);
        }
      }
      for (double f : roots)
        if (f > 0 && f < 1) {
          const T v = T(sign) * interpolate(s, i, f);
          if (value_of(v) > value_of(p)) p = v;
        }
    }
    return T(sign) * p;
  }
  if (m > 0 && m + 1 < s.y.size() && s.t[m - 1] >= t0 && s.t[m + 1] <= t1) {
    const T a = T(sign) * s.y[m - 1], c = T(sign) * s.y[m + 1];
    const T den = a - 2.0 * p + c;
    if (value_of(den) < 0.0) {
      const T d = 0.5 * (a - c) / den;  // vertex offset in rows, in (-1/2, 1/2) at a peak
      p = p - 0.25 * (a - c) * d;
    }
  }
  return T(sign) * p;
}

template <typename T>
T lerp(const T& a, const T& b, const T& f) {
  return a + (b - a) * f;
}

// Mean of y over rows with t >= t0.
template <typename T>
std::optional<T> mean_after(const Series<T>& s, double t0) {
  T acc(0.0);
  int n = 0;
  for (size_t i = 0; i < s.y.size(); ++i)
    if (s.t[i] >= t0) acc += s.y[i], ++n;
  if (n == 0) return std::nullopt;
  return acc / double(n);
}

template <typename T>
T abs_of(const T& x) {
  return value_of(x) < 0 ? T(-x) : x;
}

// Along-track and cross-track displacement from (x0, y0) relative to heading psi0 (deg).
template <typename T>
std::pair<T, T> track(const T& dx, const T& dy, double psi0_deg) {
  const double c = std::cos(psi0_deg * M_PI / 180), s = std::sin(psi0_deg * M_PI / 180);
  return {dx * c + dy * s, -dx * s + dy * c};
}

}  // namespace metric_detail

}  // namespace subsim
