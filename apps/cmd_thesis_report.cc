// SPDX-License-Identifier: BSD-3-Clause
// `subsim thesis-report`: the thesis maneuvers in both models, their claims and mode differences (docs/thesis.md).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "datasets/catalog.h"
#include "io/trajectory_csv.h"
#include "io/vehicle_io.h"
#include "reports/thesis.h"

namespace subsim::cli {

int cmd_thesis_report(int argc, char** argv) {
  po::options_description d("thesis-report options");
  d.add_options()("vehicle", po::value<std::string>()->default_value("uuv_representative"),
                  "vehicle file or shipped name")("set", po::value<std::vector<std::string>>()->composing(),
                                                  "override: vehicle.KEY.PATH=VALUE")("no-plots", "do not run gnuplot")(
      "plot-format", po::value<std::string>()->default_value("png"), "figures as png | svg");
  add_report_options(d);
  auto vm = parse("thesis-report", d, argc, argv, "--out DIR [--vehicle V]");
  const Vehicle v =
      load_vehicle(resolve_vehicle(vm["vehicle"].as<std::string>()), vehicle_overrides_of(vm, "thesis-report"));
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
  std::printf("thesis-report on %s: %d of %zu claims hold; summary in %s/summary.md\n", v.name.c_str(), holds,
              claims.size(), out.c_str());
  for (const auto& c : claims)
    std::printf("  %-6s %-13s %-4s %s\n", c.id.c_str(), c.maneuver.c_str(), c.holds ? "yes" : "NO", c.measured.c_str());
  return 0;
}

}  // namespace subsim::cli
