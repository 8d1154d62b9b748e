// SPDX-License-Identifier: BSD-3-Clause
#include "reports/process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "io/atomic_file.h"

extern char** environ;

namespace subsim {

ProgramRun run_program(const std::vector<std::string>& args, const std::string& cwd, const std::string& input) {
  ProgramRun r;
  if (args.empty()) {
    r.error = "no program named";
    return r;
  }
  int in_pipe[2] = {-1, -1}, err_pipe[2] = {-1, -1};
  if (::pipe2(err_pipe, O_CLOEXEC) != 0 || (!input.empty() && ::pipe2(in_pipe, O_CLOEXEC) != 0)) {
    r.error = std::string("cannot make a pipe: ") + std::strerror(errno);
    for (int fd : {in_pipe[0], in_pipe[1], err_pipe[0], err_pipe[1]})
      if (fd >= 0) ::close(fd);
    return r;
  }
  // The program's file: the first executable argv[0] on PATH, found before the fork (the child
  // of a threaded process may only make system calls until it runs the program).
  std::string exe = args[0];
  if (exe.find('/') == std::string::npos) {
    exe.clear();
    const char* path = std::getenv("PATH");
    std::string dirs = path ? path : "/usr/bin:/bin";
    for (size_t a = 0; a <= dirs.size();) {
      size_t b = dirs.find(':', a);
      if (b == std::string::npos) b = dirs.size();
      const std::string d = b > a ? dirs.substr(a, b - a) : ".";
      const std::string cand = d + "/" + args[0];
      struct stat st {};
      if (::stat(cand.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(cand.c_str(), X_OK) == 0) {
        exe = cand;
        break;
      }
      a = b + 1;
    }
  }
  auto close_all = [&] {
    for (int fd : {in_pipe[0], in_pipe[1], err_pipe[0], err_pipe[1]})
      if (fd >= 0) ::close(fd);
  };
  if (exe.empty()) {
    r.error = args[0] + ": not found";
    close_all();
    return r;
  }
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const int devnull = ::open("/dev/null", O_RDWR | O_CLOEXEC);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    r.error = std::string("cannot start ") + args[0] + ": " + std::strerror(errno);
    close_all();
    if (devnull >= 0) ::close(devnull);
    return r;
  }
  if (pid == 0) {                        // the child: system calls only, then the program
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // it ends with this process, even a killed one
    if (::getppid() != parent) ::_exit(127);
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    for (int sg : {SIGINT, SIGTERM, SIGPIPE, SIGXFSZ}) ::sigaction(sg, &dfl, nullptr);
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    if (::dup2(in_pipe[0] >= 0 ? in_pipe[0] : devnull, 0) < 0 || ::dup2(devnull, 1) < 0 || ::dup2(err_pipe[1], 2) < 0)
      ::_exit(127);
    if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) ::_exit(126);
    ::execve(exe.c_str(), argv.data(), environ);
    ::_exit(127);
  }
  if (devnull >= 0) ::close(devnull);
  ::close(err_pipe[1]);
  if (in_pipe[0] >= 0) ::close(in_pipe[0]);
  set_running_child(pid);
  r.started = true;
  // Feed the input and read standard error together (either may fill its pipe first).
  size_t fed = 0;
  if (in_pipe[1] >= 0) ::fcntl(in_pipe[1], F_SETFL, O_NONBLOCK);
  while (true) {
    pollfd fds[2];
    int n = 0;
    fds[n++] = {err_pipe[0], POLLIN, 0};
    if (in_pipe[1] >= 0) fds[n++] = {in_pipe[1], POLLOUT, 0};
    if (::poll(fds, n, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (n == 2 && (fds[1].revents & (POLLOUT | POLLERR | POLLHUP))) {
      const ssize_t w = (fds[1].revents & POLLOUT) ? ::write(in_pipe[1], input.data() + fed, input.size() - fed) : -1;
      if (w > 0) fed += static_cast<size_t>(w);
      if (w < 0 && errno != EAGAIN && errno != EINTR) fed = input.size();  // the program stopped reading
      if (fed == input.size()) {
        ::close(in_pipe[1]);
        in_pipe[1] = -1;
      }
    }
    if (fds[0].revents & (POLLIN | POLLHUP | POLLERR)) {
      char buf[4096];
      const ssize_t k = ::read(err_pipe[0], buf, sizeof buf);
      if (k > 0) {
        r.error.append(buf, static_cast<size_t>(k));
        if (r.error.size() > 4096) r.error.erase(0, r.error.size() - 4096);
      } else if (k == 0 || (errno != EINTR && errno != EAGAIN)) {
        break;  // the program closed its standard error: it is ending
      }
    }
  }
  if (in_pipe[1] >= 0) ::close(in_pipe[1]);
  ::close(err_pipe[0]);
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  set_running_child(0);
  r.exit_code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::optional<std::string> run_gnuplot_script(const std::string& cwd, const std::string& script,
                                              const std::string& text) {
  std::vector<std::string> argv = {"gnuplot"};
  if (!script.empty()) argv.push_back(script);
  const ProgramRun r = run_program(argv, cwd, script.empty() ? text : "");
  if (!r.started) return "gnuplot not found (Debian: gnuplot-nox)";
  if (r.exit_code == 0) return std::nullopt;
  // Its last three lines say what went wrong (gnuplot names the script's line).
  std::string why = r.error;
  while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
  size_t from = why.size();
  for (int lines = 0; lines < 3 && from != std::string::npos && from > 0; ++lines) from = why.rfind('\n', from - 1);
  if (from != std::string::npos && from < why.size()) why = why.substr(from + 1);
  return "gnuplot failed" + (why.empty() ? std::string() : ": " + why);
}

}  // namespace subsim
