// SPDX-License-Identifier: BSD-3-Clause
#include "sensitivity/sampling.h"

#include <algorithm>
#include <atomic>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/sobol.hpp>
#include <boost/random/uniform_int_distribution.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "distributed/distributed.h"
#include "model/interrupt.h"

namespace subsim {

int resolve_threads(int threads) {
  if (threads > 0) return threads;
  const unsigned h = std::thread::hardware_concurrency();
  return h > 0 ? static_cast<int>(h) : 1;
}

void parallel_for(size_t n, int threads, const std::function<void(size_t)>& fn,
                  const std::function<void(size_t)>& progress) {
  const int nt = std::max(1, std::min<int>(resolve_threads(threads), static_cast<int>(std::max<size_t>(n, 1))));
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  std::mutex mu;
  size_t done = 0;
  size_t err_index = n;
  std::exception_ptr err;
  auto worker = [&] {
    for (;;) {
      const size_t i = next.fetch_add(1);
      if (i >= n || stop.load()) return;
      try {
        fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lk(mu);
        if (i < err_index) err_index = i, err = std::current_exception();
        stop = true;
        return;
      }
      if (progress) {
        std::lock_guard<std::mutex> lk(mu);
        progress(++done);
      }
    }
  };
  if (nt == 1) {
    worker();
  } else {
    // Threads that cannot be created (a thread or memory limit) are done without: the runs'
    // results do not depend on how many threads share them.
    std::vector<std::thread> pool;
    for (int t = 0; t < nt; ++t) {
      try {
        pool.emplace_back(worker);
      } catch (const std::system_error& e) {
        std::fprintf(stderr, "warning: could create only %zu of %d threads (%s); going on with %zu\n", pool.size(), nt,
                     e.what(), std::max<size_t>(pool.size(), 1));
        break;
      }
    }
    if (pool.empty()) worker();
    for (auto& t : pool) t.join();
  }
  if (err) std::rethrow_exception(err);
}

Evaluations evaluate_all(const UnitModel& f, const std::vector<std::vector<double>>& points, size_t outputs,
                         int threads, const std::function<void(size_t, size_t)>& progress) {
  Evaluations ev;
  ev.y.assign(points.size(), std::vector<double>(outputs, NAN));
  ev.failure.assign(points.size(), std::string());
  // Under MPI each rank evaluates its own points (i mod size) and the results are gathered in
  // index order (docs/scaling.md); a rank's error stops every rank, named.
  const bool ranks = distributed::size() > 1;
  std::string error;
  try {
    if (ranks) distributed::fault_point();
    parallel_for(
        points.size(), threads,
        [&](size_t i) {
          if (ranks && !distributed::mine(i)) return;
          try {
            auto y = f(points[i]);
            if (y.size() != outputs) throw std::logic_error("model returned the wrong number of outputs");
            ev.y[i] = std::move(y);
          } catch (const std::logic_error&) {
            throw;  // a programming error, not a failed run
          } catch (const Interrupted&) {
            throw;  // stopped by the caller
          } catch (const std::exception& e) {
            ev.failure[i] = e.what();
          }
        },
        progress ? std::function<void(size_t)>([&](size_t d) { progress(d, points.size()); })
                 : std::function<void(size_t)>());
  } catch (const std::exception& e) {
    if (!ranks) throw;
    error = e.what();
  }
  if (ranks) {
    const std::string any = distributed::agree(error);
    if (!any.empty()) throw std::runtime_error("a run failed on " + any);
    distributed::gather_rows(ev.y, outputs);
    distributed::gather_strings(ev.failure);
    distributed::report_share("study", points.size());
  }
  return ev;
}

namespace {

// 95 % percentile interval of a bootstrap sample.
std::pair<double, double> percentile_interval(std::vector<double> v) {
  if (v.empty()) return {NAN, NAN};
  std::sort(v.begin(), v.end());
  auto at = [&](double q) {
    const double pos = q * (v.size() - 1);
    const size_t i = static_cast<size_t>(std::floor(pos));
    const double f = pos - i;
    return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
  };
  return {at(0.025), at(0.975)};
}

}  // namespace

MorrisDesign morris_design(int k, int r, int levels, uint64_t seed) {
  if (k < 1 || r < 2 || levels < 2 || levels % 2 != 0)
    throw std::invalid_argument("morris: need k >= 1, r >= 2 and an even number of levels >= 2");
  MorrisDesign d;
  d.k = k, d.r = r, d.levels = levels;
  d.delta = levels / (2.0 * (levels - 1));
  boost::random::mt19937 rng(static_cast<uint32_t>(seed));
  boost::random::uniform_int_distribution<int> base_level(0, levels / 2 - 1), coin(0, 1);
  for (int t = 0; t < r; ++t) {
    std::vector<double> x(k);
    for (int i = 0; i < k; ++i) {
      // Each factor moves between a lower-half level and that level + Δ, in a random direction.
      x[i] = base_level(rng) / double(levels - 1);
      if (coin(rng)) x[i] += d.delta;
    }
    std::vector<int> order(k);
    for (int i = 0; i < k; ++i) order[i] = i;
    for (int i = k - 1; i > 0; --i) {  // Fisher–Yates with Boost's portable distribution
      boost::random::uniform_int_distribution<int> pick(0, i);
      std::swap(order[i], order[pick(rng)]);
    }
    d.points.push_back(x);
    for (int s = 0; s < k; ++s) {
      const int i = order[s];
      const bool lower = x[i] < d.delta - 1e-12;  // at the lower level: step up
      const double st = lower ? d.delta : -d.delta;
      x[i] += st;
      d.factor.push_back(i);
      d.step.push_back(st);
      d.points.push_back(x);
    }
  }
  return d;
}

MorrisIndices morris_indices(const MorrisDesign& d, const std::vector<double>& y, int bootstrap, uint64_t seed) {
  if (y.size() != d.points.size()) throw std::invalid_argument("morris: wrong number of outputs");
  std::vector<std::vector<double>> ee(d.k);
  for (int t = 0; t < d.r; ++t)
    for (int s = 0; s < d.k; ++s) {
      const size_t a = t * (d.k + 1) + s;
      const double e = (y[a + 1] - y[a]) / d.step[t * d.k + s];
      if (std::isfinite(e)) ee[d.factor[t * d.k + s]].push_back(e);
    }
  MorrisIndices m;
  boost::random::mt19937 rng(static_cast<uint32_t>(seed));
  for (int i = 0; i < d.k; ++i) {
    const auto& e = ee[i];
    const size_t n = e.size();
    m.effects.push_back(static_cast<int>(n));
    if (n == 0) {
      for (auto* v : {&m.mu, &m.mu_star, &m.sigma, &m.mu_star_lo, &m.mu_star_hi}) v->push_back(NAN);
      continue;
    }
    double s = 0, sa = 0;
    for (double x : e) s += x, sa += std::abs(x);
    const double mu = s / n;
    double ss = 0;
    for (double x : e) ss += (x - mu) * (x - mu);
    m.mu.push_back(mu);
    m.mu_star.push_back(sa / n);
    m.sigma.push_back(n > 1 ? std::sqrt(ss / (n - 1)) : NAN);
    std::vector<double> boot;
    boost::random::uniform_int_distribution<size_t> pick(0, n - 1);
    for (int b = 0; b < bootstrap; ++b) {
      double acc = 0;
      for (size_t j = 0; j < n; ++j) acc += std::abs(e[pick(rng)]);
      boot.push_back(acc / n);
    }
    const auto [lo, hi] = percentile_interval(boot);
    m.mu_star_lo.push_back(lo);
    m.mu_star_hi.push_back(hi);
  }
  return m;
}

SaltelliDesign saltelli_design(int k, size_t n, int replicates, uint64_t seed) {
  if (k < 1 || n < 4) throw std::invalid_argument("sobol: need k >= 1 and at least 4 base samples");
  if (replicates < 1 || n / static_cast<size_t>(replicates) < 4)
    throw std::invalid_argument("sobol: need at least 4 base samples per replicate");
  SaltelliDesign d;
  d.k = k, d.replicates = replicates;
  const size_t per = n / replicates;
  d.n = per * replicates;
  const double scale = 18446744073709551616.0;  // 2^64: the engine's integers are 64-bit
  d.points.reserve(d.n * (k + 2));
  for (int rep = 0; rep < replicates; ++rep) {
    boost::random::sobol seq(2 * k);  // Boost starts after the origin (first point: all 1/2)
    // The replicate's digital shift: one random word per coordinate (none for seed 0, R = 1).
    std::vector<uint64_t> shift(2 * k, 0);
    if (seed != 0 || replicates > 1) {
      boost::random::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + static_cast<uint64_t>(rep) + 1);
      for (auto& w : shift) w = rng();
    }
    for (size_t j = 0; j < per; ++j) {
      std::vector<double> a(k), b(k);
      for (int i = 0; i < k; ++i) a[i] = static_cast<double>(seq() ^ shift[i]) / scale;
      for (int i = 0; i < k; ++i) b[i] = static_cast<double>(seq() ^ shift[k + i]) / scale;
      d.points.push_back(a);
      d.points.push_back(b);
      for (int i = 0; i < k; ++i) {
        auto ab = a;
        ab[i] = b[i];
        d.points.push_back(ab);
      }
    }
  }
  return d;
}

namespace {

struct SobolPoint {
  std::vector<double> s1, st;
};

// The estimators over the base samples listed in `rows` (each of which has every run finite).
SobolPoint sobol_estimate(const SaltelliDesign& d, const std::vector<double>& y, const std::vector<size_t>& rows,
                          double* variance = nullptr) {
  const size_t w = d.k + 2;
  const size_t n = rows.size();
  double mean = 0;
  for (size_t j : rows) mean += y[j * w] + y[j * w + 1];
  mean /= 2.0 * n;
  double var = 0;
  for (size_t j : rows) var += (y[j * w] - mean) * (y[j * w] - mean) + (y[j * w + 1] - mean) * (y[j * w + 1] - mean);
  var /= 2.0 * n - 1;
  if (variance) *variance = var;
  SobolPoint p;
  for (int i = 0; i < d.k; ++i) {
    double s1 = 0, st = 0;
    for (size_t j : rows) {
      // Centred on the mean: the same expectation, far less variance when the mean is large.
      const double fa = y[j * w] - mean, fb = y[j * w + 1] - mean, fab = y[j * w + 2 + i] - mean;
      s1 += fb * (fab - fa);
      st += (fa - fab) * (fa - fab);
    }
    p.s1.push_back(var > 0 ? s1 / n / var : NAN);
    p.st.push_back(var > 0 ? 0.5 * st / n / var : NAN);
  }
  return p;
}

// Student's t, 97.5 % quantile, for df = 1 .. 30 (then the normal's 1.96).
double t975(int df) {
  static const double t[] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                             2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                             2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  return df >= 1 && df <= 30 ? t[df - 1] : 1.96;
}

// R >= 2 replicates: each replicate's estimate from its own finite base samples; the indices are
// their mean, the interval the t interval of that mean, the convergence the first half of the
// replicates against all of them.
SobolIndices sobol_from_replicates(const SaltelliDesign& d, const std::vector<double>& y,
                                   const std::vector<size_t>& rows, SobolIndices& s) {
  const size_t per = d.n / d.replicates;
  std::vector<SobolPoint> est;
  double var = 0;
  for (int rep = 0; rep < d.replicates; ++rep) {
    std::vector<size_t> mine;
    for (size_t j : rows)
      if (j / per == static_cast<size_t>(rep)) mine.push_back(j);
    if (mine.size() < 4) continue;
    double v = 0;
    est.push_back(sobol_estimate(d, y, mine, &v));
    var += v;
  }
  const size_t R = est.size();
  s.variance = R ? var / R : NAN;
  auto mean_of = [&](size_t upto, int i, bool total) {
    double acc = 0;
    for (size_t r = 0; r < upto; ++r) acc += total ? est[r].st[i] : est[r].s1[i];
    return acc / upto;
  };
  for (int i = 0; i < d.k; ++i) {
    if (R < 2) {
      for (auto* v : {&s.s1, &s.st, &s.s1_lo, &s.s1_hi, &s.st_lo, &s.st_hi}) v->push_back(NAN);
      continue;
    }
    for (bool total : {false, true}) {
      const double m = mean_of(R, i, total);
      double ss = 0;
      for (size_t r = 0; r < R; ++r) {
        const double e = (total ? est[r].st[i] : est[r].s1[i]) - m;
        ss += e * e;
      }
      const double half = t975(static_cast<int>(R) - 1) * std::sqrt(ss / (R - 1) / R);
      (total ? s.st : s.s1).push_back(m);
      (total ? s.st_lo : s.s1_lo).push_back(m - half);
      (total ? s.st_hi : s.s1_hi).push_back(m + half);
    }
  }
  s.converged = R >= 4;
  if (R >= 4) {
    for (int i = 0; i < d.k; ++i) {
      const double c1 = std::abs(mean_of(R / 2, i, false) - s.s1[i]);
      const double ct = std::abs(mean_of(R / 2, i, true) - s.st[i]);
      s.max_change_s1 = std::max(s.max_change_s1, c1);
      s.max_change_st = std::max(s.max_change_st, ct);
      if (!(c1 <= kSobolConvergence && ct <= kSobolConvergence)) s.converged = false;
    }
  }
  return s;
}

}  // namespace

SobolIndices sobol_indices(const SaltelliDesign& d, const std::vector<double>& y, int bootstrap, uint64_t seed) {
  const size_t w = d.k + 2;
  if (y.size() != d.n * w) throw std::invalid_argument("sobol: wrong number of outputs");
  std::vector<size_t> rows;
  for (size_t j = 0; j < d.n; ++j) {
    bool ok = true;
    for (size_t c = 0; c < w; ++c) ok = ok && std::isfinite(y[j * w + c]);
    if (ok) rows.push_back(j);
  }
  SobolIndices s;
  s.samples_used = rows.size();
  if (rows.size() < 4) {
    s.s1.assign(d.k, NAN), s.st = s.s1_lo = s.s1_hi = s.st_lo = s.st_hi = s.s1;
    return s;
  }
  if (d.replicates >= 2) return sobol_from_replicates(d, y, rows, s);
  const SobolPoint full = sobol_estimate(d, y, rows, &s.variance);
  s.s1 = full.s1, s.st = full.st;
  // Bootstrap over the base samples.
  std::vector<std::vector<double>> b1(d.k), bt(d.k);
  boost::random::mt19937 rng(static_cast<uint32_t>(seed));
  boost::random::uniform_int_distribution<size_t> pick(0, rows.size() - 1);
  std::vector<size_t> rs(rows.size());
  for (int b = 0; b < bootstrap; ++b) {
    for (auto& r : rs) r = rows[pick(rng)];
    const SobolPoint p = sobol_estimate(d, y, rs);
    for (int i = 0; i < d.k; ++i) b1[i].push_back(p.s1[i]), bt[i].push_back(p.st[i]);
  }
  for (int i = 0; i < d.k; ++i) {
    const auto [l1, h1] = percentile_interval(b1[i]);
    const auto [lt, ht] = percentile_interval(bt[i]);
    s.s1_lo.push_back(l1), s.s1_hi.push_back(h1), s.st_lo.push_back(lt), s.st_hi.push_back(ht);
  }
  // Convergence: the first half of the base samples (a Sobol prefix) against all of them.
  std::vector<size_t> half;
  for (size_t j : rows)
    if (j < d.n / 2) half.push_back(j);
  s.converged = half.size() >= 4;
  if (half.size() >= 4) {
    const SobolPoint h = sobol_estimate(d, y, half);
    for (int i = 0; i < d.k; ++i) {
      const double c1 = std::abs(h.s1[i] - s.s1[i]), ct = std::abs(h.st[i] - s.st[i]);
      s.max_change_s1 = std::max(s.max_change_s1, c1);
      s.max_change_st = std::max(s.max_change_st, ct);
      if (!(c1 <= kSobolConvergence && ct <= kSobolConvergence)) s.converged = false;
    }
  }
  return s;
}

}  // namespace subsim
