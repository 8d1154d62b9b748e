// SPDX-License-Identifier: BSD-3-Clause
#include "io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

namespace subsim {

namespace testing_hooks {
void (*after_partial_write)() = nullptr;
void (*before_report_commit)() = nullptr;
}  // namespace testing_hooks

namespace {

// The temporary file of the write in progress, the temporary folder of the report in progress
// and the child process running, for the signal handler (fixed buffers: the handler may only
// call async-signal-safe functions).
char g_temporary[4096];
std::atomic<bool> g_writing{false};
char g_report_tmp[4096];
std::atomic<bool> g_report_active{false};
char g_other_tmp[4096];
std::atomic<bool> g_other_active{false};
std::atomic<int> g_child{0};

// Removes a folder of files (a report's temporary: subsim and gnuplot write only files there)
// with system calls alone.
void remove_flat_folder(const char* dir) {
  const int fd = ::open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    alignas(8) char buf[8192];
    while (true) {
      const long n = ::syscall(SYS_getdents64, fd, buf, sizeof buf);
      if (n <= 0) break;
      for (long off = 0; off < n;) {
        struct Entry {
          std::uint64_t ino;
          std::int64_t off;
          unsigned short reclen;
          unsigned char type;
          char name[1];
        };
        const auto* e = reinterpret_cast<const Entry*>(buf + off);
        const char* nm = e->name;
        if (!(nm[0] == '.' && (nm[1] == 0 || (nm[1] == '.' && nm[2] == 0))))
          if (::unlinkat(fd, nm, 0) != 0) ::unlinkat(fd, nm, AT_REMOVEDIR);
        off += e->reclen;
      }
    }
    ::close(fd);
  }
  ::rmdir(dir);
}

extern "C" void on_interrupt(int sig) {
  if (const int c = g_child.load(); c > 0) {
    ::kill(c, SIGTERM);
    ::waitpid(c, nullptr, 0);
  }
  if (g_writing.load()) ::unlink(g_temporary);
  if (g_report_active.load()) remove_flat_folder(g_report_tmp);
  if (g_other_active.load()) ::unlink(g_other_tmp);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace

void remove_temporaries_on_interrupt() {
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  std::signal(SIGXFSZ, SIG_IGN);
}

void set_running_child(int pid) { g_child.store(pid); }

void note_temporary(const std::string& path) {
  if (path.size() >= sizeof g_other_tmp) return;
  g_other_active = false;
  std::memcpy(g_other_tmp, path.c_str(), path.size() + 1);
  g_other_active = true;
}

void forget_temporary() { g_other_active = false; }

const char* const kReportMarker = ".subsim-report";

namespace {

namespace fs = std::filesystem;

// The path a link points to (followed through every link), or the path itself.
fs::path through_links(const fs::path& p) {
  fs::path q = p;
  for (int i = 0; i < 40; ++i) {
    std::error_code ec;
    if (!fs::is_symlink(q, ec)) return q;
    const fs::path to = fs::read_symlink(q, ec);
    if (ec) return q;
    q = to.is_absolute() ? to : q.parent_path() / to;
  }
  throw OutputError({p.string() + ": too many levels of symbolic links"});
}

std::string errno_text() { return std::strerror(errno); }

std::string canonical_text(const fs::path& p) {
  std::error_code ec;
  const fs::path c = fs::weakly_canonical(fs::absolute(p, ec), ec);
  return (ec ? fs::absolute(p).lexically_normal() : c).string();
}

// True when `inner` is `outer` or lies below it (canonical paths).
bool is_within(const std::string& inner, const std::string& outer) {
  if (inner == outer) return true;
  const std::string o = outer.back() == '/' ? outer : outer + "/";
  return inner.rfind(o, 0) == 0;
}

// ".NAME.tmp.PID." : the prefix of this process's temporaries beside NAME.
std::string temporary_prefix(const std::string& name) {
  return "." + name + ".tmp." + std::to_string(::getpid()) + ".";
}

}  // namespace

void remove_stale_temporaries(const std::string& path) {
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  const std::string head = "." + p.filename().string() + ".tmp.";
  std::error_code ec;
  fs::directory_iterator it(dir, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (n.rfind(head, 0) != 0) continue;
    const size_t a = head.size(), b = n.find('.', a);
    if (b == std::string::npos || b == a || n.find_first_not_of("0123456789", a) != b || b - a > 9) continue;
    const long pid = std::stol(n.substr(a, b - a));
    if (pid <= 0 || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH)
      continue;  // alive (or not ours to judge)
    std::error_code rm;
    fs::remove_all(it->path(), rm);
  }
}

void check_output_file(const std::string& path) {
  if (path.empty()) throw OutputError({"--out: expected a file name, got an empty string"});
  const fs::path target = through_links(path);
  std::error_code ec;
  if (fs::is_directory(target, ec)) throw OutputError({path + ": is a folder; expected a file name"});
  if (fs::exists(target, ec) && !fs::is_regular_file(target, ec))
    throw OutputError(
        {path + ": exists and is not a regular file (a device, a pipe or a socket); expected a file name"});
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) throw OutputError({path + ": the folder " + dir.string() + " does not exist"});
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw OutputError({path + ": the folder " + dir.string() + " is not writable"});
  if (fs::exists(target, ec))
    for (const auto& in : inputs_read())
      if (fs::equivalent(target, in, ec))
        throw OutputError({path + ": is " + in +
                           ", an input of this run; subsim never writes over what it reads "
                           "(choose another output file)"});
}

namespace {
bool g_writes = true;
}  // namespace

void set_writes_enabled(bool on) { g_writes = on; }
bool writes_enabled() { return g_writes; }

std::string temporary_name(const std::string& path, const std::string& suffix) {
  const fs::path p(path);
  return (p.parent_path() / (temporary_prefix(p.filename().string()) + suffix)).string();
}

void write_file_atomic(const std::string& path, const std::string& content) {
  write_file_atomic(path, content, nullptr);
}

void write_file_atomic(const std::string& path_in, const std::string& content,
                       const std::function<void(const std::string& temporary)>& check) {
  if (!g_writes) return;
  if (path_in.empty()) throw OutputError({"--out: expected a file name, got an empty string"});
  const std::string path = through_links(path_in).string();
  const fs::path target(path);
  {
    std::error_code ec;
    if (fs::is_directory(target, ec)) throw OutputError({path_in + ": is a folder; expected a file name"});
    if (fs::exists(target, ec) && !fs::is_regular_file(target, ec))
      throw OutputError(
          {path_in + ": exists and is not a regular file (a device, a pipe or a socket); expected a file name"});
  }
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  // A report's own temporary folder is fresh (mkdtemp): no dead process left anything there.
  if (!(g_report_active.load() && dir == fs::path(g_report_tmp))) remove_stale_temporaries(path);
  std::string tmpl = (dir / (temporary_prefix(target.filename().string()) + "XXXXXX")).string();
  if (tmpl.size() >= sizeof g_temporary) throw OutputError({path + ": path too long"});
  std::memcpy(g_temporary, tmpl.c_str(), tmpl.size() + 1);  // the name mkstemp will fill in
  g_writing = true;
  const int fd = ::mkstemp(g_temporary);
  tmpl = g_temporary;
  if (fd < 0) {
    g_writing = false;
    throw OutputError({path + ": cannot create a file in " + dir.string() + ": " + errno_text()});
  }
  auto fail = [&](const char* what) {
    const std::string msg = path + ": " + what + ": " + errno_text();
    ::close(fd);
    ::unlink(tmpl.c_str());
    g_writing = false;
    throw OutputError({msg});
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
    throw OutputError({path + ": close failed: " + errno_text()});
  }
  ::chmod(tmpl.c_str(), 0644);
  if (check) {
    try {
      check(tmpl);
    } catch (...) {
      ::unlink(tmpl.c_str());
      g_writing = false;
      throw;
    }
  }
  if (std::rename(tmpl.c_str(), path.c_str()) != 0) {
    const std::string msg = path + ": rename failed: " + errno_text();
    ::unlink(tmpl.c_str());
    g_writing = false;
    throw OutputError({msg});
  }
  g_writing = false;
}

ReportDir::ReportDir(std::string target, std::string command, bool force)
    : command_(std::move(command)), force_(force) {
  if (target.empty()) throw OutputError({"--out: expected a folder name, got an empty string"});
  while (target.size() > 1 && target.back() == '/') target.pop_back();
  given_ = target;
  target_ = through_links(target).string();
  std::error_code ec;
  if (fs::exists(target_, ec) && !fs::is_directory(target_, ec))
    throw OutputError({target + ": exists and is not a folder"});
  // The nearest existing ancestor must be a folder we can write in (the parents are made at
  // the end, so that a failed run leaves nothing behind).
  fs::path a = fs::absolute(target_).parent_path();
  while (!a.empty() && !fs::exists(a, ec)) a = a.parent_path();
  if (!fs::is_directory(a, ec)) throw OutputError({target + ": " + a.string() + " is not a folder"});
  if (::access(a.c_str(), W_OK | X_OK) != 0)
    throw OutputError({target + ": the folder " + a.string() + " is not writable"});
  check_target();
}

void ReportDir::check_target() const {
  const std::string& shown = given_;
  const std::string t = canonical_text(target_);
  std::error_code ec;
  const std::string cwd = canonical_text(fs::current_path(ec));
  if (is_within(cwd, t) || fs::absolute(target_).filename() == "..")
    throw OutputError({shown + ": is the current folder or holds it; a report folder is replaced whole, so --out "
                               "must name a folder of its own (e.g. --out report)"});
  for (const auto& in : inputs_read())
    if (is_within(canonical_text(in), t))
      throw OutputError({shown + ": holds " + in +
                         ", an input of this run; a report folder is replaced whole, so it "
                         "may not hold what the run reads (choose another --out)"});
  if (!fs::is_directory(target_, ec)) return;
  std::vector<std::string> held;
  for (fs::directory_iterator it(target_, ec), end; !ec && it != end; it.increment(ec))
    held.push_back(it->path().filename().string());
  if (ec) throw OutputError({shown + ": cannot list the folder: " + ec.message()});
  if (held.empty() || force_) return;
  std::sort(held.begin(), held.end());
  const std::string how =
      "; subsim replaces a report folder whole and never deletes a folder that is not its own "
      "report: choose a new --out, move this folder away, or give --force to replace it";
  std::string marker_text;
  try {  // read, not noted as an input (it is the old report's, about to be replaced)
    const std::string m = (fs::path(target_) / kReportMarker).string();
    require_regular_file(m);
    std::ifstream in(m, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    marker_text = ss.str();
  } catch (const InputError&) {
    throw OutputError({shown + ": the folder exists and is not a subsim report (it has no " +
                       std::string(kReportMarker) + " marker; it holds " + held.front() +
                       (held.size() > 1 ? " and " + std::to_string(held.size() - 1) + " more" : "") + ")" + how});
  }
  std::string cmd;
  std::set<std::string> listed;
  try {
    const auto j = nlohmann::json::parse(marker_text);
    cmd = j.at("command").get<std::string>();
    for (const auto& f : j.at("files")) listed.insert(f.get<std::string>());
  } catch (const std::exception&) {
    throw OutputError({shown + "/" + kReportMarker + ": not a subsim report marker" + how});
  }
  if (cmd != command_)
    throw OutputError(
        {shown + ": holds a previous `subsim " + cmd + "` report, not a `subsim " + command_ + "` one" + how});
  for (const auto& h : held)
    if (h != kReportMarker && !listed.count(h))
      throw OutputError(
          {shown + ": holds " + h + ", which the previous `subsim " + cmd + "` report did not write" + how});
}

ReportDir::~ReportDir() {
  if (!committed_ && !tmp_.empty()) {
    g_report_active = false;
    std::error_code ec;
    fs::remove_all(tmp_, ec);
  }
}

void ReportDir::begin() {
  if (!g_writes) return;
  const fs::path t(target_);
  std::error_code ec;
  fs::create_directories(fs::absolute(t).parent_path(), ec);
  if (ec) throw OutputError({target_ + ": cannot create its parent folder: " + ec.message()});
  remove_stale_temporaries(fs::absolute(t).string());
  std::string tmpl = (fs::absolute(t).parent_path() / (temporary_prefix(t.filename().string()) + "XXXXXX")).string();
  if (tmpl.size() >= sizeof g_report_tmp) throw OutputError({target_ + ": path too long"});
  if (!::mkdtemp(tmpl.data())) throw OutputError({target_ + ": cannot create a folder beside it: " + errno_text()});
  tmp_ = tmpl;
  std::memcpy(g_report_tmp, tmp_.c_str(), tmp_.size() + 1);
  g_report_active = true;
  ::chmod(tmp_.c_str(), 0755);
}

void ReportDir::commit() {
  if (!g_writes) return;
  if (tmp_.empty()) begin();
  check_target();  // again: the folder may have changed while the run worked
  {
    nlohmann::ordered_json m;
    m["command"] = command_;
    std::vector<std::string> files;
    std::error_code ec;
    for (fs::directory_iterator it(tmp_, ec), end; !ec && it != end; it.increment(ec))
      files.push_back(it->path().filename().string());
    std::sort(files.begin(), files.end());
    m["files"] = files;
    write(kReportMarker, m.dump(2) + "\n");
  }
  if (testing_hooks::before_report_commit) testing_hooks::before_report_commit();
  std::error_code ec;
  if (!fs::exists(target_, ec)) {
    if (std::rename(tmp_.c_str(), target_.c_str()) != 0)
      throw OutputError({target_ + ": rename failed: " + errno_text()});
  } else if (::renameat2(AT_FDCWD, tmp_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(tmp_, ec);  // now the old report
  } else {
    // A file system without the exchange: move the old one aside, then the new one in.
    std::string old = tmp_ + ".old";
    if (std::rename(target_.c_str(), old.c_str()) != 0 || std::rename(tmp_.c_str(), target_.c_str()) != 0)
      throw OutputError({target_ + ": cannot replace the folder: " + errno_text()});
    fs::remove_all(old, ec);
  }
  g_report_active = false;
  committed_ = true;
}

}  // namespace subsim
