// SPDX-License-Identifier: BSD-3-Clause
// Running another program (gnuplot) without a shell: the program is looked up on PATH and
// started with an argument vector (fork and execve; it ends when this process does, killed or not), in a folder of its
// own choosing, so that no name, path or title is ever read as shell syntax (docs/cli.md, "What subsim never does").
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace subsim {

struct ProgramRun {
  bool started = false;  // false: the program was not found or could not be started
  int exit_code = -1;    // its exit code; -1 when it was ended by a signal
  std::string error;     // its standard error (the last 4 KiB), or why it did not start
};

// Runs argv[0] (looked up on PATH) with argv, in folder `cwd` (empty: this process's), its
// standard input `input` (through a pipe; empty: /dev/null), its standard output discarded.
// While it runs, an interrupt of this process ends it first (atomic_file.h); a signal that
// ends this process ends the run with it.
ProgramRun run_program(const std::vector<std::string>& argv, const std::string& cwd, const std::string& input = "");

// Draws `script` (a file name in `cwd`, or empty with the script text given as `text`) with
// gnuplot. Returns nullopt when it drew, else what to tell the user: gnuplot missing (Debian:
// gnuplot-nox) or its error.
std::optional<std::string> run_gnuplot_script(const std::string& cwd, const std::string& script,
                                              const std::string& text = "");

}  // namespace subsim
