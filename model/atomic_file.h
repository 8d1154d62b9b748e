// Atomic output files: every file subsim writes goes through here. The content is written to
// a temporary file in the same directory, flushed, and renamed over the target, so a reader (or
// an interrupted run) sees either the old file, or none, or the whole new one.
#pragma once

#include <string>

namespace subsim {

// Throws std::runtime_error naming the path on any I/O failure (the temporary is removed).
void write_file_atomic(const std::string& path, const std::string& content);

}  // namespace subsim
