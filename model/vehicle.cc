#include "model/vehicle.h"

#include <cmath>

namespace subsim {

double prime_scale(const Vehicle& v, int term) {
  const int k = term_table()[term].k;
  if (k == 0) return 1.0;
  return 0.5 * v.constants.rho * std::pow(v.length, k);
}

void convert_primes(Vehicle& v) {
  const int n = term_count();
  v.dimensional.assign(n, 0.0);
  v.scale.assign(n, 0.0);
  for (int i = 0; i < n; ++i) {
    v.scale[i] = prime_scale(v, i);
    v.dimensional[i] = v.scale[i] * v.prime[i];
  }
}

std::vector<double> simpson_weights(const std::vector<double>& x) {
  const size_t n = x.size();
  std::vector<double> w(n, 0.0);
  if (n < 2) return w;
  size_t i = 0;
  for (; i + 2 < n; i += 2) {
    const double h0 = x[i + 1] - x[i], h1 = x[i + 2] - x[i + 1];
    const double c = (h0 + h1) / 6.0;
    w[i] += c * (2.0 - h1 / h0);
    w[i + 1] += c * (h0 + h1) * (h0 + h1) / (h0 * h1);
    w[i + 2] += c * (2.0 - h0 / h1);
  }
  if (i + 1 < n) {  // one interval left over: trapezoid
    const double h = x[i + 1] - x[i];
    w[i] += 0.5 * h;
    w[i + 1] += 0.5 * h;
  }
  return w;
}

StabilityIndices stability_indices(const Vehicle& v) {
  StabilityIndices s{};
  s.m_prime = v.mass() / (0.5 * v.constants.rho * std::pow(v.length, 3));
  const double zw = v.prime_of("ZWU"), zq = v.prime_of("ZQU");
  const double mw = v.prime_of("MWU"), mq = v.prime_of("MQU");
  const double yv = v.prime_of("YVU"), yr = v.prime_of("YRU");
  const double nv = v.prime_of("NVU"), nr = v.prime_of("NRU");
  s.gv = 1.0 - mw * (zq + s.m_prime) / (zw * mq);
  s.gh = 1.0 - nv * (yr - s.m_prime) / (yv * nr);
  return s;
}

}  // namespace subsim
