// SPDX-License-Identifier: BSD-3-Clause
// Unattended runs that never crash, hang or mislead: each case here once crashed, hung, was
// accepted silently, or failed late or with the wrong exit code. Exit codes: 2 bad input,
// 3 a diverged run, 4 a fit that did not converge, 5 a misfit under --strict.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <fstream>

#include "apps/cli_fixture.h"
#include "io/atomic_file.h"
#include "test_util.h"

using namespace subsim_cli;

namespace {

using subsim::test::kAsan;

class Unattended : public Cli {
 protected:
  std::string shipped(const std::string& rel) { return std::string(SUBSIM_DATASETS) + "/" + rel; }
  void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }
};

// 1. Threads that cannot be created (here: a 300 MB address-space limit) are done without, with
// a warning; the results do not depend on the thread count. (It aborted with exit 134.)
TEST_F(Unattended, ThreadsThatCannotBeCreatedAreDoneWithout) {
  if (kAsan) GTEST_SKIP() << "AddressSanitizer reserves more address space than the limit allows";
  const std::string study =
      "sensitivity --vehicle nps_auv2 --maneuver turning_circle --params YVU,NRU --method sobol "
      "--samples 64 --duration 10 --metrics position_error --no-plots";
  const std::string cmd = "bash -c 'ulimit -v 300000; " + std::string(SUBSIM_BINARY) + " " + study +
                          " --threads 64 --out " + (dir_ / "a").string() + "' >" + (dir_ / "o.txt").string() + " 2>" +
                          (dir_ / "e.txt").string();
  const int st = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 0) << slurp(dir_ / "e.txt");
  EXPECT_NE(slurp(dir_ / "e.txt").find("threads"), std::string::npos) << slurp(dir_ / "e.txt");
  const Result one = run(study + " --threads 1 --out " + (dir_ / "b").string());
  ASSERT_EQ(one.code, 0);
  EXPECT_EQ(slurp(dir_ / "a" / "report.json"), slurp(dir_ / "b" / "report.json"));
  const Result many = run(study + " --threads 10000 --out " + (dir_ / "c").string());
  EXPECT_EQ(many.code, 0) << many.err;
}

// 2 and 8. Durations and rates that are not finite positive numbers, and runs larger than the
// limits, are refused before any work with the numbers asked for (they hung, growing to out of
// memory, or ended in std::bad_alloc).
TEST_F(Unattended, RunSizesAreCheckedBeforeAnyWork) {
  for (const char* d : {"nan", "inf", "1e9", "-3"})
    expect_rejected(std::string("synthesize --vehicle nps_auv2 --maneuver zigzag20 --duration ") + d, {"duration"});
  expect_rejected("simulate --vehicle nps_auv2 --maneuver zigzag20 --duration 1e7",
                  {"40000002 output rows", "--max-rows"});
  expect_rejected("simulate --vehicle nps_auv2 --maneuver zigzag20 --output-dt 1e-6", {"120000002 output rows"});
  const Result big =
      run("simulate --vehicle nps_auv2 --maneuver zigzag20 --output-dt 0.01 --max-rows 100000 --duration 20 --out " +
          (dir_ / "big.csv").string());
  EXPECT_EQ(big.code, 0) << big.err;  // under a raised limit it runs
  expect_rejected(
      "sensitivity --vehicle nps_auv2 --maneuver turning_circle --params YVU,NRU --method sobol --samples 2000000000",
      {"8000000000 runs", "--max-runs"});
}

// 3. A duplicate YAML key is an error naming both lines (the first value won, silently).
TEST_F(Unattended, DuplicateYamlKeyNamesBothLines) {
  const fs::path v = dir_ / "dup.yaml";
  write(v, "extends: " + shipped("vehicles/nps_auv2.yaml") + "\nlength: 5.3\nname: dup\nlength: 50\n");
  expect_rejected("simulate --vehicle " + v.string() + " --maneuver zigzag20",
                  {"dup.yaml:4: length: given twice (lines 2 and 4)"});
}

// 6. Output paths that cannot be written are bad input (exit 2), not internal errors.
TEST_F(Unattended, OutputPathProblemsAreBadInput) {
  const std::string sim = "simulate --vehicle nps_auv2 --maneuver zigzag20 --duration 5 --out ";
  auto code = [&](const std::string& out, const std::string& frag) {
    const Result r = run(sim + out);
    EXPECT_EQ(r.code, 2) << out << ": " << r.err;
    EXPECT_NE(r.err.find(frag), std::string::npos) << r.err;
  };
  code((dir_ / "missing" / "x.csv").string(), "does not exist");
  code("''", "empty");
  fs::create_directories(dir_ / "adir");
  code((dir_ / "adir").string(), "is a folder");
  code("/dev/full", "not a regular file");
  write(dir_ / "afile", "x");
  const Result r = run("verify --vehicle nps_auv2 --maneuver zigzag20 --duration 5 --no-plots --out " +
                       (dir_ / "afile" / "sub").string());
  EXPECT_EQ(r.code, 2) << r.err;
  if (geteuid() != 0) {  // root writes into read-only folders
    fs::create_directories(dir_ / "ro");
    fs::permissions(dir_ / "ro", fs::perms::owner_read | fs::perms::owner_exec);
    code((dir_ / "ro" / "x.csv").string(), "not writable");
    fs::permissions(dir_ / "ro", fs::perms::owner_all);
  }
}

// 6 and 11. A write that fails half-way (a full disk; here a 1 kB file-size limit with SIGXFSZ
// ignored, so that write() fails with EFBIG as it would with ENOSPC) is exit 2 and leaves no
// file, no temporary, and an existing report folder as it was.
TEST_F(Unattended, AFailedWriteLeavesNothingBehind) {
  auto limited = [&](const std::string& args) {
    const std::string cmd = "bash -c \"trap '' XFSZ; ulimit -f 1; exec " + std::string(SUBSIM_BINARY) + " " + args +
                            "\" >" + (dir_ / "o.txt").string() + " 2>" + (dir_ / "e.txt").string();
    const int st = std::system(cmd.c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  };
  EXPECT_EQ(limited("simulate --vehicle nps_auv2 --maneuver zigzag20 --out " + (dir_ / "x.csv").string()), 2);
  EXPECT_NE(slurp(dir_ / "e.txt").find("write failed"), std::string::npos) << slurp(dir_ / "e.txt");
  EXPECT_FALSE(fs::exists(dir_ / "x.csv"));
  const fs::path d = dir_ / "report";
  fs::create_directories(d);
  write(d / "report.json", "{\"old\": true}\n");
  EXPECT_EQ(limited("sensitivity --vehicle nps_auv2 --maneuver turning_circle --params NRU,YVU,NDR,YRU,NVU "
                    "--no-plots --out " +
                    d.string()),
            2);  // its report.json is above 1 kB
  EXPECT_EQ(slurp(d / "report.json"), "{\"old\": true}\n");
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

// 7. sensitivity and fit check --out before computing (a whole study was lost at the end).
TEST_F(Unattended, OutputFolderIsCheckedBeforeTheStudy) {
  write(dir_ / "afile", "x");
  const Result r =
      run("sensitivity --vehicle nps_auv2 --maneuver turning_circle --method sobol --samples 4096 --no-plots --out " +
          (dir_ / "afile" / "study").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("is not a folder"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("sensitivity sobol"), std::string::npos);  // nothing was run
}

// 9. A mapping of 100 000 unknown keys is reported whole (it took O(n²): 30k keys 29.6 s).
TEST_F(Unattended, ManyUnknownKeysAreEachReported) {
  std::string text = "name: many\n";
  for (int i = 0; i < 100000; ++i) text += "k" + std::to_string(i) + ": 1\n";
  write(dir_ / "many.yaml", text);
  const Result r = run("describe --vehicle " + (dir_ / "many.yaml").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("many.yaml:100001: k99999: unknown key"), std::string::npos);
}

// 10. thesis-report and verify leave no folder behind when the run fails.
TEST_F(Unattended, AFailedReportLeavesNoFolder) {
  const Result r =
      run("verify --vehicle nps_auv2 --maneuver heavy_sink --set vehicle.options.passive=false --no-plots --out " +
          (dir_ / "v").string());
  EXPECT_EQ(r.code, 3) << r.err;  // the heavy sink diverges in the unchanged (non-passive) equations
  EXPECT_FALSE(fs::exists(dir_ / "v"));
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".v.tmp"), std::string::npos);
}

// 11 and 12. A report folder is replaced whole: a kill just before the swap leaves the old
// report whole; a successful run leaves only its own files (no stale .dat or .png).
TEST_F(Unattended, ReportFoldersAreReplacedWhole) {
  const fs::path d = dir_ / "report";
  write_previous_report(d, "sensitivity",
                        {{"report.json", "{\"old\": true}\n"}, {"report.md", "old\n"}, {"stale_metric.dat", "old\n"}});
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    subsim::testing_hooks::before_report_commit = [] { std::raise(SIGKILL); };
    subsim::ReportDir rd(d.string(), "sensitivity");
    rd.begin();
    rd.write("report.json", "{\"new\": true}\n");
    rd.write("report.md", "new\n");
    rd.commit();
    _exit(0);
  }
  int st = 0;
  ASSERT_EQ(waitpid(pid, &st, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(st));
  EXPECT_EQ(slurp(d / "report.json"), "{\"old\": true}\n");
  EXPECT_EQ(slurp(d / "report.md"), "old\n");
  EXPECT_TRUE(fs::exists(d / "stale_metric.dat"));
  // The killed run's hidden temporary sibling stays (nothing could remove it); it is not the report.
  int left = 0;
  for (const auto& e : fs::directory_iterator(dir_))
    if (e.path().filename().string().rfind(".report.tmp.", 0) == 0) ++left, fs::remove_all(e.path());
  EXPECT_EQ(left, 1);
  const Result r =
      run("sensitivity --vehicle nps_auv2 --maneuver turning_circle --params NRU --duration 20 --metrics "
          "position_error --no-plots --out " +
          d.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::exists(d / "stale_metric.dat"));
  EXPECT_NE(slurp(d / "report.json").find("\"method\": \"oat\""), std::string::npos);
  EXPECT_NE(slurp(d / "report.md").find("NRU"), std::string::npos);
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

// 13. --out on a symbolic link writes through it: the link stays, its target gets the file.
TEST_F(Unattended, OutputThroughASymlinkKeepsTheLink) {
  write(dir_ / "real.csv", "old\n");
  fs::create_symlink(dir_ / "real.csv", dir_ / "link.csv");
  const Result r =
      run("simulate --vehicle nps_auv2 --maneuver zigzag20 --duration 5 --out " + (dir_ / "link.csv").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.csv"));
  EXPECT_EQ(slurp(dir_ / "real.csv").rfind("t,x,y,z", 0), 0u);
  fs::create_directories(dir_ / "real_dir");
  fs::create_directory_symlink(dir_ / "real_dir", dir_ / "link_dir");
  const Result v =
      run("sensitivity --vehicle nps_auv2 --maneuver turning_circle --params NRU --duration 20 --metrics "
          "position_error --no-plots --out " +
          (dir_ / "link_dir").string());
  ASSERT_EQ(v.code, 0) << v.err;
  EXPECT_TRUE(fs::is_symlink(dir_ / "link_dir"));
  EXPECT_TRUE(fs::exists(dir_ / "real_dir" / "report.json"));
}

// Messages: a cycle of `extends` is named; deep nesting is named; an unknown maneuver name is
// neither a file nor a shipped name, with the nearest ones.
TEST_F(Unattended, MessagesNameWhatIsWrong) {
  write(dir_ / "a.yaml", "extends: b.yaml\nname: a\n");
  write(dir_ / "b.yaml", "extends: a.yaml\n");
  expect_rejected("simulate --vehicle " + (dir_ / "a.yaml").string() + " --maneuver zigzag20",
                  {"`extends` makes a cycle: a.yaml → b.yaml → a.yaml"});
  write(dir_ / "deep.yaml", "name: " + std::string(5000, '[') + std::string(5000, ']') + "\n");
  expect_rejected("simulate --vehicle " + (dir_ / "deep.yaml").string() + " --maneuver zigzag20",
                  {"nested 5000 levels deep"});
  expect_rejected("simulate --vehicle nps_auv2 --maneuver zigzag200",
                  {"`zigzag200`: neither a file nor a shipped maneuver name", "zigzag20", "zigzag10"});
  // An argument holding a Boost.Program_options placeholder (found by fuzz_cli: the parser's
  // message loop never ended). `timeout` turns a regression into a failure, not a hang.
  const std::string loop = "timeout 20 " + std::string(SUBSIM_BINARY) +
                           " fit -%original_token%-vehicle x >/dev/null 2>" + (dir_ / "loop.txt").string();
  const int st = std::system(loop.c_str());
  EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 2) << slurp(dir_ / "loop.txt");
  EXPECT_NE(slurp(dir_ / "loop.txt").find("placeholder"), std::string::npos);
  // A name longer than the file system allows (found by fuzz_cli: an internal error, exit 1).
  const Result r = run("describe --vehicle " + std::string(300, 'a'));
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("neither a file nor a shipped vehicle name"), std::string::npos) << r.err;
}

// The exit codes of docs/cli.md: 3 a diverged run, 4 a fit that did not converge.
TEST_F(Unattended, ExitCodesOfTheTable) {
  EXPECT_EQ(run("simulate --vehicle nps_auv2 --maneuver heavy_sink --set vehicle.options.passive=false --out " +
                out().string())
                .code,
            3);
  const Result r =
      run("fit --vehicle nps_auv2 --trial zigzag20=" + shipped("trials/nps_auv2_zigzag20.csv") +
          " --free YVU,NRU,NDR --set vehicle.coefficients.NRU=-0.03 --sensors ins_dvl_depth --max-iterations 1"
          " --duration 30 --no-plots --out " +
          (dir_ / "f").string());
  EXPECT_EQ(r.code, 4) << r.err;
  EXPECT_NE(slurp(dir_ / "f" / "report.md").find("Did not converge"), std::string::npos);
}

}  // namespace
