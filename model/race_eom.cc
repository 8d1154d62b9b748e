// SPDX-License-Identifier: BSD-3-Clause
#include "model/race_eom.h"

#include <cmath>
#include <stdexcept>

#include "model/terms.h"

namespace subsim {

// Race coefficient ids, fin signs σ and race constants (spec §5.3, §6.2, §7.4).
RaceEom::RaceEom(const Vehicle& v, const ModelOptions& opt, const std::vector<double>& cval, MotorCommand motor)
    : xs_(v.x_stern),
      principal_(opt.eff_angle_principal),
      race_model_(opt.race_model),
      reversed_cubic_(opt.reversed_cubic) {
  auto id = [](const char* n) { return term_id_or_die(n); };
  xdre2_ = id("XDRE2"), xdsse2_ = id("XDSSE2"), xdspe2_ = id("XDSPE2");
  ydre_ = id("YDRE"), ydre3_ = id("YDRE3"), ydre3r_ = id("YDRE3R");
  ndre_ = id("NDRE"), ndre3_ = id("NDRE3"), ndre3r_ = id("NDRE3R");
  kdre_ = id("KDRE"), kdre3_ = id("KDRE3");
  zdsse_ = id("ZDSSE"), zdspe_ = id("ZDSPE"), zdsse3_ = id("ZDSSE3"), zdspe3_ = id("ZDSPE3");
  zdsse3r_ = id("ZDSSE3R"), zdspe3r_ = id("ZDSPE3R");
  mdsse_ = id("MDSSE"), mdspe_ = id("MDSPE"), mdsse3_ = id("MDSSE3"), mdspe3_ = id("MDSPE3");
  mdsse3r_ = id("MDSSE3R"), mdspe3r_ = id("MDSPE3R");
  kdsse_ = id("KDSSE"), kdspe_ = id("KDSPE"), kdsse3_ = id("KDSSE3"), kdspe3_ = id("KDSPE3");
  kdsse3r_ = id("KDSSE3R"), kdspe3r_ = id("KDSPE3R");
  kfwd_ = id("KFWD"), krev_ = id("KREV"), delim_ = id("DELIM"), delimr_ = id("DELIMR");
  // σ = sign of the linear race coefficient (AMBIG-17): +1 for thesis-convention data.
  sigma_r_ = opt.fin_sign_auto && cval[ydre_] < 0 ? -1.0 : 1.0;
  sigma_s_ = opt.fin_sign_auto && cval[zdsse_] < 0 ? -1.0 : 1.0;
  // Race constants (spec §5.3, §6.2).
  const auto& pr = v.propulsion.rihsim;
  has_race_ = v.propulsion.kind == PropulsionKind::Rihsim && v.race.present;
  if (has_race_) {
    const auto& g = v.race;
    race_c_.racet3 = (g.rudder_in_race_top + g.rudder_in_race_bottom) / (g.rudder_area_top + g.rudder_area_bottom);
    race_c_.racet4 = 0.5 * ((g.rudder_area_top - g.rudder_in_race_top) / g.rudder_area_top +
                            (g.rudder_area_bottom - g.rudder_in_race_bottom) / g.rudder_area_bottom);
    race_c_.racet5 = g.stern_in_race / g.stern_area;
    race_c_.racet6 = (g.stern_area - g.stern_in_race) / g.stern_area;
    if (!pr.sp_shp.empty() && pr.sp_speed_kt.back() > 0 && pr.sp_rpm.back() > 0) {
      const double vmax = pr.sp_speed_kt.back() * v.constants.knot, rpm = pr.sp_rpm.back();
      race_c_.ktss = v.constants.power_unit * pr.sp_shp.back() * pr.shaft_efficiency * 3600.0 /
                     (vmax * v.constants.rho * rpm * rpm * std::pow(pr.diameter, 4));
    }
  }
  if (opt.race_model && !has_race_)
    throw std::invalid_argument(v.file +
                                ": the propeller-race model needs rihsim propulsion (K_T curves) and a race: "
                                "section; for the zero-speed crossflow alone set options.race_model: off");
  if (opt.race_model && motor == MotorCommand::Speed)
    throw std::invalid_argument(
        "the propeller-race model cannot run with the command-speed propulsion (PROPOPT 4 "
        "computes no rpm and no race; spec AMBIG-26)");
}

}  // namespace subsim
