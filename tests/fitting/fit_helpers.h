// Helpers shared by the fit tests.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "fitting/fit.h"

namespace subsim::test {

// Free coefficients started at factor × the truth.
inline std::vector<FreeCoefficient> free_scaled(const Vehicle& truth,
                                                const std::vector<std::pair<std::string, double>>& start) {
  std::vector<FreeCoefficient> out;
  for (const auto& [n, f] : start) {
    FreeCoefficient c;
    c.name = n;
    c.initial = truth.prime_of(n) * f;
    out.push_back(c);
  }
  return out;
}

}  // namespace subsim::test
