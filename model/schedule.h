// SPDX-License-Identifier: BSD-3-Clause
// Time schedules of control inputs (spec §9.3): piecewise linear in time, held constant
// outside the table, with steps allowed (two rows at the same time: the value jumps there and
// the schedule is right-continuous).
//
// The integrators never step across a breakpoint. A step picks the linear piece that holds at
// its start (`piece`) and evaluates that piece at every stage time (`eval`), so that the stage
// that lands exactly on a breakpoint still sees the left-hand piece.
#pragma once

#include <stdexcept>
#include <vector>

namespace subsim {

class Schedule {
 public:
  Schedule() = default;
  explicit Schedule(double constant) : t_{0.0}, y_{constant} {}
  // t non-decreasing, with at most two rows at any one time. Throws std::invalid_argument.
  Schedule(std::vector<double> t, std::vector<double> y);

  bool empty() const { return t_.empty(); }
  const std::vector<double>& times() const { return t_; }
  const std::vector<double>& values() const { return y_; }

  // Index of the piece in force at time t (right-continuous): the largest i with t_i <= t,
  // or -1 before the first row.
  int piece(double t) const;

  template <typename T>
  T eval(int piece, const T& t) const {
    if (t_.empty()) return T(0.0);
    if (piece < 0) return T(y_.front());
    const size_t i = static_cast<size_t>(piece);
    if (i + 1 >= t_.size()) return T(y_.back());
    const double dt = t_[i + 1] - t_[i];  // > 0 by construction of piece()
    return T(y_[i]) + (t - T(t_[i])) * ((y_[i + 1] - y_[i]) / dt);
  }
  double operator()(double t) const { return eval(piece(t), t); }
  // The slope of a piece (0 before the first row, on the last and across a step).
  double slope(int piece) const {
    if (piece < 0 || static_cast<size_t>(piece) + 1 >= t_.size()) return 0.0;
    const size_t i = static_cast<size_t>(piece);
    const double dt = t_[i + 1] - t_[i];
    return dt > 0 ? (y_[i + 1] - y_[i]) / dt : 0.0;
  }
  // The schedule clamped to [−max, max], with a row added wherever a piece crosses ±max (so that
  // it stays piecewise linear with a breakpoint at every kink).
  Schedule clamped(double max) const;

  void scale(double f) {
    for (auto& y : y_) y *= f;
  }

 private:
  std::vector<double> t_, y_;
};

}  // namespace subsim
