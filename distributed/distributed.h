// SPDX-License-Identifier: BSD-3-Clause
// Runs spread over MPI ranks (docs/scaling.md): a study's runs, a multistart's starts and a
// prediction's draws are dealt out by index (run i on rank i mod size), each rank computes its
// own with its threads, and the results are gathered to every rank in index order, so that the
// report is the same bytes as a one-process run for any number of ranks and threads. Only rank 0
// writes. Without MPI, or not started by mpirun or srun, there is one rank and every function
// here is the identity.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace subsim::distributed {

// MPI_Init when launched by a process manager (mpirun, srun); a no-op otherwise. Once per process.
void init(int* argc, char*** argv);
void finalize();
// Ends every rank of the job with this exit code (MPI_Abort); exits when there is one rank.
[[noreturn]] void abort(int code);
bool built_with_mpi();

int rank();
int size();
inline bool mine(size_t i) { return static_cast<int>(i % static_cast<size_t>(size())) == rank(); }

// rows[i] is computed on the rank that owns i (mine(i)) and has `width` entries there; afterwards
// every rank holds every row. Rows a rank did not compute are overwritten.
void gather_rows(std::vector<std::vector<double>>& rows, size_t width);
// The same for strings (failure messages): strings[i] from the rank that owns i.
void gather_strings(std::vector<std::string>& strings);

// Every rank's outcome of a phase: "" on success, else the error. Returns "" on every rank when all
// succeeded, else "rank R: message" of the lowest failed rank, on every rank. So a rank that failed
// is reported and no rank waits for it in a later collective.
std::string agree(const std::string& my_error);

// Rank 0 prints on stderr how the n runs of `what` were dealt out, as every rank counted its own
// ("WHAT: N runs over R MPI ranks: n0, n1, ..."); nothing with one rank. Collective.
void report_share(const char* what, size_t n);

// A test hook (tests/mpi): with SUBSIM_FAULT_RANK=R in the environment, rank R throws here
// (SUBSIM_FAULT_RANK=R:crash: it aborts), to check that a failed rank is reported, not waited for.
void fault_point();

}  // namespace subsim::distributed
