// SPDX-License-Identifier: BSD-3-Clause
// The pieces of a fit that its parts share (not installed API): a trial's samples and their
// mapping to output rows, the free set, the per-sample prediction and residual, the residual
// blocks. One place for each: trial_setup.cc, costs.cc, identifiability.cc, fit.cc.
#pragma once

#include <Eigen/Core>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "fitting/fit.h"
#include "fitting/sensors.h"
#include "model/jets.h"
#include "model/simulator.h"

namespace ceres {
class CostFunction;
}

namespace subsim::fit_detail {

// The Jacobian is formed by simulations with Jets, one chunk of free coefficients per
// simulation. A simulation with Jets of width N costs about 2.3 + 0.53 N double simulations
// (bench_simulate, docs/testing.md): the fewest wide chunks that hold the coefficients are the
// cheapest, while a narrow chunk serves a fit of a few. Widths 12, 8 and 4.
struct JetChunk {
  size_t j0;  // the first coefficient of the chunk
  int width;  // 4, 8 or 12 lanes
};
// The chunks of n coefficients: 12 wide while more than 8 remain, then 8 or 4.
std::vector<JetChunk> jet_plan(size_t n);
// f(std::integral_constant<int, N>{}) for the chunk's width N.
template <typename F>
auto with_jet_width(int width, F&& f) {
  switch (width) {
    case 4:
      return f(std::integral_constant<int, 4>{});
    case 8:
      return f(std::integral_constant<int, 8>{});
    default:
      return f(std::integral_constant<int, 12>{});
  }
}

// A Jet simulation's rows for a fit's Jacobian: a reference valid until the thread's next
// jet_run of that Jet type, or a Trajectory. Over-aligned Jets (a native build's 32-byte
// Jet<12>) are run into a buffer kept per thread: a new one per run got an mmap and munmap every
// time (1200 rows of Jet<12> are 7.2 MB; glibc's dynamic mmap threshold, raised to the size of
// the block freed, stays below the aligned request for the same size), which made the native Jet
// fit 2.5 times slower. Jets of the default alignment get a new buffer per run: malloc recycles
// it, while a buffer held for the thread's life kept that memory from the fit's dense linear
// algebra, which then faulted in fresh pages (bench_fit: 45.5k against 29.7k page faults;
// docs/testing.md).
template <typename J>
decltype(auto) jet_run(const Vehicle& v, const Maneuver& m, const SimSettings& s, const std::vector<J>& coefficients) {
  if constexpr (alignof(J) > alignof(std::max_align_t)) {
    thread_local Trajectory<J> tr;
    simulate_into(tr, v, m, s, coefficients);
    return static_cast<const Trajectory<J>&>(tr);
  } else {
    return simulate(v, m, s, coefficients);  // a Trajectory<J>, freed after its use
  }
}

// One measured value of a fitted channel.
struct Sample {
  size_t row;  // output row of the simulation (0: t = 0)
  Column channel;
  double measured;
  double sigma;
  double t;                                         // s
  const std::array<double, 3>* position = nullptr;  // sensor position, or at the origin
};

// φ and ψ residuals are wrapped to ±180° (logs give angles in [0, 360) or unwrapped).
inline bool is_wrapped(Column c) { return c == cPhi || c == cPsi; }
inline double wrap_difference(double d, Column c) { return is_wrapped(c) ? std::remainder(d, 360.0) : d; }

// Simulation settings, the maneuver (driven by the measured inputs, its start from the log
// where the maneuver does not give it) and the samples of one trial.
struct TrialSetup {
  SimSettings sim;
  Maneuver maneuver;
  std::vector<Sample> samples;
  std::vector<size_t> row_of;  // per data time: its output row, or npos when outside the span
  TrialSummary summary;
};
constexpr size_t kNoRow = static_cast<size_t>(-1);

// Throws InputError naming the trial for samples outside the span (unless s.clip), an input
// channel without samples, a trial without samples.
TrialSetup setup_trial(const FitTrial& t, const FitSettings& s);

// A coefficient set from a free one: dimensional value = x_j · ratio.
struct Follower {
  int id;
  size_t leader;
  double ratio;
};

// The free set: ids, the x → dimensional scales (x_j = c_j / scale_j, so ±1 at a nonzero
// start), the tied coefficients.
struct FreeSet {
  std::vector<int> ids;
  std::vector<double> scale;
  std::vector<Follower> followers;

  // The vehicle's dimensional coefficients with the free (and tied) ones set from x.
  std::vector<double> dimensional(const Vehicle& v, const double* x) const;
  // The same as Jets carrying d c / d x_j for j in [j0, j0 + N).
  template <int N>
  std::vector<ceres::Jet<double, N>> jets(const Vehicle& v, const double* x, size_t j0) const {
    using J = ceres::Jet<double, N>;
    std::vector<J> c = coefficients_as<J>(v);
    for (size_t j = 0; j < ids.size(); ++j) {
      c[ids[j]] = J(x[j] * scale[j]);
      if (j >= j0 && j < j0 + N) c[ids[j]].v[j - j0] = scale[j];
    }
    for (const auto& f : followers) {
      c[f.id] = J(x[f.leader] * f.ratio);
      if (f.leader >= j0 && f.leader < j0 + N) c[f.id].v[f.leader - j0] = f.ratio;
    }
    return c;
  }
};
FreeSet free_set(const Vehicle& v, const FitSettings& s, const std::vector<double>& start_primes);

// The trial's own parameters, in one block: biases, then currents, then initial offsets.
struct TrialExtras {
  std::vector<int> bias_of;     // per sample: the index of its bias, or -1
  std::vector<int> current_of;  // per sample: the index of its current component, or -1
  std::vector<std::string> names;
  size_t n_bias = 0, n_current = 0;
  size_t size(const FitSettings& s) const { return n_bias + n_current + s.initial_offsets.size(); }
};
TrialExtras trial_extras(const TrialSetup& ts, const FitSettings& s);

// A sample's whitened residual (prediction − measured)/σ, from the simulated value y (with
// the trial's linear parameters e applied: bias + current·t), wrapped for angles.
inline double sample_residual(const Sample& smp, double y, double linear) {
  return wrap_difference(y + linear - smp.measured, smp.channel) / smp.sigma;
}

class TrialCost;
// The residual block of one trial; `extras` parameters follow the coefficients.
TrialCost* make_trial_cost(const Vehicle& v, const FitTrial& t, const TrialSetup& ts, const FreeSet& fs,
                           const TrialExtras& ex, const FitSettings& s);
// Residuals of a trial at x (coefficients) and e (its own parameters): robust (what Ceres
// sees) and plain whitened. False when the simulation diverges or is not finite. May throw
// DivergenceError.
bool trial_residuals(const TrialCost& c, const double* x, const double* e, double* robust, double* plain);
size_t trial_extra_count(const TrialCost& c);
int trial_failures(const TrialCost& c);
ceres::CostFunction* as_cost_function(TrialCost* c);
// Central differences by Ceres on the same residuals (benchmarks).
ceres::CostFunction* numeric_trial_cost(TrialCost* c, size_t n, size_t residuals);

// Multiple shooting.
constexpr int kSegState = 13;  // u v w p q r x y z phi theta psi rpm, in output units
extern const Column kSegColumns[kSegState];
class SegmentCost;
SegmentCost* make_segment_cost(const Vehicle& v, Maneuver m, SimSettings sim, std::vector<Sample> samples, FreeSet fs,
                               bool has_start, bool has_next, std::array<double, kSegState> sigma_c, RobustLoss loss);
bool segment_end_state(const SegmentCost& c, const double* x, const double* start, std::array<double, kSegState>& out);
int segment_failures(const SegmentCost& c);
ceres::CostFunction* as_cost_function(SegmentCost* c);
Maneuver shifted(const Maneuver& m, double t0, double len);

// A Gaussian prior on one prime: (x_j·a − mean)/σ with prime = a·x_j.
ceres::CostFunction* prior_cost(size_t n, size_t j, double a, double mean, double sigma);

// Identifiability and covariance from the whitened, scaled Jacobian J (rows: residuals,
// columns: every parameter, the n coefficients first). Fills singular values, condition,
// collinearity, blind directions, suggested drops, combinations; returns the covariance
// (N × N, row major; ∞ where a parameter has a share in a blind direction).
std::vector<double> covariance_from_jacobian(const Eigen::MatrixXd& J, size_t n, const std::vector<std::string>& names,
                                             const std::vector<double>& prime_per_x, FitResult& res);
// The goodness of fit from the data residuals at the estimate.
struct ResidualSeries {
  std::string trial;
  Column channel;
  std::vector<double> r;  // robust whitened residuals, in time order
};
GoodnessOfFit goodness_of_fit(const std::vector<ResidualSeries>& series, const RobustLoss& loss);

}  // namespace subsim::fit_detail
