// SPDX-License-Identifier: BSD-3-Clause
// End-to-end tests of the `subsim` command line: the good path, and one test per bad-input case
// (each must exit with code 2, or 3 for a run that diverges, name the file and key path or the
// time and state, and leave no output file behind, nor touch an existing one).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "apps/cli_fixture.h"
#include "io/atomic_file.h"
#include "test_util.h"

using namespace subsim_cli;
namespace fs = std::filesystem;

namespace {

TEST_F(Cli, SimulateWritesTheDocumentedHeader) {
  const Result r = run("simulate --vehicle nps_auv2 --maneuver turning_circle --duration 10 --out " + out().string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string csv = slurp(out());
  const std::string head = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(head.rfind("t,x,y,z,phi,theta,psi,u,v,w,p,q,r,rpm,dr,dss,dsp,db,", 0), 0u) << head;
  EXPECT_NE(head.find("alpha,beta"), std::string::npos);
  EXPECT_NE(head.find("thrust,drag"), std::string::npos);
  EXPECT_NE(head.find(",eta,"), std::string::npos);
  // 10 s at the maneuver's 0.5 s output step: 21 rows plus the header.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 22);
}

TEST_F(Cli, SetOverridesAVehicleCoefficientAndAManeuverValue) {
  ASSERT_EQ(run("simulate --vehicle nps_auv2 --maneuver turning_circle --duration 20 --out " + out().string()).code, 0);
  const std::string base = slurp(out());
  fs::remove(out());
  const Result r =
      run("simulate --vehicle nps_auv2 --maneuver turning_circle --duration 20 "
          "--set vehicle.coefficients.NDR=-0.026 --set maneuver.initial.z=50 --out " +
          out().string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string changed = slurp(out());
  EXPECT_NE(base, changed);
  EXPECT_NE(changed.find("\n0.000000,0,0,50,"), std::string::npos);
}

TEST_F(Cli, HelpOnEveryCommand) {
  for (const char* c : {"simulate", "describe", "vehicles", "maneuvers"}) {
    const Result r = run(std::string(c) + " --help");
    EXPECT_EQ(r.code, 0) << c;
    EXPECT_NE(r.out.find("usage: subsim"), std::string::npos) << c;
  }
}

// `subsim --version` and `subsim COMMAND --version` print the project's version.
TEST_F(Cli, VersionOnTheToolAndEveryCommand) {
  for (const char* c : {"", "simulate ", "fit ", "sensitivity ", "predict ", "verify "}) {
    const Result r = run(std::string(c) + "--version");
    EXPECT_EQ(r.code, 0) << c;
    EXPECT_EQ(r.out, "subsim 0.1.0\n") << c;
  }
}

// `simulate --out -`: the CSV on standard output, the summary on standard error, no file.
TEST_F(Cli, SimulateToStandardOutput) {
  const Result a = run("simulate --vehicle nps_auv2 --maneuver turning_circle --duration 10 --out -");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(run("simulate --vehicle nps_auv2 --maneuver turning_circle --duration 10 --out " + out().string()).code, 0);
  EXPECT_EQ(a.out, slurp(out()));
  EXPECT_NE(a.err.find("turning_circle on nps_auv2"), std::string::npos) << a.err;
  EXPECT_FALSE(fs::exists("-"));
}

TEST_F(Cli, VehiclesAndManeuversListTheShippedFiles) {
  const Result v = run("vehicles");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("nps_auv2"), std::string::npos);
  EXPECT_NE(v.out.find("uuv_representative"), std::string::npos);
  const Result m = run("maneuvers");
  EXPECT_NE(m.out.find("crashback"), std::string::npos);
}

TEST_F(Cli, DescribeJson) {
  const Result r = run("describe --vehicle suboff --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"gv\": -1.16"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"m_prime\""), std::string::npos);
}

// u_design_fraction needs the vehicle's design_speed (or u_lengths_per_s beside it), and
// excludes u and u_kt; on remus100 it is 0.8 × 1.54 m/s.
TEST_F(Cli, DesignSpeedFraction) {
  expect_rejected("simulate --vehicle nps_auv2 --maneuver " + data("design_fraction_maneuver.yaml"),
                  {"design_fraction_maneuver.yaml", "u_design_fraction", "nps_auv2.yaml", "has no design_speed"});
  const fs::path both = dir_ / "both.yaml";
  std::ofstream(both) << "extends: " << data("ok_maneuver.yaml") << "\ninitial: {u_kt: 5, u_design_fraction: 1}\n";
  expect_rejected("simulate --vehicle remus100 --maneuver " + both.string(),
                  {"u_design_fraction", "not with u or u_kt"});
  const auto r = run("simulate --vehicle remus100 --maneuver " + data("design_fraction_maneuver.yaml") + " --out " +
                     out().string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream f(out());
  std::string header, row;
  std::getline(f, header), std::getline(f, row);
  std::stringstream ss(row);
  std::string cell;
  for (int i = 0; i <= subsim::cU; ++i) std::getline(ss, cell, ',');
  EXPECT_NEAR(std::stod(cell), 0.8 * 1.54, 1e-9);
}

TEST_F(Cli, MalformedYaml) {
  expect_rejected("simulate --vehicle " + data("bad_malformed.yaml") + " --maneuver " + data("ok_maneuver.yaml"),
                  {"bad_malformed.yaml:", "malformed YAML"});
}

TEST_F(Cli, UnknownKey) {
  expect_rejected("simulate --vehicle " + data("bad_unknown_key.yaml") + " --maneuver " + data("ok_maneuver.yaml"),
                  {"bad_unknown_key.yaml", "mass.wieght", "unknown key"});
}

TEST_F(Cli, MissingRequiredCoefficient) {
  expect_rejected(
      "simulate --vehicle " + data("bad_missing_coefficient.yaml") + " --maneuver " + data("ok_maneuver.yaml"),
      {"bad_missing_coefficient.yaml", "coefficients", "missing required coefficient `YVU`"});
}

TEST_F(Cli, WrongType) {
  expect_rejected("simulate --vehicle " + data("bad_wrong_type.yaml") + " --maneuver " + data("ok_maneuver.yaml"),
                  {"bad_wrong_type.yaml:2: length", "expected a number, got `five`"});
}

TEST_F(Cli, NonFiniteNumber) {
  expect_rejected("simulate --vehicle " + data("bad_nonfinite.yaml") + " --maneuver " + data("ok_maneuver.yaml"),
                  {"bad_nonfinite.yaml:3: coefficients.YRU", "finite"});
}

TEST_F(Cli, NonMonotonicTable) {
  expect_rejected("simulate --vehicle " + data("bad_table.yaml") + " --maneuver " + data("ok_maneuver.yaml"),
                  {"bad_table.yaml", "propulsion.rihsim.self_propulsion", "non-monotonic"});
}

// A bad open-water table that spans bollard astern to ahead is an error, not a read of the empty
// table it leaves (found by fuzz_vehicle: the astern-efficiency ratio read it).
TEST_F(Cli, NonMonotonicOpenWaterTable) {
  expect_rejected("simulate --vehicle " + data("bad_open_water.yaml") + " --maneuver " + data("ok_maneuver.yaml"),
                  {"bad_open_water.yaml", "open_water"});
}

TEST_F(Cli, HullOffsetsOutOfOrder) {
  expect_rejected("simulate --vehicle " + data("bad_offsets.yaml") + " --maneuver " + data("ok_maneuver.yaml"),
                  {"bad_offsets.yaml", "hull.offsets", "out of order"});
}

TEST_F(Cli, UnknownEvent) {
  expect_rejected("simulate --vehicle " + data("minimal_vehicle.yaml") + " --maneuver " + data("bad_event.yaml"),
                  {"bad_event.yaml:5: events[0].type", "expected one of zigzag", "snap_roll"});
}

TEST_F(Cli, RunThatDivergesNamesTheTimeAndState) {
  expect_rejected("simulate --vehicle nps_auv2 --maneuver heavy_sink --set vehicle.options.passive=false",
                  {"diverged at t = 11.", "u=", "theta_deg="}, 3);  // exit 3: the simulation diverged
}

TEST_F(Cli, UnknownSetPath) {
  expect_rejected("simulate --vehicle nps_auv2 --maneuver turning_circle --set vehicle.mass.volume=3",
                  {"nps_auv2.yaml", "mass.volume", "unknown key"});
  expect_rejected("simulate --vehicle nps_auv2 --maneuver turning_circle --set vehicle.coefficients.YFOO=1",
                  {"coefficients.YFOO", "unknown coefficient"});
  expect_rejected("simulate --vehicle nps_auv2 --maneuver turning_circle --set maneuver.nothing.x=1",
                  {"turning_circle.yaml", "nothing", "unknown key"});
}

TEST_F(Cli, AugmentedModelNeedsThePropellerCurvesForTheRace) {
  expect_rejected("simulate --vehicle nps_auv2 --maneuver turning_circle --model augmented",
                  {"nps_auv2.yaml", "race model needs rihsim propulsion", "race_model: off"});
  // Without the race the zero-speed crossflow runs on any vehicle with hull offsets.
  const Result r =
      run("simulate --vehicle nps_auv2 --maneuver turning_circle --model augmented "
          "--duration 10 --set vehicle.options.race_model=off --out " +
          out().string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("(augmented, consistent)"), std::string::npos) << r.out;
}

TEST_F(Cli, AFailedRunLeavesAnExistingOutputFileUntouched) {
  { std::ofstream(out()) << "previous results\n"; }
  const Result r = run("simulate --vehicle " + data("bad_wrong_type.yaml") + " --maneuver " + data("ok_maneuver.yaml") +
                       " --out " + out().string());
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(slurp(out()), "previous results\n");
}

}  // namespace

// ---- subsim sensitivity

// `sensitivity` honours a maneuver's `model:` as `simulate` does; --model overrides it; the
// tornado plots name the step.
TEST_F(Cli, SensitivityTakesTheManeuversModel) {
  const std::string base = "sensitivity --vehicle nps_auv2 --maneuver " + data("augmented_maneuver.yaml") +
                           " --method oat --params NRU --metrics turn_rate --no-plots --out ";
  ASSERT_EQ(run(base + (dir_ / "a").string()).code, 0);
  EXPECT_NE(slurp(dir_ / "a" / "report.json").find("\"model\": \"augmented\""), std::string::npos);
  EXPECT_NE(slurp(dir_ / "a" / "plots.gp").find("+10 %"), std::string::npos);
  ASSERT_EQ(run(base + (dir_ / "r").string() + " --model revised").code, 0);
  EXPECT_NE(slurp(dir_ / "r" / "report.json").find("\"model\": \"revised\""), std::string::npos);
}

TEST_F(Cli, SensitivityWritesItsReports) {
  const fs::path d = dir_ / "sens";
  const Result r =
      run("sensitivity --vehicle nps_auv2 --maneuver zigzag20 --method morris --trajectories 4 "
          "--params NRU,NDR,YVU --duration 60 --no-plots --out " +
          d.string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"report.json", "report.md", "plots.gp", "overshoot1.dat", "period.dat"})
    EXPECT_TRUE(fs::exists(d / f)) << f;
  EXPECT_NE(slurp(d / "report.json").find("\"schema\": \"subsim-sensitivity/1\""), std::string::npos);
  EXPECT_NE(r.out.find("overshoot1"), std::string::npos) << r.out;
  // A rerun gives byte-identical reports whatever the thread count.
  const fs::path d2 = dir_ / "sens2";
  ASSERT_EQ(run("sensitivity --vehicle nps_auv2 --maneuver zigzag20 --method morris --trajectories 4 "
                "--params NRU,NDR,YVU --duration 60 --no-plots --threads 1 --out " +
                d2.string())
                .code,
            0);
  EXPECT_EQ(slurp(d / "report.json"), slurp(d2 / "report.json"));
  EXPECT_EQ(slurp(d / "report.md"), slurp(d2 / "report.md"));
}

TEST_F(Cli, SensitivityUnknownMethod) {
  expect_rejected("sensitivity --vehicle nps_auv2 --maneuver zigzag20 --method anova", {"--method", "anova"});
}

TEST_F(Cli, SensitivityUnknownMetric) {
  expect_rejected("sensitivity --vehicle nps_auv2 --maneuver zigzag20 --params NRU --metrics overshot",
                  {"unknown metric `overshot`", "overshoot1"});
}

TEST_F(Cli, SensitivityZeroCoefficientNeedsBounds) {
  expect_rejected("sensitivity --vehicle nps_auv2 --maneuver zigzag20 --params NRU,YDRE3", {"YDRE3", "give it bounds"});
}

TEST_F(Cli, SensitivityStudyFileIsStrict) {
  const fs::path f = dir_ / "study.yaml";
  std::ofstream(f) << "vehicle: nps_auv2\nmaneuver: zigzag20\nmethod: morris\nparams:\n  - NRU\n"
                      "  - {name: NDR, lower: -0.02, upper: -0.01, typo: 1}\n";
  expect_rejected("sensitivity --config " + f.string(), {"study.yaml:6", "params[1].typo", "unknown key"});
}

// ---- interrupted runs: the old file or none, never a truncated one, and no temporary left

namespace {

bool has_temporaries(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_F(Cli, InterruptDuringAWriteKeepsTheOldFileAndNoTemporary) {
  const fs::path target = dir_ / "report.json";
  std::ofstream(target) << "old content\n";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {  // the child: SIGINT arrives when half of the new content is on disk
    subsim::remove_temporaries_on_interrupt();
    subsim::testing_hooks::after_partial_write = [] { std::raise(SIGINT); };
    subsim::write_file_atomic(target.string(), std::string(1 << 20, 'x'));
    _exit(0);  // not reached
  }
  int st = 0;
  ASSERT_EQ(waitpid(pid, &st, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(st)) << "the child was not ended by the signal";
  EXPECT_EQ(WTERMSIG(st), SIGINT);
  EXPECT_EQ(slurp(target), "old content\n");
  EXPECT_FALSE(has_temporaries(dir_));
}

TEST_F(Cli, InterruptingALongRunLeavesTheOldReports) {
  const fs::path d = dir_ / "sens";
  write_previous_report(d, "sensitivity", {{"report.json", "{\"old\": true}\n"}});
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string out = d.string();
    execl(SUBSIM_BINARY, SUBSIM_BINARY, "sensitivity", "--vehicle", "uuv_representative", "--maneuver", "turn15",
          "--method", "sobol", "--samples", "4096", "--no-plots", "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  usleep(1500 * 1000);  // well inside the ~40 s of runs
  kill(pid, SIGINT);
  int st = 0;
  ASSERT_EQ(waitpid(pid, &st, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(st)) << "exit status " << (WIFEXITED(st) ? WEXITSTATUS(st) : -1);
  EXPECT_EQ(WTERMSIG(st), SIGINT);
  EXPECT_EQ(slurp(d / "report.json"), "{\"old\": true}\n");
  EXPECT_FALSE(fs::exists(d / "report.md"));
  EXPECT_FALSE(has_temporaries(d));
}

// The same inputs give the same bytes: a rerun of simulate and of fit.
TEST_F(Cli, RerunsGiveIdenticalFiles) {
  const fs::path a = dir_ / "a.csv", b = dir_ / "b.csv";
  ASSERT_EQ(
      run("simulate --vehicle uuv_representative --maneuver crashback --model augmented --out " + a.string()).code, 0);
  ASSERT_EQ(
      run("simulate --vehicle uuv_representative --maneuver crashback --model augmented --out " + b.string()).code, 0);
  EXPECT_EQ(slurp(a), slurp(b));
  const std::string fit =
      "fit --vehicle nps_auv2 --trial zigzag20=" + std::string(SUBSIM_DATASETS) +
      "/trials/nps_auv2_zigzag20.csv --free YVU,NRU,NDR --sensors ins_dvl_depth --duration 40 --no-plots --out ";
  ASSERT_EQ(run(fit + (dir_ / "f1").string()).code, 0);
  ASSERT_EQ(run(fit + (dir_ / "f2").string()).code, 0);
  for (const char* f : {"report.json", "report.md", "fitted_vehicle.yaml", "fit_zigzag20.csv"})
    EXPECT_EQ(slurp(dir_ / "f1" / f), slurp(dir_ / "f2" / f)) << f;
}

TEST_F(Cli, FitByMultipleShootingReportsItsSegments) {
  const fs::path d = dir_ / "ms";
  const Result r = run("fit --vehicle nps_auv2 --trial depth_change=" + std::string(SUBSIM_DATASETS) +
                       "/trials/nps_auv2_depth_change.csv --free MQU,ZWU --sensors ins_dvl_depth --duration 40 "
                       "--segment 10 --no-plots --out " +
                       d.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string j = slurp(d / "report.json");
  EXPECT_NE(j.find("\"shooting\""), std::string::npos);
  EXPECT_NE(j.find("\"segments\": 4"), std::string::npos) << j.substr(0, 400);
}

TEST_F(Cli, TheShippedStudyFileRuns) {
  const fs::path d = dir_ / "study";
  const Result r =
      run("sensitivity --config " + std::string(SUBSIM_DATASETS) +
          "/studies/turn15_race.yaml --samples 16 --replicates 4 --bootstrap 20 --no-plots --out " + d.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("reversal_time"), std::string::npos) << r.out;
  EXPECT_NE(slurp(d / "report.json").find("\"method\": \"sobol\""), std::string::npos);
}
