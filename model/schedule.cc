#include "model/schedule.h"

#include <algorithm>
#include <string>

namespace subsim {

Schedule::Schedule(std::vector<double> t, std::vector<double> y) : t_(std::move(t)), y_(std::move(y)) {
  if (t_.size() != y_.size()) throw std::invalid_argument("time and value columns differ in length");
  if (t_.empty()) throw std::invalid_argument("a schedule needs at least one row");
  for (size_t i = 1; i < t_.size(); ++i) {
    if (t_[i] < t_[i - 1])
      throw std::invalid_argument("times are not increasing at row " + std::to_string(i));
    if (i >= 2 && t_[i] == t_[i - 1] && t_[i - 1] == t_[i - 2])
      throw std::invalid_argument("more than two rows at time " + std::to_string(t_[i]));
  }
}

int Schedule::piece(double t) const {
  auto it = std::upper_bound(t_.begin(), t_.end(), t);
  return static_cast<int>(it - t_.begin()) - 1;
}

}  // namespace subsim
