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
        throw std::invalid_argument("table abscissae are not strictly increasing at row " +
                                    std::to_string(i + 1));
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

  // dy/dx at q: the segment's slope inside the table, 0 outside (where it is clamped).
  double slope(double q) const {
    if (q <= x_.front() || q >= x_.back()) return 0.0;
    const size_t i = segment(q);
    return (y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]);
  }

  template <typename T>
  T operator()(const T& q) const {
    const double qv = value_of(q);
    if (qv <= x_.front()) return T(y_.front());  // clamp low end
    if (qv >= x_.back()) return T(y_.back());    // clamp high end
    const size_t i = segment(qv);
    const double slope = (y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]);
    return T(y_[i]) + (q - T(x_[i])) * slope;
  }

 private:
  std::vector<double> x_, y_;
};

}  // namespace subsim
