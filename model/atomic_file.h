// Atomic output files: every file subsim writes goes through here. The content is written to
// a temporary file in the same directory, flushed, and renamed over the target, so a reader (or
// an interrupted run) sees either the old file, or none, or the whole new one.
#pragma once

#include <string>

namespace subsim {

// Throws std::runtime_error naming the path on any I/O failure (the temporary is removed).
void write_file_atomic(const std::string& path, const std::string& content);

// Installs SIGINT and SIGTERM handlers that remove the temporary file of a write in progress and
// then end the process as the signal would have (so an interrupted run leaves no temporary).
void remove_temporaries_on_interrupt();

namespace testing_hooks {
// Called by write_file_atomic after half of the content is written (tests interrupt there).
extern void (*after_partial_write)();
}  // namespace testing_hooks

}  // namespace subsim
