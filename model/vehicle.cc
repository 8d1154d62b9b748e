// SPDX-License-Identifier: BSD-3-Clause
#include "model/vehicle.h"

#include <cmath>

namespace subsim {

const Table1D& default_cd_of_re() {
  static const Table1D t(
      {1.0e4, 1.425e4, 2e4, 3e4, 4e4,   5e4,     6e4, 7e4, 8e4, 9e4, 1.0e5, 1.425e5, 2e5, 3e5, 4e5,  5e5,
       6e5,   7e5,     8e5, 9e5, 1.0e6, 1.425e6, 2e6, 3e6, 4e6, 5e6, 6e6,   7e6,     8e6, 9e6, 1.0e7},
      {1.208, 1.205, 1.206, 1.210, 1.211, 1.211, 1.211, 1.210, 1.209, 1.209, 1.210, 1.211, 1.212, 1.101, 0.745, 0.468,
       0.311, 0.292, 0.311, 0.339, 0.370, 0.476, 0.558, 0.632, 0.657, 0.678, 0.678, 0.678, 0.678, 0.678, 0.678});
  return t;
}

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

const std::vector<std::string>& model_option_keys() {
  static const std::vector<std::string> keys = {
      "crosopt",        "race_model",       "blend_angle",        "alpha_fold_astern",
      "power_limit",    "passive",          "eff_angle",          "fin_sign_auto",
      "reversed_cubic", "c0_rps",           "listing_stage1_lag", "alpha_rule",
      "eta_rule",       "prop_torque_sign", "full_rigid_body",    "arap_roll_term",
      "eta_c_factor",   "jb_rule",          "vortex_mode",        "vortex_listing_quirks",
      "ki_times_u"};
  return keys;
}

void ModelOptionsOverlay::apply_to(ModelOptions& o) const {
  const ModelOptions& v = values;
  for (const auto& k : given) {
    if (k == "crosopt")
      o.crosopt = v.crosopt, o.crosopt_set = v.crosopt_set;
    else if (k == "race_model")
      o.race_model = v.race_model, o.race_set = v.race_set;
    else if (k == "blend_angle")
      o.blend_max = v.blend_max, o.blend_set = v.blend_set;
    else if (k == "alpha_fold_astern")
      o.alpha_fold_astern = v.alpha_fold_astern, o.alpha_fold_set = v.alpha_fold_set;
    else if (k == "power_limit")
      o.power_limit = v.power_limit;
    else if (k == "passive")
      o.passive = v.passive, o.passive_set = v.passive_set;
    else if (k == "eff_angle")
      o.eff_angle_principal = v.eff_angle_principal;
    else if (k == "fin_sign_auto")
      o.fin_sign_auto = v.fin_sign_auto;
    else if (k == "reversed_cubic")
      o.reversed_cubic = v.reversed_cubic;
    else if (k == "c0_rps")
      o.c0_steady_at_speed = v.c0_steady_at_speed;
    else if (k == "listing_stage1_lag")
      o.listing_stage1_lag = v.listing_stage1_lag;
    else if (k == "alpha_rule")
      o.alpha_rule = v.alpha_rule;
    else if (k == "eta_rule")
      o.eta_rule = v.eta_rule;
    else if (k == "prop_torque_sign")
      o.prop_torque_sign = v.prop_torque_sign;
    else if (k == "full_rigid_body")
      o.full_rigid_body = v.full_rigid_body;
    else if (k == "arap_roll_term")
      o.arap_roll_term = v.arap_roll_term;
    else if (k == "eta_c_factor")
      o.eta_c_factor = v.eta_c_factor;
    else if (k == "jb_rule")
      o.jb_rule = v.jb_rule;
    else if (k == "vortex_mode")
      o.vortex_mode = v.vortex_mode;
    else if (k == "vortex_listing_quirks")
      o.vortex_listing_quirks = v.vortex_listing_quirks;
    else if (k == "ki_times_u")
      o.ki_times_u = v.ki_times_u;
  }
}

}  // namespace subsim
