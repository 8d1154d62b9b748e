// SPDX-License-Identifier: BSD-3-Clause
// Atomic output files: every file subsim writes goes through here. The content is written to
// a temporary file in the same directory, flushed, and renamed over the target, so a reader (or
// an interrupted run) sees either the old file, or none, or the whole new one.
#pragma once

#include <functional>
#include <string>

#include "io/input.h"

namespace subsim {

// An output path that cannot be written (a missing or read-only folder, a directory where a
// file is wanted, an empty name, a full disk): bad input, exit code 2.
class OutputError : public InputError {
 public:
  using InputError::InputError;
};

// Throws OutputError naming the path on any I/O failure (the temporary is removed). A path that
// is a symbolic link is written through: the file it points to is replaced, the link kept.
void write_file_atomic(const std::string& path, const std::string& content);
// The same, with `check` called on the complete temporary file before it replaces the target: a
// check that throws leaves the target as it was and no temporary (`estimate` loads the vehicle
// file it writes before the file is in place).
void write_file_atomic(const std::string& path, const std::string& content,
                       const std::function<void(const std::string& temporary)>& check);

// A temporary file that another program writes (gnuplot's image, renamed into place by the
// caller): removed by the interrupt handler if a signal ends the run before forget_temporary.
// Name it .NAME.tmp.PID.SUFFIX (temporary_name) so that a killed run's is cleaned up later.
void note_temporary(const std::string& path);
void forget_temporary();
std::string temporary_name(const std::string& path, const std::string& suffix);

// Off on every MPI rank but rank 0 (docs/scaling.md): the same run on every rank writes its
// files once. With writes off, write_file_atomic and ReportDir's begin, write and commit do
// nothing (the checks of the output paths still run).
void set_writes_enabled(bool on);
bool writes_enabled();

// Checks, before any work, that `path` can be written as a file: a non-empty name, not a
// directory, in an existing writable folder, and not one of the run's inputs (inputs_read(): an
// output never replaces what the run reads). Throws OutputError.
void check_output_file(const std::string& path);

// A report folder written as a whole. The constructor checks, before any work, that the folder
// can be made (the nearest existing ancestor is a writable folder; an existing target is a
// folder, or a link to one, which is written through) and that replacing it destroys nothing
// (below). begin() creates a temporary sibling folder (.NAME.tmp.PID.XXXXXX) that receives every
// file; commit() writes the marker .subsim-report (the command and the files it wrote) and puts
// the folder in place with one rename, an existing folder being exchanged with it atomically
// (renameat2 RENAME_EXCHANGE) and then removed. Until commit the target is untouched, and after
// a kill at any moment it holds either the old report or the new one, whole, never files of two
// runs. A destroyed uncommitted ReportDir removes its temporary.
//
// What an existing target may be, checked by the constructor and again at commit:
// - never the current folder or one that holds it, and never a folder that is, or holds, an
//   input of the run (inputs_read(): every file the loaders read);
// - an empty folder, or a previous report of the same command (its marker names `command`, and
//   the folder holds only the files the marker lists); anything else only with `force`
//   (`--force`). Refusals throw OutputError naming the folder and what it holds.
class ReportDir {
 public:
  explicit ReportDir(std::string target, std::string command = "report", bool force = false);
  ~ReportDir();
  ReportDir(const ReportDir&) = delete;
  ReportDir& operator=(const ReportDir&) = delete;
  void begin();
  const std::string& dir() const { return tmp_; }  // where to write (after begin)
  std::string file(const std::string& name) const { return tmp_ + "/" + name; }
  void write(const std::string& name, const std::string& content) { write_file_atomic(file(name), content); }
  void commit();
  const std::string& target() const { return target_; }

 private:
  void check_target() const;
  std::string target_, given_, tmp_, command_;
  bool force_ = false;
  bool committed_ = false;
};

// The marker file of a report folder.
extern const char* const kReportMarker;

// Installs SIGINT and SIGTERM handlers that end a child process in progress (gnuplot), remove
// the temporary file of a write in progress and the temporary folder of a report, and then end
// the process as the signal would have (so an interrupted run leaves no temporary). SIGXFSZ is
// ignored: a write past `ulimit -f` fails with EFBIG and is reported as an OutputError.
void remove_temporaries_on_interrupt();

// The child process the signal handler ends first (0: none); set by run_program (process.h).
void set_running_child(int pid);

// Removes the temporaries (.NAME.tmp.PID.*) that dead processes left beside `path` (a killed
// run's; the pid is checked: a live process's temporaries are kept).
void remove_stale_temporaries(const std::string& path);

namespace testing_hooks {
// Called by write_file_atomic after half of the content is written (tests interrupt there).
extern void (*after_partial_write)();
// Called by ReportDir::commit before the rename (tests kill the process there).
extern void (*before_report_commit)();
}  // namespace testing_hooks

}  // namespace subsim
