// SPDX-License-Identifier: BSD-3-Clause
// The fixture of the command-line tests: runs the `subsim` binary in a fresh folder per test,
// captures its exit code, stdout and stderr, and checks bad inputs (exit code, message, no
// output file left behind).
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "test_util.h"

namespace fs = std::filesystem;

namespace subsim_cli {

struct Result {
  int code;
  std::string out, err;
};

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A previous report of `command` in folder d, as subsim leaves one: its files and the marker
// that lists them (a folder subsim may replace).
inline void write_previous_report(const fs::path& d, const std::string& command,
                                  std::initializer_list<std::pair<std::string, std::string>> files) {
  fs::create_directories(d);
  std::string list;
  for (const auto& [name, text] : files) {
    std::ofstream(d / name) << text;
    list += (list.empty() ? "\"" : ", \"") + name + "\"";
  }
  std::ofstream(d / ".subsim-report") << "{\"command\": \"" << command << "\", \"files\": [" << list << "]}\n";
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("subsim_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Result run(const std::string& args) {
    const fs::path o = dir_ / "stdout.txt", e = dir_ / "stderr.txt";
    const std::string cmd = std::string(SUBSIM_BINARY) + " " + args + " >" + o.string() + " 2>" + e.string();
    const int st = std::system(cmd.c_str());
    return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(o), slurp(e)};
  }
  std::string data(const std::string& n) { return subsim::test::data_path(n); }
  fs::path out() { return dir_ / "out.csv"; }

  // A bad input: exit 2, every expected fragment in stderr, no output file.
  void expect_rejected(const std::string& args, std::initializer_list<std::string> fragments, int code = 2) {
    const Result r = run(args + " --out " + out().string());
    EXPECT_EQ(r.code, code) << r.err;
    for (const auto& f : fragments)
      EXPECT_NE(r.err.find(f), std::string::npos) << "missing `" << f << "` in:\n" << r.err;
    EXPECT_FALSE(fs::exists(out())) << "an output file was left behind";
    for (const auto& e : fs::directory_iterator(dir_))
      EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }

  fs::path dir_;
};

}  // namespace subsim_cli
