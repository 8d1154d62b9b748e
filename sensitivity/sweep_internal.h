// SPDX-License-Identifier: BSD-3-Clause
// Internal to the sensitivity library: what `sensitivity` and `predict` share besides
// parallel_for — the progress line and the Jet sweep that differentiates a maneuver's
// trajectory by chosen parameters, kJetChunk parameters per simulation.
#pragma once

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "model/jets.h"
#include "model/simulator.h"
#include "sensitivity/sampling.h"

namespace subsim::sweep {

constexpr int kJetChunk = 4;  // Jet width: parameters per simulation
using JetChunk = ceres::Jet<double, kJetChunk>;

// A progress line on stderr, at most every 0.2 s and at the end.
class Progress {
 public:
  Progress(bool on, const char* what) : on_(on), what_(what), start_(clock::now()), last_(start_) {}
  void operator()(size_t done, size_t total) {
    if (!on_) return;
    const auto now = clock::now();
    if (done < total && now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    const double el = std::chrono::duration<double>(now - start_).count();
    const double eta = done > 0 ? el * (total - done) / done : 0;
    const int width = 30, fill = static_cast<int>(width * done / std::max<size_t>(total, 1));
    std::fprintf(stderr, "\r%s [%s%s] %zu/%zu runs  %.0f s, %.0f s to go  ", what_, std::string(fill, '#').c_str(),
                 std::string(width - fill, '.').c_str(), done, total, el, eta);
    if (done == total) std::fprintf(stderr, "\n");
  }

 private:
  using clock = std::chrono::steady_clock;
  bool on_;
  const char* what_;
  clock::time_point start_, last_;
};

// Parameter j moves dimensional coefficient id by d per unit of the parameter, for each
// (id, d) of seeds[j] (a tied coefficient moves with its leader).
using JetSeeds = std::vector<std::vector<std::pair<int, double>>>;

// Simulates the maneuver with Jets, kJetChunk parameters per run, in parallel over the chunks;
// take(j, trajectory, slot) reads parameter j's derivatives from the dual part `slot` of the
// chunk's trajectory (called from the workers, once per parameter). Every chunk's trajectory
// must have `rows` rows (the nominal run's).
inline size_t jet_chunks(size_t parameters) { return (parameters + kJetChunk - 1) / kJetChunk; }

template <typename Take>
void jet_sweep(const Vehicle& v, const Maneuver& m, const SimSettings& sim, const JetSeeds& seeds, size_t rows,
               int threads, Take&& take, const std::function<void(size_t)>& progress = {}) {
  const size_t P = seeds.size();
  parallel_for(
      jet_chunks(P), threads,
      [&](size_t ch) {
        std::vector<JetChunk> c = coefficients_as<JetChunk>(v);
        for (size_t j = ch * kJetChunk; j < std::min(P, (ch + 1) * kJetChunk); ++j)
          for (const auto& [id, d] : seeds[j]) c[id].v[j - ch * kJetChunk] = d;
        const auto tr = simulate<JetChunk>(v, m, sim, c);
        if (tr.rows.size() != rows) throw std::logic_error("Jet run has a different number of rows than the nominal");
        for (size_t j = ch * kJetChunk; j < std::min(P, (ch + 1) * kJetChunk); ++j)
          take(j, tr, static_cast<int>(j - ch * kJetChunk));
      },
      progress);
}

}  // namespace subsim::sweep
