// SPDX-License-Identifier: BSD-3-Clause
#include "distributed/distributed.h"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#ifdef SUBSIM_WITH_MPI
#include <mpi.h>
#endif

namespace subsim::distributed {
namespace {
int g_rank = 0, g_size = 1;
bool g_initialised = false;

// Started by a process manager: Open MPI's mpirun, PMIx (srun), Hydra (MPICH), Slurm's PMI.
bool launched() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(v)) return true;
  return false;
}
}  // namespace

bool built_with_mpi() {
#ifdef SUBSIM_WITH_MPI
  return true;
#else
  return false;
#endif
}

void init(int* argc, char*** argv) {
#ifdef SUBSIM_WITH_MPI
  if (g_initialised || !launched()) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);  // MPI calls from the main thread only
  g_initialised = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
#else
  (void)argc, (void)argv;
#endif
}

void finalize() {
#ifdef SUBSIM_WITH_MPI
  if (g_initialised) {
    MPI_Finalize();
    g_initialised = false;
  }
#endif
}

void report_share(const char* what, size_t n) {
  if (g_size == 1) return;
  size_t own = 0;
  for (size_t i = 0; i < n; ++i) own += mine(i) ? 1 : 0;
  std::vector<std::vector<double>> counts(static_cast<size_t>(g_size));
  counts[static_cast<size_t>(g_rank)] = {static_cast<double>(own)};
  gather_rows(counts, 1);
  if (g_rank != 0) return;
  std::string line =
      std::string(what) + ": " + std::to_string(n) + " runs over " + std::to_string(g_size) + " MPI ranks:";
  for (int r = 0; r < g_size; ++r)
    line += (r ? ", " : " ") + std::to_string(static_cast<long long>(counts[static_cast<size_t>(r)][0]));
  std::fprintf(stderr, "%s\n", line.c_str());
}

void fault_point() {
  const char* f = std::getenv("SUBSIM_FAULT_RANK");
  if (!f || g_size == 1) return;
  const std::string s = f;
  if (std::atoi(s.c_str()) != g_rank) return;
  if (s.find(":crash") != std::string::npos) std::abort();
  throw std::runtime_error("injected fault (SUBSIM_FAULT_RANK)");
}

void abort(int code) {
#ifdef SUBSIM_WITH_MPI
  if (g_initialised) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

int rank() { return g_rank; }
int size() { return g_size; }

#ifdef SUBSIM_WITH_MPI
namespace {
// Every rank's buffer, concatenated in rank order.
template <typename T>
std::vector<T> allgather(const std::vector<T>& mine, MPI_Datatype type, std::vector<int>* counts_out) {
  int n = static_cast<int>(mine.size());
  std::vector<int> counts(g_size), displs(g_size);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
  int total = 0;
  for (int r = 0; r < g_size; ++r) displs[r] = total, total += counts[r];
  std::vector<T> all(static_cast<size_t>(total));
  MPI_Allgatherv(mine.data(), n, type, all.data(), counts.data(), displs.data(), type, MPI_COMM_WORLD);
  if (counts_out) *counts_out = counts;
  return all;
}
}  // namespace
#endif

void gather_rows(std::vector<std::vector<double>>& rows, size_t width) {
#ifdef SUBSIM_WITH_MPI
  if (g_size == 1) return;
  std::vector<double> mine_flat;
  for (size_t i = 0; i < rows.size(); ++i)
    if (mine(i)) {
      rows[i].resize(width, 0.0);
      mine_flat.insert(mine_flat.end(), rows[i].begin(), rows[i].end());
    }
  const std::vector<double> all = allgather(mine_flat, MPI_DOUBLE, nullptr);
  // Rank r's rows are i = r, r + size, ... in that order, `width` values each.
  size_t at = 0;
  for (int r = 0; r < g_size; ++r)
    for (size_t i = static_cast<size_t>(r); i < rows.size(); i += static_cast<size_t>(g_size)) {
      rows[i].assign(all.begin() + static_cast<std::ptrdiff_t>(at),
                     all.begin() + static_cast<std::ptrdiff_t>(at + width));
      at += width;
    }
#else
  (void)rows, (void)width;
#endif
}

void gather_strings(std::vector<std::string>& strings) {
#ifdef SUBSIM_WITH_MPI
  if (g_size == 1) return;
  std::vector<int> lengths;
  std::vector<char> chars;
  for (size_t i = 0; i < strings.size(); ++i)
    if (mine(i)) {
      lengths.push_back(static_cast<int>(strings[i].size()));
      chars.insert(chars.end(), strings[i].begin(), strings[i].end());
    }
  const std::vector<int> all_lengths = allgather(lengths, MPI_INT, nullptr);
  const std::vector<char> all_chars = allgather(chars, MPI_CHAR, nullptr);
  size_t li = 0, ci = 0;
  for (int r = 0; r < g_size; ++r)
    for (size_t i = static_cast<size_t>(r); i < strings.size(); i += static_cast<size_t>(g_size)) {
      const size_t len = static_cast<size_t>(all_lengths[li++]);
      strings[i].assign(all_chars.begin() + static_cast<std::ptrdiff_t>(ci),
                        all_chars.begin() + static_cast<std::ptrdiff_t>(ci + len));
      ci += len;
    }
#else
  (void)strings;
#endif
}

std::string agree(const std::string& my_error) {
#ifdef SUBSIM_WITH_MPI
  if (g_size == 1) return my_error;
  std::vector<std::string> errors(static_cast<size_t>(g_size));
  errors[static_cast<size_t>(g_rank)] = my_error;  // index r belongs to rank r
  gather_strings(errors);
  for (int r = 0; r < g_size; ++r)
    if (!errors[static_cast<size_t>(r)].empty())
      return "rank " + std::to_string(r) + ": " + errors[static_cast<size_t>(r)];
  return std::string();
#else
  return my_error;
#endif
}

}  // namespace subsim::distributed
