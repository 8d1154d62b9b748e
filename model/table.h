// SPDX-License-Identifier: BSD-3-Clause
// Piecewise-linear tables (spec §9.5, SRCHTAB1/2): strictly increasing nodes, linear
// interpolation, clamped outside the table (AMBIG-52). Nodes are constant data (double); the
// query may be any scalar, so Jets flow through the interpolation weights.
#pragma once

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/math.h"

namespace subsim {

class Table1D {
 public:
  Table1D() = default;
  // Throws std::invalid_argument if the sizes differ, fewer than 2 nodes, or x not increasing.
  Table1D(std::vector<double> x, std::vector<double> y) : x_(std::move(x)), y_(std::move(y)) {
    if (x_.size() != y_.size()) throw std::invalid_argument("table columns differ in length");
    if (x_.size() < 2) throw std::invalid_argument("a table needs at least 2 rows");
    for (size_t i = 1; i < x_.size(); ++i)
      if (!(x_[i] > x_[i - 1]))
        throw std::invalid_argument("table abscissae are not strictly increasing at row " + std::to_string(i + 1));
    for (size_t i = 0; i + 1 < x_.size(); ++i) slope_.push_back((y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]));
  }

  bool empty() const { return x_.empty(); }
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }

  // Index i with x[i] <= q < x[i+1] (clamped to [0, n-2]).
  size_t segment(double q) const {
    auto it = std::upper_bound(x_.begin(), x_.end(), q);
    size_t i = it == x_.begin() ? 0 : static_cast<size_t>(it - x_.begin()) - 1;
    return std::min(i, x_.size() - 2);
  }

  // Segment of q found by hunting from `hint` (a segment index): the same result as
  // segment(q), fast when successive queries are close (the stations along a hull).
  size_t segment_from(double q, size_t hint) const {
    size_t i = std::min(hint, x_.size() - 2);
    while (i > 0 && q < x_[i]) --i;
    while (i + 2 < x_.size() && q >= x_[i + 1]) ++i;
    return i;
  }
  // Value and slope at q in segment i (as returned by segment or segment_from), clamped outside.
  double value_in(double q, size_t i, double* slope) const {
    if (q <= x_.front()) return *slope = 0.0, y_.front();
    if (q >= x_.back()) return *slope = 0.0, y_.back();
    *slope = slope_[i];
    return y_[i] + (q - x_[i]) * slope_[i];
  }

  // dy/dx at q: the segment's slope inside the table, 0 outside (where it is clamped).
  double slope(double q) const {
    if (q <= x_.front() || q >= x_.back()) return 0.0;
    return slope_[segment(q)];
  }

  template <typename T>
  T operator()(const T& q) const {
    const double qv = value_of(q);
    if (qv <= x_.front()) return T(y_.front());  // clamp low end
    if (qv >= x_.back()) return T(y_.back());    // clamp high end
    const size_t i = segment(qv);
    return T(y_[i]) + (q - T(x_[i])) * slope_[i];
  }

 private:
  std::vector<double> x_, y_, slope_;  // slope_[i]: of the segment [x_i, x_i+1]
};

}  // namespace subsim
