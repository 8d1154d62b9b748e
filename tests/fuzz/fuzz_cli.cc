// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the command line's option parsing. The input is argv, one argument per line
// (at most 24, each at most 256 bytes). Each command parses and checks its options and inputs
// (files, shipped names, values, output paths) and stops before its work (subsim_parse_only).
// The exit code must be one of the table's (docs/cli.md) and never 1, an internal error; a
// crash, a sanitizer report or another exception fails. Nothing is written (the commands stop
// before their outputs), and an argument with a `/` or `..` in it is not tried, so that no
// path outside the working folder (a device, say) is read.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

int subsim_main(int argc, char** argv);
extern bool subsim_parse_only;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool ready = [] {
    setenv("SUBSIM_DATASETS", SUBSIM_DATASETS, 1);
    subsim_parse_only = true;
    std::freopen("/dev/null", "w", stdout);
    return true;
  }();
  (void)ready;
  std::vector<std::string> args = {"subsim"};
  std::string cur;
  for (size_t i = 0; i <= size; ++i) {
    if (i == size || data[i] == '\n') {
      if (args.size() > 24 || cur.size() > 256) return 0;
      if (cur.find('/') != std::string::npos || cur.find("..") != std::string::npos) return 0;
      args.push_back(cur);
      cur.clear();
    } else if (data[i] == '\0') {
      return 0;
    } else {
      cur += static_cast<char>(data[i]);
    }
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int code = subsim_main(static_cast<int>(args.size()), argv.data());
  if (code < 0 || code > 5 || code == 1) {
    std::fprintf(stderr, "fuzz_cli: exit code %d (an internal error or not in the table)\n", code);
    std::abort();
  }
  return 0;
}
