// SPDX-License-Identifier: BSD-3-Clause
// The global methods on their own, independent of the simulator: Morris elementary effects and
// Sobol indices by Saltelli sampling, over a model given as a function of a point in the unit
// cube. The tests run them on functions with known indices (Ishigami, linear models); the
// simulator study (sensitivity.h) maps the unit cube onto coefficient ranges.
//
// Reproducibility: designs depend on the seed only; runs are evaluated in parallel into slots
// fixed by their index and reduced in index order, so results are bit-identical for any thread
// count.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace subsim {

// Runs fn(i) for i in [0, n) on `threads` workers (0: the hardware's count). The first exception
// (by index) is rethrown after all workers stop. `progress(done)` is called, serialised, after
// each run.
void parallel_for(size_t n, int threads, const std::function<void(size_t)>& fn,
                  const std::function<void(size_t)>& progress = {});
int resolve_threads(int threads);

// A model: the outputs (metrics) at a point of the unit cube; NaN marks an output the run does not
// define, and a thrown std::exception marks a failed run (every output NaN).
using UnitModel = std::function<std::vector<double>(const std::vector<double>& x)>;

// Evaluates the model at every point, in parallel; failed runs get NaN outputs and their message.
struct Evaluations {
  std::vector<std::vector<double>> y;  // [point][output]
  std::vector<std::string> failure;    // empty when the run succeeded
};
Evaluations evaluate_all(const UnitModel& f, const std::vector<std::vector<double>>& points, size_t outputs,
                         int threads, const std::function<void(size_t, size_t)>& progress = {});

// ---- Morris (elementary effects), Campolongo et al. 2007: μ*, μ, σ over r trajectories.
struct MorrisDesign {
  int k = 0, r = 0, levels = 4;
  double delta = 0;                         // levels / (2 (levels − 1))
  std::vector<std::vector<double>> points;  // r (k + 1) points, trajectory by trajectory
  std::vector<int> factor;                  // factor changed at step s of each trajectory (r k)
  std::vector<double> step;                 // +delta or −delta
};
MorrisDesign morris_design(int k, int r, int levels, uint64_t seed);

struct MorrisIndices {
  std::vector<double> mu, mu_star, sigma;      // per factor, in output units per unit range
  std::vector<double> mu_star_lo, mu_star_hi;  // 95 % bootstrap interval of μ*
  std::vector<int> effects;                    // elementary effects used (a failed run drops some)
};
// y: one output at every design point (NaN for a failed run).
MorrisIndices morris_indices(const MorrisDesign& d, const std::vector<double>& y, int bootstrap, uint64_t seed);

// ---- Sobol indices by Saltelli sampling (Saltelli et al. 2010): S1 by Saltelli's estimator,
// ST by Jansen's, on matrices A and B from a 2k-dimensional Sobol sequence (Boost.Random).
// Randomised quasi-Monte Carlo: the n base samples are split into R replicates of n/R, each the
// Sobol sequence under its own random digital shift (every coordinate's bits XORed with a
// uniform random word drawn from the seed and the replicate). Each replicate is an unbiased
// estimate, independent of the others, so the R estimates give the interval (Student's t), and
// another seed gives another, independent answer. R = 1 with seed 0 is the plain sequence.
struct SaltelliDesign {
  int k = 0;
  size_t n = 0;                             // base samples, all replicates
  int replicates = 1;                       // R; base sample j belongs to replicate j / (n / R)
  std::vector<std::vector<double>> points;  // per base sample j: A_j, B_j, AB_j^1 .. AB_j^k
  size_t runs() const { return points.size(); }
};
SaltelliDesign saltelli_design(int k, size_t n, int replicates = 1, uint64_t seed = 0);

struct SobolIndices {
  std::vector<double> s1, st;                      // per factor
  std::vector<double> s1_lo, s1_hi, st_lo, st_hi;  // 95 % bootstrap intervals
  double variance = 0;
  size_t samples_used = 0;  // base samples with every run finite
  // Convergence: the estimates from the first half of the base samples against all of them.
  double max_change_s1 = 0, max_change_st = 0;
  bool converged = false;  // every change within kSobolConvergence
};
constexpr double kSobolConvergence = 0.05;  // largest change of an index from N/2 to N samples
// y: one output at every design point, in design order. With R >= 2 replicates the indices are
// the mean of the replicates' and the intervals mean ± t(0.975, R − 1)·s/√R (`bootstrap` unused);
// with R = 1 the intervals come from a bootstrap over the base samples, which treats the design's
// points as independent and so is much wider than the real error of a Sobol sequence.
SobolIndices sobol_indices(const SaltelliDesign& d, const std::vector<double>& y, int bootstrap, uint64_t seed);

}  // namespace subsim
