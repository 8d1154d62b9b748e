// subsim: the command line. Parses options, loads, calls one library function per stage,
// reports, and maps errors to a message and an exit code (0 ok, 1 internal error, 2 bad input,
// 3 a diverged run, 4 a fit that did not converge, 5 a misfit under fit --strict). See docs/cli.md.

#include <unistd.h>

#include <boost/program_options.hpp>
#include <glog/logging.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "datasets/catalog.h"
#include "fitting/fit.h"
#include "fitting/fit_config.h"
#include "fitting/sensors.h"
#include <fstream>
#include <sstream>
#include "model/atomic_file.h"
#include "model/autopilot.h"
#include "model/version.h"
#include "model/provenance.h"
#include "model/table_schema.h"
#include "model/plot.h"
#include "model/process.h"
#include "distributed/distributed.h"
#include "estimation/estimate.h"
#include "verification/cvodes.h"
#include "model/simulator.h"
#include "model/thesis.h"
#include "verification/verify.h"
#include "model/vehicle_io.h"
#include "sensitivity/config.h"
#include "sensitivity/predict.h"
#include "sensitivity/sensitivity.h"

namespace po = boost::program_options;
using namespace subsim;

extern bool subsim_parse_only;  // defined with subsim_main below

namespace {

// Exit codes (docs/cli.md has the table).
constexpr int kExitBadInput = 2;      // files, keys, options, output paths
constexpr int kExitDiverged = 3;      // the simulation left the model's range
constexpr int kExitNotConverged = 4;  // fit: Ceres did not converge
constexpr int kExitMisfit = 5;        // fit --strict: the goodness of fit is a misfit


struct Usage : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// `COMMAND --help` printed its options: the command ends there with exit code 0.
struct HelpShown {};

const char* kTopHelp =
    "subsim: submarine and UUV maneuvering simulator (Revised Standard 6-DOF equations)\n"
    "\n"
    "usage: subsim COMMAND [options]     (subsim COMMAND --help for the options)\n"
    "\n"
    "commands:\n"
    "  simulate    run a vehicle through a maneuver, write the trajectory as CSV\n"
    "  describe    mass properties and straight-line stability indices of a vehicle\n"
    "  thesis-report  run the thesis maneuvers in both models; claims, plots, mode differences\n"
    "  verify      RK4 against CVODES: convergence order, sensitivities three ways, invariants\n"
    "  synthesize  a synthetic trial: the simulator sampled by a sensor model (noise, bias, dropouts)\n"
    "  fit         identify coefficients from trials (Ceres, exact Jacobians through the simulator)\n"
    "  sensitivity rank coefficients by how much they move a maneuver (oat, local, morris, sobol)\n"
    "  predict     carry a fit's uncertainty to a new maneuver: Monte-Carlo and linearised bands, metric spreads\n"
    "  estimate    a vehicle file from a geometry file (hull, fins, mass): every coefficient the methods give\n"
    "  plot        draw trajectory CSVs (track at equal scale, depth, angles, heading, velocities, surfaces)\n"
    "  vehicles    list the shipped vehicle files\n"
    "  maneuvers   list the shipped maneuver files\n";

// The command's options as they ran (defaults included), for the provenance of its outputs.
nlohmann::ordered_json options_json(const std::string& cmd, const po::variables_map& vm) {
  nlohmann::ordered_json j;
  j["command"] = cmd;
  for (const auto& [name, value] : vm) {
    const boost::any& a = value.value();
    if (a.empty()) j[name] = true;  // a flag
    else if (const auto* x = boost::any_cast<std::string>(&a)) j[name] = *x;
    else if (const auto* x = boost::any_cast<double>(&a)) j[name] = *x;
    else if (const auto* x = boost::any_cast<int>(&a)) j[name] = *x;
    else if (const auto* x = boost::any_cast<std::uint64_t>(&a)) j[name] = *x;
    else if (const auto* x = boost::any_cast<std::vector<std::string>>(&a)) j[name] = *x;
    else j[name] = true;
  }
  return j;
}

// A metric column of a report table (predict's samples.csv): its unit and meaning.
std::optional<FieldInfo> metric_field(const std::string& name) {
  for (const auto& m : metric_table())
    if (name == m.name) {
      const std::string u = m.unit;
      return FieldInfo{"number", u == "L" ? "vehicle lengths" : u == "1" ? "" : u, m.doc};
    }
  return std::nullopt;
}

// A CSV and its sidecar NAME.csv.schema.json (docs/files.md), each written atomically; a failed
// CSV write takes the sidecar with it.
void write_table(const std::string& path, const std::string& csv, Units units, const std::string& title) {
  const std::string schema = path + ".schema.json";
  write_file_atomic(schema, table_schema_json(path, csv, units, title, metric_field));
  try {
    write_file_atomic(path, csv);
  } catch (...) {
    std::remove(schema.c_str());
    throw;
  }
}

// The same in a report folder (committed as a whole).
void write_table(ReportDir& rd, const std::string& name, const std::string& csv, Units units,
                 const std::string& title) {
  rd.write(name, csv);
  rd.write(name + ".schema.json", table_schema_json(name, csv, units, title, metric_field));
}

bool is_csv(const std::string& name) { return name.size() > 4 && name.compare(name.size() - 4, 4, ".csv") == 0; }

po::variables_map parse(const std::string& cmd, po::options_description& desc, int argc,
                        char** argv, const char* synopsis) {
  desc.add_options()("help,h", "show this help")("version", "print subsim's version");
  // Boost.Program_options writes its messages by replacing `%name%` placeholders with the
  // arguments, and loops for ever on an argument that holds a placeholder itself (found by
  // fuzz_cli). No subsim option takes such a value.
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    for (size_t p = a.find('%'); p != std::string::npos; p = a.find('%', p + 1)) {
      const size_t q = a.find('%', p + 1);
      if (q != std::string::npos && q > p + 1 &&
          a.find_first_not_of("abcdefghijklmnopqrstuvwxyz_", p + 1) == q)
        throw Usage("argument `" + a + "`: a %name% placeholder is not a valid value of any option");
    }
  }
  po::variables_map vm;
  try {
    const po::parsed_options parsed = po::command_line_parser(argc, argv).options(desc).run();
    for (const auto& w : po::collect_unrecognized(parsed.options, po::include_positional))
      throw Usage("unexpected argument `" + w + "`: every " + cmd + " option is --NAME VALUE (see subsim " + cmd + " --help)");
    // A seed is a count: "-1" would wrap to 2^64 - 1 in the unsigned option.
    for (const auto& o : parsed.options)
      if (o.string_key == "seed")
        for (const auto& v : o.value)
          if (v.find_first_not_of(" ") != std::string::npos && v[v.find_first_not_of(" ")] == '-')
            throw Usage("--seed: expected a whole number >= 0, got `" + v + "`");
    po::store(parsed, vm);
    if (vm.count("help")) {
      std::cout << "usage: subsim " << cmd << " " << synopsis << "\n\n" << desc << "\n";
      throw HelpShown{};
    }
    if (vm.count("version")) {
      std::cout << "subsim " << subsim_version() << "\n";
      throw HelpShown{};
    }
    po::notify(vm);
  } catch (const po::error& e) {
    throw Usage(std::string(e.what()) + " (see subsim " + cmd + " --help)");
  }
  provenance_set_options(options_json(cmd, vm));
  return vm;
}

std::vector<Override> overrides_of(const po::variables_map& vm) {
  std::vector<Override> o;
  if (vm.count("set"))
    for (const auto& s : vm["set"].as<std::vector<std::string>>()) o.push_back(parse_override(s));
  return o;
}

// The same for a command that reads a vehicle and no maneuver (describe, thesis-report): a
// maneuver override would change nothing, so it is refused.
std::vector<Override> vehicle_overrides_of(const po::variables_map& vm, const std::string& cmd) {
  const auto o = overrides_of(vm);
  for (const auto& x : o)
    if (x.document != "vehicle")
      throw Usage("--set " + x.text + ": " + cmd + " reads no maneuver file; only vehicle.KEY=VALUE overrides apply");
  return o;
}

ModelKind model_kind(const po::variables_map& vm) {
  const auto m = vm["model"].as<std::string>();
  if (m != "revised" && m != "augmented")
    throw Usage("--model: expected revised or augmented, got `" + m + "`");
  return m == "augmented" ? ModelKind::Augmented : ModelKind::Revised;
}

// Runs `gnuplot plots.gp` in the report's temporary folder (no shell: run_gnuplot_script). What
// went wrong, if anything, is said after the report is in place, naming the folder it ends in.
std::optional<std::string> run_gnuplot(const ReportDir& rd) {
  if (!writes_enabled()) return std::nullopt;  // an MPI rank other than 0: rank 0 draws
  const auto why = run_gnuplot_script(rd.dir(), "plots.gp");
  if (!why) return std::nullopt;
  return *why + "; the figures are missing, plots.gp is in " + rd.target() + " (run `gnuplot plots.gp` there)";
}

// Draws the report's figures unless --no-plots, puts the report in place, then says what the
// drawing reported.
void draw_and_commit(ReportDir& rd, const po::variables_map& vm, const char* who) {
  std::optional<std::string> note;
  if (!vm.count("no-plots")) note = run_gnuplot(rd);
  rd.commit();
  if (note) std::fprintf(stderr, "%s: %s\n", who, note->c_str());
}

PlotFormat plot_format(const po::variables_map& vm) {
  const auto f = plot_format_of(vm["plot-format"].as<std::string>());
  if (!f) throw Usage("--plot-format: expected png or svg, got `" + vm["plot-format"].as<std::string>() + "`");
  return *f;
}

int cmd_simulate(int argc, char** argv) {
  po::options_description d("simulate options");
  d.add_options()
      ("vehicle", po::value<std::string>()->required(), "vehicle file or shipped name")
      ("maneuver", po::value<std::string>()->required(), "maneuver file or shipped name")
      ("model", po::value<std::string>(), "revised | augmented (default: the maneuver's, else revised)")
      ("mode", po::value<std::string>()->default_value("consistent"), "consistent | listing")
      ("dt", po::value<double>(), "RK4 step in s (default: the maneuver's, 0.05)")
      ("output-dt", po::value<double>(), "output interval in s (default: the maneuver's)")
      ("duration", po::value<double>(), "run length in s (default: the maneuver's)")
      ("integrator", po::value<std::string>()->default_value("rk4"), "rk4 | cvodes")
      ("rtol", po::value<double>()->default_value(1e-8), "cvodes relative tolerance")
      ("atol", po::value<double>()->default_value(1e-10), "cvodes absolute tolerance")
      ("method", po::value<std::string>()->default_value("bdf"), "cvodes method: bdf | adams")
      ("max-rows", po::value<double>(), "refuse a run of more output rows than this (default 2e6)")
      ("set", po::value<std::vector<std::string>>()->composing(),
       "override a scalar of either file: vehicle.KEY.PATH=VALUE or maneuver.KEY.PATH=VALUE (repeatable)")
      ("out", po::value<std::string>()->required(), "output CSV file, or - for standard output");
  auto vm = parse("simulate", d, argc, argv, "--vehicle V --maneuver M --out FILE.csv|- [options]");
  const auto integ = vm["integrator"].as<std::string>();
  if (integ != "rk4" && integ != "cvodes")
    throw Usage("--integrator: expected rk4 or cvodes, got `" + integ + "`");
  const auto method = vm["method"].as<std::string>();
  if (method != "bdf" && method != "adams")
    throw Usage("--method: expected bdf or adams, got `" + method + "`");
  CvodesSettings cs;
  cs.rtol = vm["rtol"].as<double>();
  cs.atol = vm["atol"].as<double>();
  cs.bdf = method == "bdf";
  if (!(cs.rtol > 0) || !(cs.atol > 0) || !std::isfinite(cs.rtol) || !std::isfinite(cs.atol))
    throw Usage("--rtol and --atol: expected positive numbers");
  // Below about 100 units in the last place of a double CVODES cannot meet a relative tolerance.
  if (!(cs.rtol >= 1e-14 && cs.rtol <= 0.5))
    throw Usage("--rtol: expected 1e-14 to 0.5 (a double carries 16 digits), got " + std::to_string(cs.rtol));
  const auto ov = overrides_of(vm);
  const Vehicle veh = load_vehicle(resolve_vehicle(vm["vehicle"].as<std::string>()), ov);
  const Maneuver man = load_maneuver(resolve_maneuver(vm["maneuver"].as<std::string>()), veh, ov);
  SimSettings s;
  s.model = man.model.value_or(ModelKind::Revised);
  if (vm.count("model")) s.model = model_kind(vm);
  const auto mode = vm["mode"].as<std::string>();
  if (mode != "consistent" && mode != "listing")
    throw Usage("--mode: expected consistent or listing, got `" + mode + "`");
  s.mode = mode == "listing" ? Mode::Listing : Mode::Consistent;
  auto positive = [&](const char* k) -> std::optional<double> {
    if (!vm.count(k)) return std::nullopt;
    const double x = vm[k].as<double>();
    if (!(x > 0) || !std::isfinite(x)) throw Usage(std::string("--") + k + ": expected a positive number");
    return x;
  };
  s.dt = positive("dt");
  s.output_dt = positive("output-dt");
  s.duration = positive("duration");
  if (const auto mr = positive("max-rows")) s.max_rows = static_cast<size_t>(std::min(*mr, 1e15));
  const std::string out = vm["out"].as<std::string>();
  const bool to_stdout = out == "-";
  if (!to_stdout) check_output_file(out);
  check_run(man, s);
  if (subsim_parse_only) return 0;
  CvodesStats stats;
  const Trajectory<double> tr = integ == "cvodes" ? simulate_cvodes(veh, man, s, cs, &stats)
                                                  : simulate(veh, man, s);
  // With --out - the CSV is standard output and the summary goes to standard error.
  FILE* info = to_stdout ? stderr : stdout;
  if (to_stdout) {
    const std::string text = csv_text(tr);
    if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size() || std::fflush(stdout) != 0)
      throw OutputError({std::string("standard output: cannot write the trajectory: ") + std::strerror(errno)});
  } else {
    write_table(out, csv_text(tr), veh.units, man.name + " on " + veh.name + " (subsim simulate)");
  }
  const auto& last = tr.rows.back();
  std::fprintf(info, "%s on %s (%s, %s): %zu rows to %s; end t=%.2f s x=%.2f y=%.2f z=%.2f psi=%.2f deg u=%.3f\n",
              man.name.c_str(), veh.name.c_str(),
              s.model == ModelKind::Augmented ? "augmented" : "revised", mode.c_str(), tr.rows.size(),
              out.c_str(), last[cT], last[cX], last[cY], last[cZ], last[cPsi], last[cU]);
  if (integ == "cvodes")
    std::fprintf(info, "cvodes (%s, rtol %g, atol %g): %ld steps, %ld rhs evaluations, %ld restarts, %ld roots\n",
                method.c_str(), cs.rtol, cs.atol, stats.steps, stats.rhs_evals, stats.restarts, stats.roots);
  return 0;
}

// `subsim plot CSV...`: the trajectory figure of each simulate CSV, beside it (docs/cli.md).
int cmd_plot(int argc, char** argv) {
  po::options_description d("plot options");
  d.add_options()
      ("csv", po::value<std::vector<std::string>>()->composing(), "trajectory CSV (subsim simulate's; repeatable, or positional)")
      ("units", po::value<std::string>(), "si | fss: the CSV's units when it has no sidecar (NAME.csv.schema.json)")
      ("plot-format", po::value<std::string>()->default_value("png"), "png | svg");
  po::positional_options_description pos;
  pos.add("csv", -1);
  d.add_options()("help,h", "show this help")("version", "print subsim's version");
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc, argv).options(d).positional(pos).run(), vm);
    if (vm.count("help")) {
      std::cout << "usage: subsim plot CSV... [--plot-format png|svg] [--units si|fss]\n\n" << d << "\n";
      return 0;
    }
    if (vm.count("version")) {
      std::cout << "subsim " << subsim_version() << "\n";
      return 0;
    }
    po::notify(vm);
  } catch (const po::error& e) {
    throw Usage(std::string(e.what()) + " (see subsim plot --help)");
  }
  provenance_set_options(options_json("plot", vm));
  if (!vm.count("csv")) throw Usage("give at least one trajectory CSV (see subsim plot --help)");
  const PlotFormat fmt = plot_format(vm);
  std::optional<Units> given;
  if (vm.count("units")) {
    const auto u = vm["units"].as<std::string>();
    if (u != "si" && u != "fss") throw Usage("--units: expected si or fss, got `" + u + "`");
    given = u == "si" ? Units::SI : Units::FootSlugSecond;
  }
  struct Job {
    std::string csv, image, script;
  };
  std::vector<Job> jobs;
  for (const auto& csv : vm["csv"].as<std::vector<std::string>>()) {
    std::istringstream in(read_input_file(csv));
    std::string header;
    if (!std::getline(in, header)) throw InputError({csv + ": empty file; expected a trajectory CSV of subsim simulate"});
    if (header.rfind("t,x,y,z,phi,theta,psi,u,v,w", 0) != 0 || header.find("quat_norm") == std::string::npos)
      throw InputError({csv + ":1: not a trajectory CSV of subsim simulate (its header starts t,x,y,z,phi,... and has quat_norm)"});
    std::optional<Units> units = given;
    std::error_code ec;
    if (!units && std::filesystem::exists(csv + ".schema.json", ec)) {
      const std::string side = read_input_file(csv + ".schema.json");
      try {
        const auto j = nlohmann::json::parse(side);
        const std::string u = j.at("units").get<std::string>();
        units = u.rfind("si", 0) == 0 ? Units::SI : Units::FootSlugSecond;
      } catch (const std::exception& e) {
        throw InputError({csv + ".schema.json: expected a subsim table sidecar with `units` (" + std::string(e.what()) + ")"});
      }
    }
    if (!units) throw InputError({csv + ": no sidecar " + csv + ".schema.json to give the units; give --units si or fss"});
    const std::filesystem::path p(csv);
    const std::string image = (p.parent_path() / (p.stem().string() + "." + plot_extension(fmt))).string();
    const std::string png = (p.parent_path() / (p.stem().string() + ".png")).string();
    std::string script = trajectory_plot_script(csv, png, *units, p.stem().string());
    jobs.push_back({csv, image, plot_script_for(script, fmt)});
  }
  if (subsim_parse_only) return 0;
  for (const auto& j : jobs) {
    // gnuplot draws into a temporary beside the image, renamed over it when it has drawn.
    const std::filesystem::path img(j.image);
    const std::string tmp = (img.parent_path() / ("." + img.filename().string() + ".tmp." + std::to_string(::getpid()))).string();
    std::string script = j.script;
    const std::string out_line = "set output " + gnuplot_path(j.image) + "\n";
    const size_t at = script.find(out_line);
    if (at == std::string::npos) throw std::runtime_error("plot: the script has no output line");
    script.replace(at, out_line.size(), "set output " + gnuplot_path(tmp) + "\n");
    remove_stale_temporaries(j.image);
    const auto why = run_gnuplot_script("", "", script);
    if (why) {
      std::remove(tmp.c_str());
      throw InputError({"plot: " + *why + " (drawing " + j.csv + ")"});
    }
    if (std::rename(tmp.c_str(), j.image.c_str()) != 0) {
      std::remove(tmp.c_str());
      throw OutputError({j.image + ": cannot write the figure: " + std::strerror(errno)});
    }
    std::printf("%s\n", j.image.c_str());
  }
  return 0;
}

// `subsim estimate`: a vehicle file from a geometry file (docs/estimation.md).
int cmd_estimate(int argc, char** argv) {
  po::options_description d("estimate options");
  d.add_options()
      ("geometry", po::value<std::string>()->required(), "geometry file or shipped name (datasets/geometry)")
      ("out", po::value<std::string>()->required(), "the vehicle file to write");
  auto vm = parse("estimate", d, argc, argv, "--geometry G --out vehicle.yaml");
  const std::string out = vm["out"].as<std::string>();
  const Geometry g = load_geometry(resolve_geometry(vm["geometry"].as<std::string>()));
  check_output_file(out);
  if (subsim_parse_only) return 0;
  const Estimates e = estimate_coefficients(g);
  const std::string text = estimated_vehicle_yaml(g, e);
  // The file must load as a vehicle before it replaces anything.
  const std::string check = out + ".check.tmp";
  write_file_atomic(check, text);
  try {
    load_vehicle(check);
  } catch (...) {
    std::remove(check.c_str());
    throw;
  }
  std::remove(check.c_str());
  write_file_atomic(out, text);
  std::printf("estimate %s: %zu coefficients from the geometry to %s (hull volume %.6g, fin lift slope %.3g /rad)\n",
              g.name.c_str(), e.coefficients.size(), out.c_str(), e.volume, e.lift_slope);
  for (const auto& n : e.propeller_notes) std::printf("  propeller: %s\n", n.c_str());
  for (const auto& n : e.not_estimated) std::printf("  not estimated: %s\n", n.c_str());
  return 0;
}

int cmd_list(int argc, char** argv, bool vehicles) {
  po::options_description d(vehicles ? "vehicles options" : "maneuvers options");
  parse(vehicles ? "vehicles" : "maneuvers", d, argc, argv, "");
  const auto list = vehicles ? shipped_vehicles() : shipped_maneuvers();
  for (const auto& e : list) std::printf("%-22s %s\n", e.name.c_str(), e.description.c_str());
  return 0;
}

int cmd_describe(int argc, char** argv) {
  po::options_description d("describe options");
  d.add_options()
      ("vehicle", po::value<std::string>()->required(), "vehicle file or shipped name")
      ("set", po::value<std::vector<std::string>>()->composing(), "override: vehicle.KEY.PATH=VALUE")
      ("json", "print JSON instead of text");
  auto vm = parse("describe", d, argc, argv, "--vehicle V [--json]");
  const Vehicle v = load_vehicle(resolve_vehicle(vm["vehicle"].as<std::string>()), vehicle_overrides_of(vm, "describe"));
  const auto si = stability_indices(v);
  const double disp_volume = v.buoyancy / (v.constants.rho * v.constants.g);
  nlohmann::ordered_json j;
  j["name"] = v.name;
  j["file"] = v.file;
  j["units"] = v.units == Units::SI ? "si" : "fss";
  j["length"] = v.length;
  j["mass"] = v.mass();
  j["weight"] = v.weight;
  j["buoyancy"] = v.buoyancy;
  j["displacement_volume"] = disp_volume;
  j["displacement_mass"] = disp_volume * v.constants.rho;
  j["w_minus_b"] = v.weight - v.buoyancy;
  j["bg"] = {v.cg[0] - v.cb[0], v.cg[1] - v.cb[1], v.cg[2] - v.cb[2]};
  j["m_prime"] = si.m_prime;
  j["gv"] = si.gv;
  j["gh"] = si.gh;
  j["hull_stations"] = v.hull.size();
  // The autopilot tuning rule at the design speed (or 0.3 L/s): docs/maneuvers.md.
  const double u_tune = v.design_speed > 0 ? v.design_speed : 0.3 * v.length;
  const AutopilotGains tuned = tuned_autopilot_gains(v, u_tune);
  nlohmann::ordered_json jg;
  auto put_gains = [&](const char* name, const std::optional<PidGains>& g, double unit) {
    if (g) jg[name] = {{"kp", g->kp / unit}, {"ki", g->ki / unit}, {"kd", g->kd / unit}};
  };
  put_gains("heading", tuned.heading, 1.0);
  put_gains("pitch", tuned.pitch, 1.0);
  put_gains("depth", tuned.depth, kDegToRad);
  put_gains("roll", tuned.roll, 1.0);
  j["autopilot_gains_tuned"] = {{"speed", u_tune}, {"gains", jg}};
  if (vm.count("json")) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  const bool s = v.units == Units::SI;
  const char* L = s ? "m" : "ft";
  const char* F = s ? "N" : "lbf";
  std::printf("vehicle        %s (%s)\n", v.name.c_str(), v.file.c_str());
  std::printf("length         %.4f %s\n", v.length, L);
  std::printf("mass           %.6g %s\n", v.mass(), s ? "kg" : "slug");
  std::printf("displacement   %.6g %s^3 (%.6g %s)\n", disp_volume, L, disp_volume * v.constants.rho,
              s ? "kg" : "slug");
  std::printf("W - B          %.6g %s\n", v.weight - v.buoyancy, F);
  std::printf("BG (x, y, z)   %.6g, %.6g, %.6g %s\n", v.cg[0] - v.cb[0], v.cg[1] - v.cb[1],
              v.cg[2] - v.cb[2], L);
  std::printf("m'             %.6f\n", si.m_prime);
  std::printf("G_v (vertical) %.6f  (%s)\n", si.gv, si.gv > 0 ? "stable" : "unstable");
  std::printf("G_h (horizon.) %.6f  (%s)\n", si.gh, si.gh > 0 ? "stable" : "unstable");
  std::printf("autopilot gains by the tuning rule at %.4g %s (docs/maneuvers.md; as autopilot_gains:):\n", u_tune,
              s ? "m/s" : "ft/s");
  for (const auto& [name, g] : jg.items())
    std::printf("  %-8s {kp: %.4g, ki: %.4g, kd: %.4g}\n", name.c_str(), g["kp"].get<double>(), g["ki"].get<double>(),
                g["kd"].get<double>());
  return 0;
}


int cmd_thesis_report(int argc, char** argv) {
  po::options_description d("thesis-report options");
  d.add_options()
      ("vehicle", po::value<std::string>()->default_value("uuv_representative"), "vehicle file or shipped name")
      ("set", po::value<std::vector<std::string>>()->composing(), "override: vehicle.KEY.PATH=VALUE")
      ("no-plots", "do not run gnuplot")
      ("plot-format", po::value<std::string>()->default_value("png"), "figures as png | svg")
      ("out", po::value<std::string>()->required(), "output folder (created if missing; replaced whole when it holds a previous report of this command)")
      ("force", "replace --out even when it is a folder that is not a previous report of this command (never one that holds an input)");
  auto vm = parse("thesis-report", d, argc, argv, "--out DIR [--vehicle V]");
  const Vehicle v = load_vehicle(resolve_vehicle(vm["vehicle"].as<std::string>()), vehicle_overrides_of(vm, "thesis-report"));
  const std::string out = vm["out"].as<std::string>();
  ReportDir rd(out, "thesis-report", vm.count("force") > 0);  // checked before any work; written as a whole at the end
  if (subsim_parse_only) return 0;
  const auto cases = run_thesis_cases(v, datasets_dir() + "/maneuvers");
  const auto claims = evaluate_thesis_claims(cases);
  const auto diffs = mode_differences(cases);
  rd.begin();
  for (const auto& c : cases) {
    for (const auto& [suffix, tr] : {std::pair<const char*, const Trajectory<double>*>{"_revised", &c.revised},
                                     {"_augmented", &c.augmented},
                                     {"_revised_listing", &c.revised_listing},
                                     {"_augmented_listing", &c.augmented_listing}})
      write_table(rd, c.maneuver + suffix + ".csv", csv_text(*tr), v.units,
                  c.maneuver + " on " + v.name + ", " + (suffix + 1) + " (subsim thesis-report)");
  }
  rd.write("plots.gp", plot_script_for(thesis_gnuplot_script(cases, v.units), plot_format(vm)));
  rd.write("summary.md", thesis_summary_markdown(v, claims, diffs));
  draw_and_commit(rd, vm, "thesis-report");
  int holds = 0;
  for (const auto& c : claims) holds += c.holds;
  std::printf("thesis-report on %s: %d of %zu claims hold; summary in %s/summary.md\n",
              v.name.c_str(), holds, claims.size(), out.c_str());
  for (const auto& c : claims)
    std::printf("  %-6s %-13s %-4s %s\n", c.id.c_str(), c.maneuver.c_str(), c.holds ? "yes" : "NO",
                c.measured.c_str());
  return 0;
}

int cmd_verify(int argc, char** argv) {
  po::options_description d("verify options");
  d.add_options()
      ("vehicle", po::value<std::string>()->required(), "vehicle file or shipped name")
      ("maneuver", po::value<std::string>()->required(), "maneuver file or shipped name")
      ("model", po::value<std::string>()->default_value("revised"), "revised | augmented")
      ("params", po::value<std::string>()->default_value("YVU,NRU,ZWU,MQU"),
       "comma-separated coefficients for the sensitivity check (empty: skip it)")
      ("duration", po::value<double>(), "run length in s (default: the maneuver's)")
      ("set", po::value<std::vector<std::string>>()->composing(), "override: DOC.KEY.PATH=VALUE")
      ("no-plots", "do not run gnuplot")
      ("plot-format", po::value<std::string>()->default_value("png"), "figures as png | svg")
      ("out", po::value<std::string>()->required(), "output folder (created if missing; replaced whole when it holds a previous report of this command)")
      ("force", "replace --out even when it is a folder that is not a previous report of this command (never one that holds an input)");
  auto vm = parse("verify", d, argc, argv, "--vehicle V --maneuver M --out DIR [options]");
  const auto ov = overrides_of(vm);
  const Vehicle veh = load_vehicle(resolve_vehicle(vm["vehicle"].as<std::string>()), ov);
  const Maneuver man = load_maneuver(resolve_maneuver(vm["maneuver"].as<std::string>()), veh, ov);
  VerifySettings vs;
  vs.sim.model = model_kind(vm);
  if (vm.count("duration")) {
    const double x = vm["duration"].as<double>();
    if (!(x > 0) || !std::isfinite(x)) throw Usage("--duration: expected a positive number");
    vs.sim.duration = x;
  }
  for (const auto& name : parse_name_list(vm["params"].as<std::string>(), "--params", true)) {
    if (!term_id(name)) throw Usage("--params: unknown coefficient `" + name + "`");
    vs.params.push_back(name);
  }
  const std::string out = vm["out"].as<std::string>();
  ReportDir rd(out, "verify", vm.count("force") > 0);
  if (subsim_parse_only) return 0;
  const VerifyReport rep = run_verification(veh, man, vs);
  rd.begin();
  rd.write("report.md", rep.markdown);
  rd.write("report.json", rep.json.dump(2) + "\n");
  rd.write("convergence.dat", rep.convergence_dat);
  rd.write("work_precision.dat", rep.work_precision_dat);
  rd.write("plots.gp", plot_script_for(rep.plots_gp, plot_format(vm)));
  draw_and_commit(rd, vm, "verify");
  std::printf("verify %s on %s: report in %s/report.md\n", man.name.c_str(), veh.name.c_str(),
              out.c_str());
  for (const auto& c : rep.json["rk4_convergence"])
    if (!c["error"].is_null())
      std::printf("  RK4 dt %-7g error %-10.3g order %s\n", c["dt"].get<double>(),
                  c["error"].get<double>(), c["order"].is_null() ? "" : std::to_string(c["order"].get<double>()).c_str());
  return 0;
}

int cmd_synthesize(int argc, char** argv) {
  po::options_description d("synthesize options");
  d.add_options()
      ("vehicle", po::value<std::string>()->required(), "vehicle file or shipped name (the truth)")
      ("maneuver", po::value<std::string>()->required(), "maneuver file or shipped name")
      ("model", po::value<std::string>()->default_value("revised"), "revised | augmented")
      ("sensors", po::value<std::string>()->default_value("ins_dvl_depth"), "sensor file or shipped name")
      ("seed", po::value<std::uint64_t>()->default_value(1), "random seed")
      ("duration", po::value<double>(), "run length in s (default: the maneuver's)")
      ("set", po::value<std::vector<std::string>>()->composing(), "override: DOC.KEY.PATH=VALUE")
      ("out", po::value<std::string>()->required(), "output CSV (t and the sensed channels)");
  auto vm = parse("synthesize", d, argc, argv, "--vehicle V --maneuver M --out trial.csv [options]");
  const auto ov = overrides_of(vm);
  const Vehicle veh = load_vehicle(resolve_vehicle(vm["vehicle"].as<std::string>()), ov);
  const Maneuver man = load_maneuver(resolve_maneuver(vm["maneuver"].as<std::string>()), veh, ov);
  const SensorModel sm = load_sensors(resolve_sensors(vm["sensors"].as<std::string>()), veh);
  SimSettings s;
  s.model = model_kind(vm);
  if (vm.count("duration")) s.duration = vm["duration"].as<double>();
  const std::string out = vm["out"].as<std::string>();
  check_output_file(out);
  check_run(man, s);
  if (subsim_parse_only) return 0;
  const Measurements m = synthesize(veh, man, s, sm, vm["seed"].as<std::uint64_t>());
  write_table(out, measurements_csv(m), veh.units,
              "synthetic trial: " + man.name + " on " + veh.name + " sensed by " + sm.name + " (subsim synthesize)");
  std::printf("%s on %s sensed by %s (seed %llu): %zu sample times, %zu channels, %zu empty cells (not sampled or dropped) to %s\n",
              man.name.c_str(), veh.name.c_str(), sm.name.c_str(),
              static_cast<unsigned long long>(vm["seed"].as<std::uint64_t>()), m.t.size(),
              m.channels.size(), m.missing(), out.c_str());
  return 0;
}

int cmd_fit(int argc, char** argv) {
  po::options_description d("fit options");
  d.add_options()
      ("config", po::value<std::string>(), "fit file with every option (docs/fitting.md); the options below override it")
      ("vehicle", po::value<std::string>(), "vehicle file or shipped name (the starting values)")
      ("trial", po::value<std::vector<std::string>>()->composing(),
       "MANEUVER=DATA.csv: a maneuver (file or shipped name) and its measurements (repeatable; added to the fit file's)")
      ("map", po::value<std::vector<std::string>>()->composing(),
       "CHANNEL[:UNIT]=EXPR: a channel (or t) of the --trial logs from their columns, e.g. psi=heading_deg, "
       "z:ft=depth_ft, dr=0.5*upper+0.5*lower, t=time-1000 (repeatable)")
      ("time-zero", po::value<std::string>(), "first: shift each --trial log's time so that its first row is t = 0")
      ("clip", "leave out samples outside the simulated span instead of refusing them")
      ("free", po::value<std::string>(), "comma-separated coefficients to fit (replaces the fit file's)")
      ("sensors", po::value<std::string>(), "take each channel's σ and sensor position from this sensor file or shipped name")
      ("priors-from", po::value<std::string>(),
       "a Gaussian prior on each free coefficient from this vehicle file's `priors:` (subsim estimate's): mean its value, σ its method's error")
      ("sigma", po::value<std::vector<std::string>>()->composing(),
       "CHANNEL=VALUE: measurement σ of a channel in its output unit (default 1, or --sensors; repeatable)")
      ("loss", po::value<std::string>(), "robust loss per sample: none | huber | cauchy | soft_l1 (threshold: --loss-scale)")
      ("loss-scale", po::value<double>(), "the robust loss's threshold in σ (default 1.5)")
      ("huber", po::value<double>(), "Huber loss per sample with this threshold in σ (= --loss huber --loss-scale H)")
      ("model", po::value<std::string>(), "revised | augmented (default revised)")
      ("max-iterations", po::value<int>(), "Ceres iterations (default 100)")
      ("duration", po::value<double>(), "fit the first S seconds of every trial (default: each log's span)")
      ("set", po::value<std::vector<std::string>>()->composing(), "override: DOC.KEY.PATH=VALUE (added to the fit file's)")
      ("tie", po::value<std::vector<std::string>>()->composing(),
       "COEF=LEADER or COEF=FACTOR*LEADER: hold COEF at a multiple of the free LEADER (repeatable)")
      ("bias", po::value<std::string>(), "comma-separated channels whose constant sensor bias is estimated per trial")
      ("current", po::value<std::string>(), "water current estimated per trial: north,east or north,east,down")
      ("initial-state", po::value<std::string>(), "comma-separated initial-state offsets estimated per trial (u v w p q r phi theta psi z)")
      ("inputs", po::value<std::string>(), "logged channels that drive the simulation: dr,dss,dsp,db,rpm or none (default: the control-surface angles the trials have)")
      ("segment", po::value<double>(), "multiple shooting: segments of S seconds, each from its own estimated start state")
      ("multistart", po::value<int>(), "also fit from N starts of a Latin hypercube inside the bounds; report the best")
      ("seed", po::value<std::uint64_t>(), "seed of the multistart design (default 1)")
      ("cross-validate", "leave-one-trial-out prediction error per channel")
      ("strict", "exit with code 5 when the goodness of fit is a misfit (code 4 when the fit did not converge)")
      ("no-plots", "do not run gnuplot")
      ("plot-format", po::value<std::string>()->default_value("png"), "figures as png | svg")
      ("verbose", "print Ceres's own table per iteration (on standard error)")
      ("progress", "one line per iteration on stderr even when it is not a terminal")
      ("out", po::value<std::string>()->required(), "output folder (created if missing; replaced whole when it holds a previous report of this command)")
      ("force", "replace --out even when it is a folder that is not a previous report of this command (never one that holds an input)");
  auto vm = parse("fit", d, argc, argv, "(--config fit.yaml | --vehicle V --trial M=DATA.csv --free NAMES) --out DIR [options]");
  FitConfig cfg;
  if (vm.count("config")) cfg = load_fit_config(vm["config"].as<std::string>());
  if (vm.count("vehicle")) cfg.vehicle = vm["vehicle"].as<std::string>();
  if (cfg.vehicle.empty()) throw Usage("give --vehicle or a fit file with `vehicle:`");
  if (vm.count("set"))
    for (const auto& e : vm["set"].as<std::vector<std::string>>()) cfg.set.push_back(e);
  MeasurementFormat cli_format;
  if (vm.count("map"))
    for (const auto& e : vm["map"].as<std::vector<std::string>>()) cli_format.mappings.push_back(parse_mapping(e, "--map"));
  if (vm.count("time-zero")) {
    if (vm["time-zero"].as<std::string>() != "first") throw Usage("--time-zero: expected `first`");
    cli_format.time_zero_first = true;
  }
  if (vm.count("trial"))
    for (const auto& spec : vm["trial"].as<std::vector<std::string>>()) {
      const auto eq = spec.find('=');
      if (eq == std::string::npos) throw Usage("--trial: expected MANEUVER=DATA.csv, got `" + spec + "`");
      cfg.trials.push_back({spec.substr(0, eq), spec.substr(eq + 1), cli_format, {}});
    }
  if (cfg.trials.empty()) throw Usage("give at least one --trial or a fit file with `trials:`");
  if (vm.count("free")) {
    cfg.free.clear();
    for (const auto& n : parse_name_list(vm["free"].as<std::string>(), "--free")) {
      if (!term_id(n)) throw Usage("--free: unknown coefficient `" + n + "`");
      FreeCoefficient c;
      c.name = n;
      cfg.free.push_back(c);
    }
  }
  if (cfg.free.empty()) throw Usage("give --free or a fit file with `free:`");
  if (vm.count("sensors")) cfg.sensors = vm["sensors"].as<std::string>();
  if (vm.count("priors-from")) cfg.priors_from = vm["priors-from"].as<std::string>();
  if (vm.count("sigma")) {
    std::vector<Column> given;
    for (const auto& e : vm["sigma"].as<std::vector<std::string>>()) {
      const auto eq = e.find('=');
      const auto c = eq == std::string::npos ? std::nullopt : column_of(e.substr(0, eq));
      if (!c) throw Usage("--sigma: expected CHANNEL=VALUE with a subsim channel, got `" + e + "`");
      char* end = nullptr;
      const std::string num = e.substr(eq + 1);
      const double v = std::strtod(num.c_str(), &end);
      if (num.empty() || *end != '\0' || !(v > 0) || !std::isfinite(v)) throw Usage("--sigma " + e + ": expected a positive value");
      if (std::find(given.begin(), given.end(), *c) != given.end())
        throw Usage("--sigma: `" + e.substr(0, eq) + "` is given twice; give each channel's σ once");
      given.push_back(*c);
      cfg.sigma[*c] = v;
    }
  }
  if (vm.count("huber") && vm.count("loss")) throw Usage("give either --huber or --loss");
  if (vm.count("huber")) cfg.loss = parse_loss("huber", vm["huber"].as<double>(), "--huber");
  if (vm.count("loss"))
    cfg.loss = parse_loss(vm["loss"].as<std::string>(), vm.count("loss-scale") ? vm["loss-scale"].as<double>() : 1.5, "--loss");
  else if (vm.count("loss-scale"))
    throw Usage("--loss-scale needs --loss");
  if (vm.count("max-iterations")) cfg.max_iterations = vm["max-iterations"].as<int>();
  if (cfg.max_iterations && *cfg.max_iterations < 0) throw Usage("--max-iterations: expected a count >= 0");
  if (vm.count("model")) cfg.model = model_kind(vm);
  if (vm.count("duration")) cfg.duration = vm["duration"].as<double>();
  if (cfg.duration && (!(*cfg.duration > 0) || !std::isfinite(*cfg.duration)))
    throw Usage("--duration: expected a positive number");
  if (vm.count("tie"))
    for (const auto& e : vm["tie"].as<std::vector<std::string>>()) cfg.ties.push_back(parse_tie(e, "--tie"));
  if (vm.count("bias")) cfg.bias = parse_channel_list(vm["bias"].as<std::string>(), "--bias");
  if (vm.count("current")) cfg.current = parse_current(vm["current"].as<std::string>(), "--current");
  if (vm.count("initial-state")) cfg.initial_state = parse_initial_state(vm["initial-state"].as<std::string>(), "--initial-state");
  if (vm.count("inputs")) cfg.inputs = parse_inputs(vm["inputs"].as<std::string>(), "--inputs");
  if (vm.count("clip")) cfg.clip = true;
  if (vm.count("segment")) cfg.segment = vm["segment"].as<double>();
  if (cfg.segment && (!(*cfg.segment > 0) || !std::isfinite(*cfg.segment)))
    throw Usage("--segment: expected a positive number of seconds");
  if (vm.count("multistart")) cfg.multistart = vm["multistart"].as<int>();
  if (vm.count("seed")) cfg.seed = vm["seed"].as<std::uint64_t>();
  if (vm.count("cross-validate")) cfg.cross_validate = true;
  if (cfg.multistart && *cfg.multistart < 1) throw Usage("--multistart: expected at least 1");
  if (cfg.cross_validate && cfg.trials.size() < 2) throw Usage("--cross-validate: needs at least 2 trials");
  PreparedFit prep = prepare_fit(cfg);
  const std::string& vpath = prep.vehicle_path;
  const std::vector<Override>& ov = prep.overrides;
  const Vehicle& veh = prep.vehicle;
  const std::vector<FitTrial>& trials = prep.trials;
  FitSettings& s = prep.settings;
  if (!prep.without_prior.empty()) {
    std::string names;
    for (const auto& n : prep.without_prior) names += (names.empty() ? "" : ", ") + n;
    std::fprintf(stderr, "fit: note: %s has no prior for %s (fitted without one)\n", cfg.priors_from->c_str(), names.c_str());
  }
  s.verbose = vm.count("verbose") > 0;
  s.progress = vm.count("progress") > 0 || isatty(fileno(stderr));
  // The output folder must be writable before any work (a fit can take minutes).
  const std::string out = vm["out"].as<std::string>();
  ReportDir rd(out, "fit", vm.count("force") > 0);
  if (subsim_parse_only) return 0;
  std::optional<Multistart> ms;
  const FitResult r = run_fit(veh, trials, s, cfg.multistart, cfg.seed.value_or(1), &ms);
  nlohmann::ordered_json report = fit_report_json(r, veh);
  std::string md = fit_report_markdown(r, veh);
  if (ms) {
    report["multistart"] = multistart_json(*ms);
    md += multistart_markdown(*ms);
    std::printf("multistart: %zu fits, %zu distinct optima among the converged; reporting the best, start %zu (cost %.6g)\n",
                ms->fits.size(), ms->distinct, ms->best, r.cost_final);
  }
  if (cfg.cross_validate) {
    const auto cv = cross_validate(veh, trials, s, r);
    report["cross_validation"] = cross_validation_json(cv);
    md += cross_validation_markdown(cv);
  }
  std::vector<TrialCurves> curves;
  for (const auto& t : trials) curves.push_back(trial_curves(veh, t, s, r));
  rd.begin();
  for (const auto& c : curves)
    write_table(rd, "fit_" + c.trial + ".csv", trial_curves_csv(c), veh.units,
                "trial " + c.trial + ": measured, starting and fitted channels at the sample times (subsim fit)");
  rd.write("plots.gp", plot_script_for(fit_plots_gp(curves, veh.units), plot_format(vm)));
  std::vector<std::string> header = {"Fitted vehicle: " + vpath + " with the estimates of the report.json beside this file.",
                                     r.goodness.misfit ? "The fit is a MISFIT (report.md): use these values with care."
                                                       : "Goodness of fit: consistent (report.md)."};
  for (const auto& e : cfg.set) header.push_back("--set " + e + " applied.");
  const std::string fitted = fitted_vehicle_yaml(vpath, ov, veh, fitted_values(r, s), header);
  // The fitted vehicle's identity, checked by predict (an edited file is not the fit).
  report["fitted_vehicle"] = fitted_vehicle_record(fitted);
  rd.write("report.json", report.dump(2) + "\n");
  rd.write("report.md", md);
  rd.write("fitted_vehicle.yaml", fitted);
  draw_and_commit(rd, vm, "fit");
  std::printf("fit: %s after %d iterations, cost %.6g -> %.6g; report in %s/report.md\n",
              r.converged ? "converged" : "NOT converged", r.iterations, r.cost_initial, r.cost_final, out.c_str());
  std::printf("%s\n", verdict_line(r).c_str());
  for (const auto& why : r.goodness.reasons) std::printf("  %s\n", why.c_str());
  for (const auto& t : r.trials)
    for (const auto& f : t.initial_from_log) std::printf("  %s: start %s\n", t.trial.c_str(), f.c_str());
  for (size_t k = 0; k < r.names.size(); ++k) {
    std::printf("  %-8s %.8g -> %.8g ± %.3g", r.names[k].c_str(), r.initial[k], r.estimate[k], r.std_error[k]);
    if (r.goodness.misfit) std::printf(" (inflated ± %.3g)", r.std_error[k] * r.goodness.inflation);
    if (k < r.prior_sigma.size() && std::isfinite(r.prior_sigma[k]))
      std::printf("  (prior %.6g ± %.3g)", r.prior_mean[k], r.prior_sigma[k]);
    std::printf("%s\n", unidentifiable(r, k) ? "  (not determined)" : "");
  }
  for (const auto& c : r.combinations)
    std::printf("  %s is determined: %.6g ± %.3g\n", combination_text(c).c_str(), c.value, c.std_error);
  for (size_t k = 0; k < r.tied_names.size(); ++k)
    std::printf("  %-8s %.8g (tied)\n", r.tied_names[k].c_str(), r.tied_values[k]);
  for (const auto& p : r.trial_parameters)
    std::printf("  %s:%s %.6g ± %.3g\n", p.trial.c_str(), p.name.c_str(), p.estimate, p.std_error);
  if (!r.converged) return kExitNotConverged;
  if (r.goodness.misfit && vm.count("strict")) return kExitMisfit;
  return 0;
}

int cmd_sensitivity(int argc, char** argv) {
  po::options_description d("sensitivity options");
  d.add_options()
      ("config", po::value<std::string>(), "study file with every option (docs/sensitivity.md); the options below override it")
      ("vehicle", po::value<std::string>(), "vehicle file or shipped name")
      ("maneuver", po::value<std::string>(), "maneuver file or shipped name")
      ("method", po::value<std::string>(), "oat | local | morris | sobol (default oat)")
      ("model", po::value<std::string>(), "revised | augmented (default revised)")
      ("params", po::value<std::string>(), "comma-separated coefficients (default: every nonzero one the model uses)")
      ("metrics", po::value<std::string>(), "comma-separated metrics (default: the maneuver kind's, docs/sensitivity.md)")
      ("kind", po::value<std::string>(), "maneuver kind for the default metrics (default: inferred)")
      ("percent", po::value<double>(), "oat step and morris/sobol half-range in % of each value (default 10)")
      ("trajectories", po::value<int>(), "morris: trajectories r (default 10)")
      ("levels", po::value<int>(), "morris: grid levels, even (default 4)")
      ("samples", po::value<int>(), "sobol: base samples N, runs N (k + 2) (default 512)")
      ("replicates", po::value<int>(), "sobol: randomised replicates R, N/R samples each; the intervals come from them (default 8)")
      ("bootstrap", po::value<int>(), "resamples for the 95 % intervals of morris, and of sobol with --replicates 1 (default 500)")
      ("seed", po::value<std::uint64_t>(), "random seed of the Morris design and the bootstrap (default 1)")
      ("max-runs", po::value<double>(), "refuse a study of more runs than this (default 1e7)")
      ("threads", po::value<int>(), "worker threads (default: every core); results do not depend on it")
      ("duration", po::value<double>(), "run length in s (default: the maneuver's)")
      ("set", po::value<std::vector<std::string>>()->composing(), "override: DOC.KEY.PATH=VALUE")
      ("progress", "show a progress bar on stderr even when it is not a terminal")
      ("no-plots", "do not run gnuplot")
      ("plot-format", po::value<std::string>()->default_value("png"), "figures as png | svg")
      ("out", po::value<std::string>()->required(), "output folder (created if missing; replaced whole when it holds a previous report of this command)")
      ("force", "replace --out even when it is a folder that is not a previous report of this command (never one that holds an input)");
  auto vm = parse("sensitivity", d, argc, argv,
                  "(--config study.yaml | --vehicle V --maneuver M) --method oat|local|morris|sobol --out DIR [options]");
  SensConfig cfg;
  if (vm.count("config")) cfg = load_sensitivity_config(vm["config"].as<std::string>());
  SensSettings s = cfg.settings;
  if (vm.count("vehicle")) cfg.vehicle = vm["vehicle"].as<std::string>();
  if (vm.count("maneuver")) cfg.maneuver = vm["maneuver"].as<std::string>();
  if (!cfg.vehicle) throw Usage("give --vehicle or a study file with `vehicle:`");
  if (!cfg.maneuver) throw Usage("give --maneuver or a study file with `maneuver:`");
  if (vm.count("method")) {
    const auto m = method_of_name(vm["method"].as<std::string>());
    if (!m) throw Usage("--method: expected oat, local, morris or sobol, got `" + vm["method"].as<std::string>() + "`");
    s.method = *m;
  }
  s.sim.model = vm.count("model") ? model_kind(vm) : cfg.model.value_or(ModelKind::Revised);
  if (vm.count("params")) s.params = parse_name_list(vm["params"].as<std::string>(), "--params");
  if (vm.count("metrics")) s.metrics = parse_name_list(vm["metrics"].as<std::string>(), "--metrics");
  if (vm.count("kind")) {
    s.kind = kind_of_name(vm["kind"].as<std::string>());
    if (!s.kind) throw Usage("--kind: expected turn, turn_reversal, zigzag, vertical_zigzag, depth_change, crashback, rise, sink, heading_change or generic");
  }
  if (vm.count("percent")) s.percent = vm["percent"].as<double>();
  if (vm.count("trajectories")) s.trajectories = vm["trajectories"].as<int>();
  if (vm.count("levels")) s.levels = vm["levels"].as<int>();
  if (vm.count("samples")) {
    const int n = vm["samples"].as<int>();
    if (n < 8) throw Usage("--samples: expected at least 8");
    s.samples = static_cast<size_t>(n);
  }
  if (vm.count("max-runs")) {
    const double x = vm["max-runs"].as<double>();
    if (!(x >= 1) || !std::isfinite(x)) throw Usage("--max-runs: expected a positive number");
    s.max_runs = x;
  }
  if (vm.count("bootstrap")) s.bootstrap = vm["bootstrap"].as<int>();
  if (vm.count("replicates")) {
    s.replicates = vm["replicates"].as<int>();
    if (s.replicates < 1) throw Usage("--replicates: expected a count >= 1");
  }
  if (vm.count("seed")) s.seed = vm["seed"].as<std::uint64_t>();
  if (vm.count("threads")) s.threads = vm["threads"].as<int>();
  if (s.threads < 0) throw Usage("--threads: expected 0 (every core) or a positive count");
  if (vm.count("duration")) cfg.duration = vm["duration"].as<double>();
  if (cfg.duration) {
    if (!(*cfg.duration > 0) || !std::isfinite(*cfg.duration)) throw Usage("--duration: expected a positive number");
    s.sim.duration = *cfg.duration;
  }
  s.progress = vm.count("progress") > 0 || isatty(fileno(stderr));
  const auto ov = overrides_of(vm);
  const Vehicle veh = load_vehicle(resolve_vehicle(*cfg.vehicle), ov);
  const Maneuver man = load_maneuver(resolve_maneuver(*cfg.maneuver), veh, ov);
  // As `simulate`: --model, else the study file's, else the maneuver's `model:`.
  if (!vm.count("model") && !cfg.model && man.model) s.sim.model = *man.model;
  const std::string out = vm["out"].as<std::string>();
  ReportDir rd(out, "sensitivity", vm.count("force") > 0);  // checked before the study, written as a whole after it
  if (subsim_parse_only) return 0;
  const auto t0 = std::chrono::steady_clock::now();
  const SensResult r = run_sensitivity(veh, man, s);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rd.begin();
  rd.write("report.json", sensitivity_report_json(r).dump(2) + "\n");
  rd.write("report.md", sensitivity_report_markdown(r));
  for (const auto& [name, text] : sensitivity_plot_files(r)) {
    if (is_csv(name))
      write_table(rd, name, text, veh.units, "local sensitivities of " + man.name + " on " + veh.name + " (subsim sensitivity)");
    else
      rd.write(name, name == "plots.gp" ? plot_script_for(text, plot_format(vm)) : text);
  }
  draw_and_commit(rd, vm, "sensitivity");
  std::printf("sensitivity %s of %s on %s (%s): %zu parameters, %zu runs (%zu failed or undefined) in %.1f s on %d threads; report in %s/report.md\n",
              method_name(r.method), man.name.c_str(), veh.name.c_str(), kind_name(r.kind), r.params.size(), r.runs,
              r.failures.size(), secs, resolve_threads(s.threads), out.c_str());
  for (size_t k = 0; k < r.metrics.size(); ++k) {
    const auto idx = ranking(r, k);
    std::printf("  %-20s", metric_table()[static_cast<int>(r.metrics[k])].name);
    for (size_t n = 0; n < idx.size() && n < 4; ++n)
      std::printf(" %s (%.3g)", r.params[idx[n]].name.c_str(), rank_value(r, k, idx[n]));
    std::printf("\n");
  }
  return 0;
}


int cmd_predict(int argc, char** argv) {
  po::options_description d("predict options");
  d.add_options()
      ("fit", po::value<std::string>()->required(), "output folder of `subsim fit` (its report.json and fitted_vehicle.yaml)")
      ("maneuver", po::value<std::string>()->required(), "maneuver file or shipped name to predict")
      ("samples", po::value<int>()->default_value(200), "coefficient vectors drawn from the fit's Gaussian")
      ("seed", po::value<std::uint64_t>()->default_value(1), "seed of the draws")
      ("threads", po::value<int>(), "worker threads (default: every core); results do not depend on it")
      ("model", po::value<std::string>(), "revised | augmented (default: the fit's)")
      ("metrics", po::value<std::string>(), "comma-separated metrics (default: the maneuver kind's, docs/sensitivity.md)")
      ("kind", po::value<std::string>(), "maneuver kind for the default metrics (default: inferred)")
      ("duration", po::value<double>(), "run length in s (default: the maneuver's)")
      ("set", po::value<std::vector<std::string>>()->composing(), "override: DOC.KEY.PATH=VALUE (not of a fitted coefficient)")
      ("progress", "show a progress bar on stderr even when it is not a terminal")
      ("no-plots", "do not run gnuplot")
      ("plot-format", po::value<std::string>()->default_value("png"), "figures as png | svg")
      ("out", po::value<std::string>()->required(), "output folder (created if missing; replaced whole when it holds a previous report of this command)")
      ("force", "replace --out even when it is a folder that is not a previous report of this command (never one that holds an input)");
  auto vm = parse("predict", d, argc, argv, "--fit FIT_DIR --maneuver M --out DIR [--samples N] [--seed S] [options]");
  PredictSettings s;
  const int n = vm["samples"].as<int>();
  if (n < 2) throw Usage("--samples: expected at least 2");
  s.samples = static_cast<size_t>(n);
  s.seed = vm["seed"].as<std::uint64_t>();
  if (vm.count("threads")) s.threads = vm["threads"].as<int>();
  if (s.threads < 0) throw Usage("--threads: expected 0 (every core) or a positive count");
  if (vm.count("metrics")) s.metrics = parse_name_list(vm["metrics"].as<std::string>(), "--metrics");
  if (vm.count("kind")) {
    s.kind = kind_of_name(vm["kind"].as<std::string>());
    if (!s.kind) throw Usage("--kind: expected turn, turn_reversal, zigzag, vertical_zigzag, depth_change, crashback, rise, sink, heading_change or generic");
  }
  if (vm.count("duration")) {
    const double t = vm["duration"].as<double>();
    if (!(t > 0) || !std::isfinite(t)) throw Usage("--duration: expected a positive number");
    s.sim.duration = t;
  }
  s.progress = vm.count("progress") > 0 || isatty(fileno(stderr));
  const FitPosterior post = load_fit_posterior(vm["fit"].as<std::string>());
  const auto ov = overrides_of(vm);
  const Vehicle veh = load_vehicle(post.vehicle_path, ov);
  const Maneuver man = load_maneuver(resolve_maneuver(vm["maneuver"].as<std::string>()), veh, ov);
  // --model, else the fit's (its coefficients belong to that model), else the maneuver's.
  s.sim.model = vm.count("model") ? model_kind(vm) : post.model ? *post.model : man.model.value_or(ModelKind::Revised);
  if (!vm.count("model") && post.model && man.model && *man.model != *post.model)
    std::fprintf(stderr, "predict: the maneuver asks for the %s model; the fit's, %s, is used (--model overrides)\n",
                 *man.model == ModelKind::Augmented ? "augmented" : "revised", *post.model == ModelKind::Augmented ? "augmented" : "revised");
  check_posterior(post, veh);
  const std::string out = vm["out"].as<std::string>();
  ReportDir rd(out, "predict", vm.count("force") > 0);
  if (subsim_parse_only) return 0;
  if (!post.held.empty()) {
    std::fprintf(stderr, "predict: not determined by the fit, held at their fitted-vehicle values (not in the bands):");
    for (const auto& h : post.held) std::fprintf(stderr, " %s", h.c_str());
    std::fprintf(stderr, "\n");
  }
  const auto t0 = std::chrono::steady_clock::now();
  const PredictResult r = run_prediction(veh, man, post, s);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rd.begin();
  rd.write("report.json", prediction_report_json(r, post).dump(2) + "\n");
  rd.write("report.md", prediction_report_markdown(r, post));
  for (const auto& [name, text] : prediction_files(r)) {
    if (is_csv(name))
      write_table(rd, name, text, veh.units,
                  man.name + " on " + veh.name + (name == "bands.csv" ? ": prediction bands" : ": Monte-Carlo samples") +
                      " (subsim predict)");
    else
      rd.write(name, name == "plots.gp" ? plot_script_for(text, plot_format(vm)) : text);
  }
  draw_and_commit(rd, vm, "predict");
  std::printf("predict %s with %s (%s model): %zu draws%s, %zu reached the end, in %.1f s on %d threads; report in %s/report.md\n",
              man.name.c_str(), veh.name.c_str(), r.model == ModelKind::Augmented ? "augmented" : "revised", r.samples,
              post.misfit ? " (sigma inflated: the fit is a misfit)" : "", r.runs_ok, secs, resolve_threads(s.threads), out.c_str());
  for (const auto& m : r.metrics)
    std::printf("  %-20s %.6g ± %.3g %s (5-95 %%: %.6g – %.6g; linearised ± %s)\n", metric_table()[static_cast<int>(m.metric)].name,
                m.mean, m.sd, metric_table()[static_cast<int>(m.metric)].unit, m.p05, m.p95,
                std::isfinite(m.sd_linear) ? std::to_string(m.sd_linear).c_str() : "— (an error norm)");
  return 0;
}

}  // namespace

namespace {
int run_command(const std::string& cmd, int argc, char** argv);
}  // namespace

// The whole command line as a function (apps/main.cc calls it; the option fuzzer too). With
// subsim_parse_only set, each command stops after its options and inputs are read and checked,
// before its work.
bool subsim_parse_only = false;

int subsim_run(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "--version") {
    std::cout << "subsim " << subsim_version() << "\n";
    return 0;
  }
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h" ||
      std::string(argv[1]) == "help") {
    std::cout << kTopHelp;
    return argc < 2 ? kExitBadInput : 0;
  }
  const std::string cmd = argv[1];
  forget_inputs();  // a run of its own (the option fuzzer runs many in one process)
  for (int i = 1; i < argc; ++i)
    if (const auto bad = first_invalid_utf8(argv[i])) {
      std::cerr << "error: argument " << i << ": byte " << *bad + 1
                << " is not UTF-8; subsim reads names, values and paths as UTF-8 text\n";
      return kExitBadInput;
    }
  {
    std::string line = "subsim";
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      const bool plain = !a.empty() && a.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_=./:,+@%") == std::string::npos;
      std::string quoted = "'";
      for (char ch : a) quoted += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
      line += " " + (plain ? a : quoted + "'");
    }
    provenance_enable(line);
  }
  // Ceres logs a rejected step (a trial point where the simulation diverges) as a warning; the
  // fit reports such steps itself, so only errors go to stderr.
  FLAGS_minloglevel = google::GLOG_ERROR;
  static const bool logging = [&] {
    google::InitGoogleLogging(argv[0]);
    return true;
  }();
  (void)logging;
  remove_temporaries_on_interrupt();  // Ctrl-C during a write leaves no temporary file
  const int code = run_command(cmd, argc, argv);
  // What went to standard output must have arrived (a full disk, a closed pipe): say so, exit 2.
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    const int err = errno;
    std::cerr << "error: standard output: cannot write" << (err ? std::string(": ") + std::strerror(err) : std::string())
              << "\n";
    return code == 0 ? kExitBadInput : code;
  }
  return code;
}

namespace {

int run_command(const std::string& cmd, int argc, char** argv) {
  try {
    if (cmd == "simulate") return cmd_simulate(argc - 1, argv + 1);
    if (cmd == "describe") return cmd_describe(argc - 1, argv + 1);
    if (cmd == "thesis-report") return cmd_thesis_report(argc - 1, argv + 1);
    if (cmd == "verify") return cmd_verify(argc - 1, argv + 1);
    if (cmd == "synthesize") return cmd_synthesize(argc - 1, argv + 1);
    if (cmd == "fit") return cmd_fit(argc - 1, argv + 1);
    if (cmd == "sensitivity") return cmd_sensitivity(argc - 1, argv + 1);
    if (cmd == "predict") return cmd_predict(argc - 1, argv + 1);
    if (cmd == "plot") return cmd_plot(argc - 1, argv + 1);
    if (cmd == "estimate") return cmd_estimate(argc - 1, argv + 1);
    if (cmd == "vehicles") return cmd_list(argc - 1, argv + 1, true);
    if (cmd == "maneuvers") return cmd_list(argc - 1, argv + 1, false);
    std::cerr << "subsim: unknown command `" << cmd << "`\n\n" << kTopHelp;
    return kExitBadInput;
  } catch (const HelpShown&) {
    return 0;
  } catch (const InputError& e) {
    for (const auto& m : e.messages()) std::cerr << "error: " << m << "\n";
    return kExitBadInput;
  } catch (const DivergenceError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitDiverged;
  } catch (const Usage& e) {
    std::cerr << "subsim " << cmd << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "subsim " << cmd << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::filesystem::filesystem_error& e) {  // a path given on the command line
    std::cerr << "subsim " << cmd << ": " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "subsim " << cmd << ": internal error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

// Under mpirun or srun (docs/scaling.md): every rank runs the same command; the studies deal
// their runs out and gather the results, and only rank 0 prints and writes. A rank that ends in
// an error (bad input, a divergence, an internal error) ends the whole job with its code instead
// of leaving the others waiting for it.
int subsim_main(int argc, char** argv) {
  distributed::init(&argc, &argv);
  if (distributed::rank() > 0) {
    set_writes_enabled(false);
    if (!std::freopen("/dev/null", "w", stdout)) std::fclose(stdout);
  }
  const int code = subsim_run(argc, argv);
  if (distributed::size() > 1 && code >= 1 && code <= kExitDiverged) {
    std::fflush(stdout);
    std::fflush(stderr);
    distributed::abort(code);
  }
  distributed::finalize();
  return code;
}
