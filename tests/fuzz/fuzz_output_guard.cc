// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the output-folder guard (io/atomic_file.h, ReportDir). Each input picks,
// in a scratch tree of folders, files, links and previous reports, the run's inputs, the report
// folder, the command and --force; the report is then written and committed when the guard lets
// it. Whatever the choice: every input is still there with its content; without --force no file
// the user made is lost; the current folder is never replaced.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include "fuzz_common.h"
#include "io/atomic_file.h"

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kUserFiles = {"a/in.csv", "a/b/x.yaml", "u/notes.txt", "c2/keep.txt"};
const std::vector<std::string> kInputs = {"a/in.csv", "a/b/x.yaml",    "la/in.csv",   "lb/x.yaml",
                                          "lf",       "r/report.json", "u/notes.txt", "lr/report.json"};
const std::vector<std::string> kTargets = {"a",  "a/b", "c",   "r",      "s",          "u",       "la",
                                           "lb", "lr",  ".",   "new",    "new/deeper", "a/new",   "dangling",
                                           "c2", "r/",  "./r", "a/../r", "lf",         "a/in.csv"};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void put(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

// The scratch tree, made anew for each input; returns its root (the current folder).
fs::path make_tree() {
  static const fs::path root = subsim::fuzz::scratch(".guard");
  std::error_code ec;
  fs::current_path("/", ec);
  fs::remove_all(root, ec);
  for (const auto& f : kUserFiles) put(root / f, "user data " + f + "\n");
  fs::create_directories(root / "c");
  put(root / "r" / "report.json", "{\"old fit\": 1}\n");
  put(root / "r" / ".subsim-report", "{\"command\": \"fit\", \"files\": [\"report.json\"]}\n");
  put(root / "s" / "report.md", "old study\n");
  put(root / "s" / ".subsim-report", "{\"command\": \"sensitivity\", \"files\": [\"report.md\"]}\n");
  fs::create_directory_symlink(root / "a", root / "la");
  fs::create_directory_symlink(root / "a" / "b", root / "lb");
  fs::create_directory_symlink(root / "r", root / "lr");
  fs::create_symlink(root / "a" / "in.csv", root / "lf");
  fs::create_symlink(root / "nowhere", root / "dangling");
  fs::current_path(root);
  return root;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using subsim::fuzz::check;
  if (size < 4) return 0;
  // libFuzzer's own paths are relative to where it started: back there after each input.
  static const fs::path started = fs::current_path();
  struct Back {
    ~Back() {
      std::error_code ec;
      fs::current_path(started, ec);
    }
  } back;
  const fs::path root = make_tree();
  std::vector<std::string> inputs;
  for (size_t k = 4; k < size && k < 7; ++k) inputs.push_back(kInputs[data[k] % kInputs.size()]);
  const std::string target = kTargets[data[0] % kTargets.size()];
  const std::string command = data[1] % 2 ? "fit" : "sensitivity";
  const bool force = data[2] % 2;
  std::map<std::string, std::string> before;
  for (const auto& f : kUserFiles) before[f] = slurp(root / f);
  std::map<std::string, std::string> input_text;
  for (const auto& in : inputs) input_text[in] = slurp(root / in);
  subsim::forget_inputs();
  for (const auto& in : inputs) subsim::note_input(in);
  bool written = false;
  subsim::fuzz::expect_clean([&] {  // an OutputError is an InputError: a refusal
    subsim::ReportDir rd(target, command, force);
    rd.begin();
    rd.write("report.json", "{\"new\": 1}\n");
    if (data[3] % 2) rd.write("extra.dat", "1 2\n");
    rd.commit();
    written = true;
  });
  check(fs::exists(root) && fs::equivalent(fs::current_path(), root), "the current folder is still there");
  for (const auto& [in, text] : input_text)
    check(fs::exists(root / in) && slurp(root / in) == text, "every input is intact");
  if (!force)
    for (const auto& [f, text] : before)
      check(fs::exists(root / f) && slurp(root / f) == text, "without --force no user file is lost");
  if (written) check(slurp(fs::path(target) / "report.json") == "{\"new\": 1}\n", "a committed report is in place");
  return 0;
}
