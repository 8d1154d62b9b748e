#include "model/atomic_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace subsim {

namespace testing_hooks {
void (*after_partial_write)() = nullptr;
}  // namespace testing_hooks

namespace {

// The temporary file of the write in progress, for the signal handler (a fixed buffer: the
// handler may only call async-signal-safe functions).
char g_temporary[4096];
std::atomic<bool> g_writing{false};

extern "C" void on_interrupt(int sig) {
  if (g_writing.load()) ::unlink(g_temporary);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace

void remove_temporaries_on_interrupt() {
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
}

void write_file_atomic(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string tmpl = (dir / ("." + target.filename().string() + ".tmp.XXXXXX")).string();
  if (tmpl.size() >= sizeof g_temporary) throw std::runtime_error(path + ": path too long");
  std::memcpy(g_temporary, tmpl.c_str(), tmpl.size() + 1);  // the name mkstemp will fill in
  g_writing = true;
  const int fd = ::mkstemp(g_temporary);
  tmpl = g_temporary;
  if (fd < 0) {
    g_writing = false;
    throw std::runtime_error(path + ": cannot create a temporary file in " + dir.string() + ": " +
                             std::strerror(errno));
  }
  auto fail = [&](const char* what) {
    const std::string msg = path + ": " + what + ": " + std::strerror(errno);
    ::close(fd);
    ::unlink(tmpl.c_str());
    g_writing = false;
    throw std::runtime_error(msg);
  };
  // Write in two halves when a test hook is set (it runs in between), else in one piece.
  const size_t half = testing_hooks::after_partial_write ? content.size() / 2 : content.size();
  for (const auto& [from, to] : {std::pair<size_t, size_t>{0, half}, {half, content.size()}}) {
    size_t done = from;
    while (done < to) {
      const ssize_t n = ::write(fd, content.data() + done, to - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        fail("write failed");
      }
      done += static_cast<size_t>(n);
    }
    if (to == half && testing_hooks::after_partial_write) testing_hooks::after_partial_write();
  }
  if (::fsync(fd) != 0) fail("fsync failed");
  if (::close(fd) != 0) {
    ::unlink(tmpl.c_str());
    g_writing = false;
    throw std::runtime_error(path + ": close failed: " + std::strerror(errno));
  }
  ::chmod(tmpl.c_str(), 0644);
  if (std::rename(tmpl.c_str(), path.c_str()) != 0) {
    const std::string msg = path + ": rename failed: " + std::strerror(errno);
    ::unlink(tmpl.c_str());
    g_writing = false;
    throw std::runtime_error(msg);
  }
  g_writing = false;
}

}  // namespace subsim
