// SPDX-License-Identifier: BSD-3-Clause
#include "model/schedule.h"

#include <algorithm>
#include <string>

namespace subsim {

Schedule::Schedule(std::vector<double> t, std::vector<double> y) : t_(std::move(t)), y_(std::move(y)) {
  if (t_.size() != y_.size()) throw std::invalid_argument("time and value columns differ in length");
  if (t_.empty()) throw std::invalid_argument("a schedule needs at least one row");
  for (size_t i = 1; i < t_.size(); ++i) {
    if (t_[i] < t_[i - 1]) throw std::invalid_argument("times are not increasing at row " + std::to_string(i));
    if (i >= 2 && t_[i] == t_[i - 1] && t_[i - 1] == t_[i - 2])
      throw std::invalid_argument("more than two rows at time " + std::to_string(t_[i]));
  }
}

int Schedule::piece(double t) const {
  auto it = std::upper_bound(t_.begin(), t_.end(), t);
  return static_cast<int>(it - t_.begin()) - 1;
}

Schedule Schedule::clamped(double max) const {
  if (t_.empty()) return *this;
  std::vector<double> t, y;
  auto cl = [&](double v) { return std::max(-max, std::min(max, v)); };
  for (size_t i = 0; i < t_.size(); ++i) {
    if (i > 0 && t_[i] > t_[i - 1]) {
      const double y0 = y_[i - 1], y1 = y_[i];
      std::vector<std::pair<double, double>> cross;  // (time, value) where the piece crosses ±max
      for (double lim : {-max, max})
        if ((y0 - lim) * (y1 - lim) < 0)
          cross.push_back({t_[i - 1] + (lim - y0) / (y1 - y0) * (t_[i] - t_[i - 1]), lim});
      std::sort(cross.begin(), cross.end());
      for (const auto& [tc, yc] : cross)
        if (tc > t.back() && tc < t_[i]) t.push_back(tc), y.push_back(yc);
    }
    t.push_back(t_[i]);
    y.push_back(cl(y_[i]));
  }
  return Schedule(t, y);
}

}  // namespace subsim
