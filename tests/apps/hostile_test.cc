// SPDX-License-Identifier: BSD-3-Clause
// A hostile or careless user: names and paths that try to run commands, outputs that would
// destroy inputs, interrupts at the worst moment, bytes that are not text, files that are not
// files, arguments that mean nothing. Each case here once ran a command, lost data, hung,
// crashed or was accepted silently (docs/cli.md, "What subsim never does").
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "apps/cli_fixture.h"
#include "io/atomic_file.h"
#include "reports/plot.h"
#include "reports/process.h"
#include "test_util.h"

using namespace subsim_cli;

namespace {

using subsim::test::kAsan;

bool have_gnuplot() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

class Hostile : public Cli {
 protected:
  std::string shipped(const std::string& rel) { return std::string(SUBSIM_DATASETS) + "/" + rel; }
  void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

  // Runs subsim with exactly these arguments (no shell between), in `cwd` (default: the test's
  // folder), with extra environment entries; stdout and stderr captured; killed after 60 s.
  Result exec(const std::vector<std::string>& args, const std::map<std::string, std::string>& env = {},
              const fs::path& cwd = {}) {
    const fs::path o = dir_ / "exec_out.txt", e = dir_ / "exec_err.txt";
    const pid_t pid = fork();
    if (pid == 0) {
      if (chdir((cwd.empty() ? dir_ : cwd).c_str()) != 0) _exit(126);
      for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
      const int fo = open(o.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644),
                fe = open(e.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fo, 1), dup2(fe, 2);
      alarm(60);
      std::vector<char*> argv = {const_cast<char*>(SUBSIM_BINARY)};
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(SUBSIM_BINARY, argv.data());
      _exit(127);
    }
    int st = 0;
    waitpid(pid, &st, 0);
    return {WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st), slurp(o), slurp(e)};
  }
  void expect_exit2(const Result& r, std::initializer_list<std::string> fragments) {
    EXPECT_EQ(r.code, 2) << r.err;
    for (const auto& f : fragments)
      EXPECT_NE(r.err.find(f), std::string::npos) << "missing `" << f << "` in:\n" << r.err;
  }
  // No file named X or Y anywhere the commands could have made it (gnuplot runs in the report
  // folder, so a command it ran leaves its file there).
  void expect_no_command_ran() {
    for (auto it = fs::recursive_directory_iterator(dir_); it != fs::recursive_directory_iterator(); ++it) {
      const std::string n = it->path().filename().string();
      EXPECT_TRUE(n != "X" && n != "Y") << "a command in a name or path ran: " << it->path();
    }
  }
  // A maneuver file whose name (and file name) tries to run `touch X`.
  fs::path hostile_maneuver() {
    const fs::path m = dir_ / "tc'.system('touch X').'.yaml";
    write(m, "extends: " + shipped("maneuvers/turning_circle.yaml") +
                 "\nname: \"tc'.system('touch X').'`touch X`$(touch X)\"\n");
    return m;
  }
};

// ---- 1, 2. Command injection through a name or a path.

TEST_F(Hostile, AQuoteInAManeuverNameRunsNothingNowOrWhenRedrawn) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  const Result r = exec({"sensitivity", "--vehicle", "nps_auv2", "--maneuver", hostile_maneuver().string(),
                         "--duration", "80", "--params", "YVU,NRU", "--metrics", "position_error", "--out", "rep"});
  ASSERT_EQ(r.code, 0) << r.err;
  expect_no_command_ran();
  EXPECT_TRUE(fs::exists(dir_ / "rep" / "position_error.png"));
  // The kept script, redrawn by hand, runs nothing either.
  const auto why = subsim::run_gnuplot_script((dir_ / "rep").string(), "plots.gp");
  EXPECT_FALSE(why.has_value()) << *why;
  expect_no_command_ran();
}

TEST_F(Hostile, AnOutputPathWithQuotesAndDollarParenKeepsItsPlots) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  const std::string out = "rep'$(touch Y)'x";
  const Result r = exec(
      {"verify", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--duration", "10", "--params", "", "--out", out});
  ASSERT_EQ(r.code, 0) << r.err;
  expect_no_command_ran();
  EXPECT_TRUE(fs::exists(dir_ / out / "convergence.png")) << "the plots were lost";
  EXPECT_TRUE(fs::exists(dir_ / out / "work_precision.png"));
}

TEST_F(Hostile, PlotTakesAnyCsvNameAsData) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  // A name gnuplot would read as a pipe (`<cmd`), with quotes and backticks.
  const std::string name = "<touch X;'`touch X`'.csv";
  ASSERT_EQ(
      exec({"simulate", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--duration", "10", "--out", name}).code, 0);
  const Result r = exec({"plot", name});
  ASSERT_EQ(r.code, 0) << r.err;
  expect_no_command_ran();
  EXPECT_TRUE(fs::exists(dir_ / "<touch X;'`touch X`'.png"));
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

// The one quoting function, against gnuplot itself: each string printed back as it was (its
// control bytes as `?`), and nothing run.
TEST_F(Hostile, GnuplotQuoteIsDataToGnuplot) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not installed";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"plain", "plain"},
      {"it's", "it's"},
      {"''", "''"},
      {"a\\b\\\\c\\n", "a\\b\\\\c\\n"},
      {"line one\nline two", "line one\nline two"},
      {"$(touch X)", "$(touch X)"},
      {"`touch X`", "`touch X`"},
      {"'.system('touch X').'", "'.system('touch X').'"},
      {"@macro", "@macro"},
      {"\"double\"", "\"double\""},
      {"tab\there", "tab?here"},
      {"grüße, ψ 5°", "grüße, ψ 5°"},
      {"bad \xff byte", "bad ? byte"},
  };
  std::string script = "set print '-'\n";
  for (const auto& [in, want] : cases) script += "print " + subsim::gnuplot_quote(in) + "\nprint '<end>'\n";
  write(dir_ / "q.gp", script);
  const std::string cmd = "cd " + dir_.string() + " && gnuplot q.gp >q.out 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(dir_ / "q.out");
  std::string expected;
  for (const auto& c : cases) expected += c.second + "\n<end>\n";
  EXPECT_EQ(slurp(dir_ / "q.out"), expected);
  expect_no_command_ran();
  // A file name is a data file to gnuplot, whatever its first character.
  EXPECT_EQ(subsim::gnuplot_path("<cmd"), "'./<cmd'");
  EXPECT_EQ(subsim::gnuplot_path("|cmd"), "'./|cmd'");
  EXPECT_EQ(subsim::gnuplot_path("-"), "'./-'");
  EXPECT_EQ(subsim::gnuplot_path("/abs/x.csv"), "'/abs/x.csv'");
  EXPECT_EQ(subsim::gnuplot_path(""), "'./'");  // not gnuplot's "the previous file"
}

// ---- 3. An output never destroys an input; a folder subsim did not make is not replaced.

TEST_F(Hostile, AReportFolderThatHoldsAnInputIsRefused) {
  fs::create_directories(dir_ / "data");
  fs::copy_file(shipped("trials/nps_auv2_zigzag20.csv"), dir_ / "data" / "mylog.csv");
  write(dir_ / "data" / "notes.txt", "mine\n");
  const Result r =
      exec({"fit", "--vehicle", "nps_auv2", "--trial", "zigzag20=data/mylog.csv", "--free", "YVU", "--out", "data"});
  expect_exit2(r, {"data", "holds data/mylog.csv, an input of this run"});
  EXPECT_TRUE(fs::exists(dir_ / "data" / "mylog.csv"));
  EXPECT_EQ(slurp(dir_ / "data" / "notes.txt"), "mine\n");
  // Through a link to the folder, and with the folder given as its parent.
  fs::create_directory_symlink(dir_ / "data", dir_ / "link");
  expect_exit2(
      exec({"fit", "--vehicle", "nps_auv2", "--trial", "zigzag20=data/mylog.csv", "--free", "YVU", "--out", "link"}),
      {"an input of this run"});
  expect_exit2(
      exec({"fit", "--vehicle", "nps_auv2", "--trial", "zigzag20=data/mylog.csv", "--free", "YVU", "--out", "."}),
      {"is the current folder"});
  // A fit file is an input too.
  write(dir_ / "data" / "f.yaml",
        "vehicle: nps_auv2\ntrials:\n  - {maneuver: zigzag20, data: mylog.csv}\nfree: [YVU]\n");
  expect_exit2(exec({"fit", "--config", "data/f.yaml", "--out", "data"}), {"holds data/f.yaml"});
  // A file output that is an input.
  expect_exit2(
      exec({"estimate", "--geometry", shipped("geometry/remus100.yaml"), "--out", shipped("geometry/remus100.yaml")}),
      {"an input of this run"});
  const fs::path veh = dir_ / "v.yaml";
  fs::copy_file(shipped("vehicles/nps_auv2.yaml"), veh);
  const std::string before = slurp(veh);
  expect_exit2(exec({"simulate", "--vehicle", veh.string(), "--maneuver", "zigzag20", "--out", veh.string()}),
               {"an input of this run"});
  EXPECT_EQ(slurp(veh), before);
}

TEST_F(Hostile, PredictNeverReplacesTheFitItReads) {
  const std::string fit = (dir_ / "fit").string();
  ASSERT_EQ(
      exec({"fit", "--vehicle", "nps_auv2", "--trial", "zigzag20=" + shipped("trials/nps_auv2_zigzag20.csv"), "--free",
            "YVU,NRU,NDR", "--sensors", "ins_dvl_depth", "--duration", "30", "--no-plots", "--out", fit})
          .code,
      0);
  const std::string report = slurp(dir_ / "fit" / "report.json");
  expect_exit2(exec({"predict", "--fit", fit, "--maneuver", "zigzag20", "--samples", "4", "--duration", "10",
                     "--no-plots", "--out", fit}),
               {"an input of this run"});
  EXPECT_EQ(slurp(dir_ / "fit" / "report.json"), report);
}

TEST_F(Hostile, OnlyAPreviousReportOfTheSameCommandIsReplaced) {
  const std::vector<std::string> study = {"sensitivity",    "--vehicle",  "nps_auv2", "--maneuver", "zigzag20",
                                          "--duration",     "10",         "--params", "YVU",        "--metrics",
                                          "position_error", "--no-plots", "--out"};
  auto with = [&](std::vector<std::string> a, std::initializer_list<std::string> more) {
    for (const auto& m : more) a.push_back(m);
    return a;
  };
  // A folder of the user's own: refused, named, with the way out.
  fs::create_directories(dir_ / "mine");
  write(dir_ / "mine" / "thesis.tex", "years of work\n");
  expect_exit2(exec(with(study, {"mine"})), {"mine", "not a subsim report", "thesis.tex", "--force"});
  EXPECT_EQ(slurp(dir_ / "mine" / "thesis.tex"), "years of work\n");
  // An empty folder is taken; the run leaves a report with its marker.
  fs::create_directories(dir_ / "empty");
  ASSERT_EQ(exec(with(study, {"empty"})).code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "empty" / ".subsim-report"));
  // Its own previous report is replaced; another command's is not; a file the user added to a
  // report is not lost.
  ASSERT_EQ(exec(with(study, {"empty"})).code, 0);
  expect_exit2(exec({"verify", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--duration", "5", "--params", "",
                     "--no-plots", "--out", "empty"}),
               {"holds a previous `subsim sensitivity` report, not a `subsim verify` one"});
  write(dir_ / "empty" / "my_notes.md", "notes\n");
  expect_exit2(exec(with(study, {"empty"})),
               {"holds my_notes.md, which the previous `subsim sensitivity` report did not write"});
  EXPECT_EQ(slurp(dir_ / "empty" / "my_notes.md"), "notes\n");
  // --force replaces a folder that is not a report, never one that holds an input.
  ASSERT_EQ(exec(with(study, {"mine", "--force"})).code, 0);
  EXPECT_FALSE(fs::exists(dir_ / "mine" / "thesis.tex"));
  EXPECT_TRUE(fs::exists(dir_ / "mine" / "report.json"));
  fs::create_directories(dir_ / "in");
  fs::copy_file(shipped("vehicles/nps_auv2.yaml"), dir_ / "in" / "v.yaml");
  expect_exit2(exec({"sensitivity", "--vehicle", "in/v.yaml", "--maneuver", "zigzag20", "--duration", "10", "--params",
                     "YVU", "--no-plots", "--force", "--out", "in"}),
               {"holds in/v.yaml, an input of this run"});
  EXPECT_TRUE(fs::exists(dir_ / "in" / "v.yaml"));
}

// ---- 4. predict takes only the fitted vehicle the fit wrote.

TEST_F(Hostile, PredictRefusesAHandEditedFittedVehicle) {
  const std::string fit = (dir_ / "fit").string();
  ASSERT_EQ(exec({"fit", "--vehicle", "nps_auv2", "--trial", "zigzag20=" + shipped("trials/nps_auv2_zigzag20.csv"),
                  "--free", "YVU,NRU,NDR", "--tie", "YRU=0.5*NRU", "--sensors", "ins_dvl_depth", "--duration", "30",
                  "--no-plots", "--out", fit})
                .code,
            0);
  const fs::path fv = dir_ / "fit" / "fitted_vehicle.yaml";
  const std::string original = slurp(fv);
  const std::vector<std::string> predict = {"predict",        "--fit",      fit,          "--maneuver", "zigzag20",
                                            "--samples",      "4",          "--duration", "5",          "--metrics",
                                            "position_error", "--no-plots", "--out",      "p"};
  ASSERT_EQ(exec(predict).code, 0) << "the fit's own vehicle";
  // A comment or the layout may change; a value may not.
  write(fv, "# my comment\n" + original);
  EXPECT_EQ(exec(predict).code, 0);
  auto edit = [&](const std::string& key, const std::string& line) {
    std::string t = original;
    const size_t at = t.find("\n  " + key + ":");
    ASSERT_NE(at, std::string::npos) << key;
    const size_t end = t.find('\n', at + 1);
    t.replace(at + 1, end - at - 1, line);
    write(fv, t);
    expect_exit2(exec(predict), {"fitted_vehicle.yaml: is not the vehicle this fit wrote"});
  };
  edit("MQU", "  MQU: -0.5");
  edit("YRU", "  YRU: 1.5");  // the tied coefficient
  std::string t = original;
  const size_t at = t.find("\nlength:");
  ASSERT_NE(at, std::string::npos);
  t.replace(at + 1, t.find('\n', at + 1) - at - 1, "length: 6.0");
  write(fv, t);
  expect_exit2(exec(predict), {"is not the vehicle this fit wrote"});
}

// ---- 5. Bytes that are not UTF-8.

TEST_F(Hostile, BytesThatAreNotUtf8AreRefusedWithTheirPlace) {
  const std::string bad = "bad\xff\xfe";
  write(dir_ / "v.yaml", "extends: " + shipped("vehicles/nps_auv2.yaml") + "\nname: \"" + bad + "\"\n");
  for (const char* cmd : {"describe", "simulate"}) {
    std::vector<std::string> a = {cmd, "--vehicle", "v.yaml"};
    if (std::string(cmd) == "simulate") a.insert(a.end(), {"--maneuver", "zigzag20", "--out", "o.csv"});
    expect_exit2(exec(a), {"v.yaml:2:", "not UTF-8"});
  }
  expect_exit2(exec({"simulate", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--set", "maneuver.name=" + bad,
                     "--out", "o.csv"}),
               {"argument 7", "not UTF-8"});
  expect_exit2(exec({"simulate", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--out", bad + ".csv"}),
               {"not UTF-8"});
  write(dir_ / "log.csv", "t,psi" + bad + "\n0,1\n");
  expect_exit2(exec({"fit", "--vehicle", "nps_auv2", "--trial", "zigzag20=log.csv", "--free", "YVU", "--out", "f"}),
               {"log.csv:1:", "not UTF-8"});
  EXPECT_FALSE(fs::exists(dir_ / "o.csv"));
}

// ---- 6. Stray positional arguments.

TEST_F(Hostile, AStrayArgumentIsNamed) {
  expect_exit2(exec({"simulate", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "duration=5", "--out", "o.csv"}),
               {"unexpected argument `duration=5`"});
  expect_exit2(exec({"vehicles", "extra"}), {"unexpected argument `extra`"});
  expect_exit2(exec({"fit", "--vehicle", "nps_auv2", "oops", "--out", "f"}), {"unexpected argument `oops`"});
  EXPECT_FALSE(fs::exists(dir_ / "o.csv"));
}

// ---- 7. Interrupts: during plotting, and after a kill.

// A stand-in gnuplot (first on PATH) that says it started and then draws for 30 s.
fs::path slow_gnuplot(const fs::path& dir) {
  const fs::path bin = dir / "bin";
  fs::create_directories(bin);
  std::ofstream(bin / "gnuplot") << "#!/bin/sh\necho $$ > " << (dir / "gnuplot.pid").string() << "\nexec sleep 30\n";
  fs::permissions(bin / "gnuplot", fs::perms::owner_all);
  return bin;
}

bool alive(pid_t p) { return kill(p, 0) == 0; }

TEST_F(Hostile, AnInterruptDuringPlottingEndsTheRunAndLeavesNoTemporary) {
  const fs::path bin = slow_gnuplot(dir_);
  for (int sig : {SIGINT, SIGTERM, SIGKILL}) {
    fs::remove(dir_ / "gnuplot.pid");
    const pid_t pid = fork();
    if (pid == 0) {
      setenv("PATH", (bin.string() + ":" + std::getenv("PATH")).c_str(), 1);
      if (chdir(dir_.c_str()) != 0) _exit(126);
      execl(SUBSIM_BINARY, SUBSIM_BINARY, "sensitivity", "--vehicle", "nps_auv2", "--maneuver", "zigzag20",
            "--duration", "10", "--params", "YVU", "--metrics", "position_error", "--out", "rep",
            static_cast<char*>(nullptr));
      _exit(127);
    }
    for (int i = 0; i < 600 && !fs::exists(dir_ / "gnuplot.pid"); ++i) usleep(50 * 1000);
    ASSERT_TRUE(fs::exists(dir_ / "gnuplot.pid")) << "gnuplot never started";
    usleep(100 * 1000);
    const pid_t gp = std::stoi(slurp(dir_ / "gnuplot.pid"));
    const auto t0 = std::chrono::steady_clock::now();
    kill(pid, sig);
    int st = 0;
    ASSERT_EQ(waitpid(pid, &st, 0), pid);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == sig) << "signal " << sig << ": status " << st;
    EXPECT_LT(secs, 10) << "the interrupt waited for the plots";
    for (int i = 0; i < 100 && alive(gp); ++i) usleep(50 * 1000);
    EXPECT_FALSE(alive(gp)) << "gnuplot outlived subsim (signal " << sig << ")";
    EXPECT_FALSE(fs::exists(dir_ / "rep"));
    if (sig != SIGKILL) {
      for (const auto& e : fs::directory_iterator(dir_))
        EXPECT_EQ(e.path().filename().string().find(".rep.tmp"), std::string::npos)
            << e.path() << " after signal " << sig;
    }
  }
  // The killed run's temporary is a dead process's: the next run removes it, and keeps the
  // temporary of a process that is alive (this one).
  const fs::path live = dir_ / (".rep.tmp." + std::to_string(getpid()) + ".abcdef");
  fs::create_directories(live);
  const Result r = exec({"sensitivity", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--duration", "10",
                         "--params", "YVU", "--metrics", "position_error", "--no-plots", "--out", "rep"});
  ASSERT_EQ(r.code, 0) << r.err;
  int left = 0;
  for (const auto& e : fs::directory_iterator(dir_))
    if (e.path().filename().string().rfind(".rep.tmp.", 0) == 0) {
      ++left;
      EXPECT_EQ(e.path(), live);
    }
  EXPECT_EQ(left, 1);
}

TEST_F(Hostile, AnInterruptedPlotLeavesNoTemporaryImage) {
  // A stand-in gnuplot that makes the image file the script names, then draws for 30 s.
  const fs::path bin = dir_ / "bin";
  fs::create_directories(bin);
  write(bin / "gnuplot",
        "#!/bin/sh\nwhile read l; do case \"$l\" in \"set output '\"*) f=${l#set output \\'}; f=${f%\\'}; : > \"$f\";; "
        "esac; done\necho $$ > " +
            (dir_ / "gnuplot.pid").string() + "\nexec sleep 30\n");
  fs::permissions(bin / "gnuplot", fs::perms::owner_all);
  ASSERT_EQ(
      exec({"simulate", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--duration", "10", "--out", "x.csv"}).code,
      0);
  const pid_t pid = fork();
  if (pid == 0) {
    setenv("PATH", (bin.string() + ":" + std::getenv("PATH")).c_str(), 1);
    if (chdir(dir_.c_str()) != 0) _exit(126);
    execl(SUBSIM_BINARY, SUBSIM_BINARY, "plot", "x.csv", static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int i = 0; i < 600 && !fs::exists(dir_ / "gnuplot.pid"); ++i) usleep(50 * 1000);
  ASSERT_TRUE(fs::exists(dir_ / "gnuplot.pid")) << "gnuplot never started";
  bool made = false;
  for (const auto& e : fs::directory_iterator(dir_))
    made |= e.path().filename().string().find("x.png.tmp") != std::string::npos;
  EXPECT_TRUE(made) << "the stand-in made no temporary image";
  kill(pid, SIGINT);
  int st = 0;
  ASSERT_EQ(waitpid(pid, &st, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGINT) << st;
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  EXPECT_FALSE(fs::exists(dir_ / "x.png"));
}

TEST_F(Hostile, EstimateChecksItsVehicleWithoutAFileOfItsOwnName) {
  write(dir_ / "e.yaml.check.tmp", "mine\n");  // a name the check once used and removed
  const Result r = exec({"estimate", "--geometry", "remus100", "--out", "e.yaml"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(dir_ / "e.yaml.check.tmp"), "mine\n");
  EXPECT_NE(slurp(dir_ / "e.yaml").find("coefficients:"), std::string::npos);
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

// ---- 9. Standard output that cannot be written; a datasets folder that is not there.

TEST_F(Hostile, WriteErrorsOnStandardOutputAreErrors) {
  auto sh = [&](const std::string& cmd) {
    const int st = std::system(("cd " + dir_.string() + " && " + cmd + " 2>err.txt").c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  };
  const std::string s = SUBSIM_BINARY;
  EXPECT_EQ(sh(s + " vehicles >/dev/full"), 2);
  EXPECT_NE(slurp(dir_ / "err.txt").find("standard output"), std::string::npos) << slurp(dir_ / "err.txt");
  EXPECT_EQ(sh(s + " vehicles >&-"), 2);
  EXPECT_EQ(sh(s + " simulate --vehicle nps_auv2 --maneuver zigzag20 --duration 5 --out - >/dev/full"), 2);
  EXPECT_EQ(sh(s + " describe --vehicle nps_auv2 --json >/dev/full"), 2);
  const Result r = exec({"vehicles"}, {{"SUBSIM_DATASETS", "/nonexistent"}});
  expect_exit2(r, {"/nonexistent", "SUBSIM_DATASETS"});
}

// ---- 10, 11. Files that are not files; a file size limit.

TEST_F(Hostile, DevicesAndPipesAreRefusedWithoutReading) {
  ASSERT_EQ(mkfifo((dir_ / "fifo").c_str(), 0644), 0);
  write(dir_ / "ext.yaml", "extends: /dev/zero\nname: x\n");
  const std::vector<std::vector<std::string>> cases = {
      {"simulate", "--vehicle", "/dev/zero", "--maneuver", "zigzag20", "--out", "o.csv"},
      {"simulate", "--vehicle", "fifo", "--maneuver", "zigzag20", "--out", "o.csv"},
      {"simulate", "--vehicle", "nps_auv2", "--maneuver", "ext.yaml", "--out", "o.csv"},
      {"fit", "--vehicle", "nps_auv2", "--trial", "zigzag20=/dev/zero", "--free", "YVU", "--out", "f"},
      {"fit", "--vehicle", "nps_auv2", "--trial", "zigzag20=fifo", "--free", "YVU", "--out", "f"},
      {"plot", "fifo"},
  };
  for (const auto& c : cases) expect_exit2(exec(c), {"not a regular file"});
  EXPECT_FALSE(fs::exists(dir_ / "o.csv"));
}

TEST_F(Hostile, AFileSizeLimitIsAnOutputErrorWithNoTemporaryLeft) {
  const std::string cmd = "cd " + dir_.string() + " && ulimit -f 8 && " + SUBSIM_BINARY +
                          " simulate --vehicle nps_auv2 --maneuver turning_circle --out big.csv 2>err.txt";
  const int st = std::system(("bash -c '" + cmd + "'").c_str());
  ASSERT_TRUE(WIFEXITED(st)) << "killed by a signal";
  EXPECT_EQ(WEXITSTATUS(st), 2) << slurp(dir_ / "err.txt");
  EXPECT_NE(slurp(dir_ / "err.txt").find("big.csv"), std::string::npos) << slurp(dir_ / "err.txt");
  EXPECT_NE(slurp(dir_ / "err.txt").find("File too large"), std::string::npos) << slurp(dir_ / "err.txt");
  EXPECT_FALSE(fs::exists(dir_ / "big.csv"));
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

// ---- 12. Physical ranges.

TEST_F(Hostile, GeometryOutsideThePhysicalRangeIsRefused) {
  const std::string base = slurp(shipped("geometry/remus100.yaml"));
  // Each case: text appended (a later key wins in the merge of `extends`), the key named.
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"fins: {x_post: 5.0}\n", "x_post"},         {"origin_from_nose: 100\n", "origin_from_nose"},
      {"design_speed: 0\n", "design_speed"},       {"design_speed: -1\n", "design_speed"},
      {"hull: {myring: {theta: 3.2}}\n", "theta"}, {"mass: {weight: 1e300}\n", "weight"},
      {"fins: {lift_slope: 3.0}\n", "lift_slope"},  // beside the file's aspect_ratio
  };
  for (const auto& [more, key] : cases) {
    write(dir_ / "g.yaml", "extends: " + shipped("geometry/remus100.yaml") + "\n" + more);
    const Result r = exec({"estimate", "--geometry", "g.yaml", "--out", "e.yaml"});
    expect_exit2(r, {"g.yaml", key});
    EXPECT_FALSE(fs::exists(dir_ / "e.yaml")) << more;
  }
  (void)base;
}

TEST_F(Hostile, VehiclesManeuversAndSensorsOutsideThePhysicalRangeAreRefused) {
  const std::string veh = shipped("vehicles/nps_auv2.yaml");
  const std::vector<std::pair<std::string, std::string>> vehicles = {
      {"mass: {inertia: {ixx: 10, iyy: 100, izz: 1}}\n", "inertia"},
      {"mass: {inertia: {ixx: 10, iyy: 10, izz: 10, ixy: 20}}\n", "not positive definite"},
      {"mass: {cg: [1e6, 0, 0]}\n", "mass.cg"},
      {"length: 1e-300\n", "length"},
      {"actuators: {rudder: {max: 720}}\n", "actuators.rudder.max"},
  };
  for (const auto& [more, key] : vehicles) {
    write(dir_ / "v.yaml", "extends: " + veh + "\n" + more);
    expect_exit2(exec({"simulate", "--vehicle", "v.yaml", "--maneuver", "zigzag20", "--out", "o.csv"}),
                 {"v.yaml", key});
  }
  const std::vector<std::pair<std::string, std::string>> maneuvers = {
      {"autopilot: {rate: 1e9, heading: {target: 10}}\n", "autopilot.rate"},
      {"initial: {u_lengths_per_s: -0.3}\n", "u_lengths_per_s"},
  };
  for (const auto& [more, key] : maneuvers) {
    write(dir_ / "m.yaml", "extends: " + shipped("maneuvers/heading_change_autopilot.yaml") + "\n" + more);
    expect_exit2(exec({"simulate", "--vehicle", "nps_auv2", "--maneuver", "m.yaml", "--out", "o.csv"}),
                 {"m.yaml", key});
  }
  expect_exit2(exec({"simulate", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--integrator", "cvodes", "--rtol",
                     "1e-300", "--out", "o.csv"}),
               {"--rtol"});
  write(dir_ / "s.yaml", "extends: " + shipped("sensors/ins_dvl_depth.yaml") +
                             "\nchannels:\n  x: {rate: 1, sigma: 1, position: [1e300, 0, 0]}\n");
  expect_exit2(
      exec({"synthesize", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--sensors", "s.yaml", "--out", "o.csv"}),
      {"s.yaml", "channels.x.position"});
  // σ = 0 is a noise-free synthetic channel, but no weight for a fit (as --sigma psi=0 is not).
  write(dir_ / "s0.yaml",
        "extends: " + shipped("sensors/ins_dvl_depth.yaml") + "\nchannels:\n  psi: {rate: 20, sigma: 0}\n");
  expect_exit2(exec({"fit", "--vehicle", "nps_auv2", "--trial", "zigzag20=" + shipped("trials/nps_auv2_zigzag20.csv"),
                     "--free", "YVU", "--sensors", "s0.yaml", "--out", "f"}),
               {"s0.yaml", "channels.psi.sigma is 0"});
  EXPECT_FALSE(fs::exists(dir_ / "o.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "f"));
}

// ---- 13. Duplicates, empties and edited reports.

TEST_F(Hostile, DuplicatesAndEmptiesAreRefused) {
  const std::string trial = "zigzag20=" + shipped("trials/nps_auv2_zigzag20.csv");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"fit", "--vehicle", "nps_auv2", "--trial", trial, "--free", "YVU", "--sigma", "psi=1", "--sigma", "psi=2",
        "--out", "f"},
       "`psi` is given twice"},
      {{"fit", "--vehicle", "nps_auv2", "--trial", trial, "--free", "YVU", "--bias", "psi,psi", "--out", "f"},
       "named twice"},
      {{"fit", "--vehicle", "nps_auv2", "--trial", trial, "--free", "YVU,YVU", "--out", "f"}, "named twice"},
      {{"fit", "--vehicle", "nps_auv2", "--trial", trial, "--free", "YVU,", "--out", "f"}, "empty name"},
      {{"sensitivity", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--params", "YVU,YVU", "--out", "s"},
       "named twice"},
      {{"sensitivity", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--params", ",", "--out", "s"}, "empty name"},
      {{"sensitivity", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--metrics", ",", "--out", "s"},
       "empty name"},
      {{"synthesize", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--seed", "-1", "--out", "o.csv"}, "--seed"},
      {{"sensitivity", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--seed", "-5", "--out", "s"}, "--seed"},
      {{"describe", "--vehicle", "nps_auv2", "--set", "maneuver.duration=5"}, "reads no maneuver file"},
      {{"fit", "--vehicle", "nps_auv2", "--trial", trial, "--free", "YVU", "--map", "psi=--heading_deg", "--out", "f"},
       "two operators in a row"},
  };
  for (const auto& [args, fragment] : cases) expect_exit2(exec(args), {fragment});
  EXPECT_FALSE(fs::exists(dir_ / "f"));
  EXPECT_FALSE(fs::exists(dir_ / "s"));
}

TEST_F(Hostile, EditedFitReportsAreRefused) {
  const std::string fit = (dir_ / "fit").string();
  ASSERT_EQ(exec({"fit", "--vehicle", "nps_auv2", "--trial", "zigzag20=" + shipped("trials/nps_auv2_zigzag20.csv"),
                  "--free", "YVU,NRU,NDR", "--tie", "YRU=0.5*NRU", "--sensors", "ins_dvl_depth", "--duration", "30",
                  "--no-plots", "--out", fit})
                .code,
            0);
  const auto original = nlohmann::ordered_json::parse(slurp(dir_ / "fit" / "report.json"));
  ASSERT_EQ(original["tied"].size(), 1u);
  auto edited = [&](const std::function<void(nlohmann::ordered_json&)>& edit, const std::string& fragment) {
    nlohmann::ordered_json j = original;
    edit(j);
    write(dir_ / "fit" / "report.json", j.dump(2));
    expect_exit2(exec({"predict", "--fit", fit, "--maneuver", "zigzag20", "--samples", "4", "--duration", "5",
                       "--metrics", "position_error", "--no-plots", "--out", "p"}),
                 {fragment});
  };
  edited([](auto& j) { j["tied"][0]["leader"] = "YRU"; }, "tied to itself");
  edited(
      [](auto& j) {
        j["tied"].push_back({{"name", "NRU"}, {"value", 0.1}, {"leader", "YVU"}, {"factor", 1.0}});
      },
      "a tie's leader must be a free coefficient");
  edited([](auto& j) { j["schema"] = "subsim-sensitivity/1"; }, "schema");
  edited([](auto& j) { j["goodness_of_fit"]["sigma_inflation"] = 1e300; }, "sigma_inflation");
  EXPECT_FALSE(fs::exists(dir_ / "p"));
}

// ---- 14. Messages that name what is there; the documented override on every maneuver.

TEST_F(Hostile, MessagesNameOnlyCommandsAndFoldersThatExist) {
  const Result g = exec({"estimate", "--geometry", "remus10", "--out", "e.yaml"});
  expect_exit2(g, {"nearest shipped: remus100"});
  EXPECT_EQ(g.err.find("`subsim geometry`"), std::string::npos) << g.err;
  const Result s =
      exec({"synthesize", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--sensors", "ins_dvl", "--out", "o.csv"});
  expect_exit2(s, {"nearest shipped: ins_dvl_depth"});
  EXPECT_EQ(s.err.find("`subsim sensors`"), std::string::npos) << s.err;
  // A gnuplot that fails names the report folder it ends in, not a temporary.
  const fs::path bin = dir_ / "bin";
  fs::create_directories(bin);
  write(bin / "gnuplot", "#!/bin/sh\necho 'line 1: broken' >&2\nexit 1\n");
  fs::permissions(bin / "gnuplot", fs::perms::owner_all);
  const Result r = exec({"sensitivity", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--duration", "10",
                         "--params", "YVU", "--metrics", "position_error", "--out", "rep"},
                        {{"PATH", bin.string() + ":" + std::getenv("PATH")}});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("gnuplot failed: line 1: broken"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("plots.gp is in rep"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find(".tmp"), std::string::npos) << r.err;
}

TEST_F(Hostile, AFolderDoesNotHideAShippedName) {
  // docs/fitting.md's predict step writes --out zigzag20; the next step names the maneuver.
  fs::create_directories(dir_ / "zigzag20");
  const Result r =
      exec({"simulate", "--vehicle", "nps_auv2", "--maneuver", "zigzag20", "--duration", "5", "--out", "o.csv"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("zigzag20 on nps_auv2"), std::string::npos) << r.out;
  fs::create_directories(dir_ / "my_maneuvers");
  expect_exit2(exec({"simulate", "--vehicle", "nps_auv2", "--maneuver", "my_maneuvers", "--out", "o2.csv"}),
               {"`my_maneuvers`: is a folder; expected a maneuver file or a shipped name"});
}

TEST_F(Hostile, TheDocumentedSpeedOverrideRunsOnEveryShippedManeuver) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(shipped("maneuvers"))) {
    const Result r = exec({"simulate", "--vehicle", "nps_auv2", "--maneuver", e.path().string(), "--set",
                           "maneuver.initial.u_kt=8", "--duration", "2", "--out", "o.csv"});
    EXPECT_EQ(r.code, 0) << e.path() << ": " << r.err;
    ++n;
  }
  EXPECT_GE(n, 14);
}

TEST(HostileApi, AReportDirRefusesTheCurrentFolderBeforeAnyWork) {
  EXPECT_THROW(subsim::ReportDir("."), subsim::OutputError);
  EXPECT_THROW(subsim::ReportDir(".."), subsim::OutputError);
  EXPECT_THROW(subsim::ReportDir(fs::current_path().string()), subsim::OutputError);
}

}  // namespace
