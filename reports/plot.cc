// SPDX-License-Identifier: BSD-3-Clause
#include "reports/plot.h"

#include <sstream>
#include <string>

#include "io/input.h"

namespace subsim {
namespace {

void replace_all(std::string& s, const std::string& from, const std::string& to) {
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size())) s.replace(p, from.size(), to);
}

const char* channel_words(Column c) {
  switch (c) {
    case cT:
      return "time t";
    case cX:
      return "north x";
    case cY:
      return "east y";
    case cZ:
      return "depth z";
    case cPhi:
      return "roll phi";
    case cTheta:
      return "pitch theta";
    case cPsi:
      return "heading psi";
    case cU:
      return "surge u";
    case cV:
      return "sway v";
    case cW:
      return "heave w";
    case cP:
      return "roll rate p";
    case cQ:
      return "pitch rate q";
    case cR:
      return "yaw rate r";
    case cRpm:
      return "shaft speed";
    case cDr:
      return "rudder dr";
    case cDss:
      return "stern plane dss";
    case cDsp:
      return "stern plane dsp";
    case cDb:
      return "bow plane db";
    case cSpeed:
      return "speed U";
    case cCr:
      return "race velocity c_r";
    case cCr0:
      return "steady race c_r0";
    case cDre:
      return "effective rudder angle dre";
    case cUpfrac:
      return "high-angle fraction UPFRAC";
    default:
      return nullptr;
  }
}

}  // namespace

std::optional<PlotFormat> plot_format_of(const std::string& name) {
  if (name == "png") return PlotFormat::Png;
  if (name == "svg") return PlotFormat::Svg;
  return std::nullopt;
}

const char* plot_extension(PlotFormat f) { return f == PlotFormat::Svg ? "svg" : "png"; }

std::string plot_script_for(const std::string& png_script, PlotFormat f) {
  if (f == PlotFormat::Png) return png_script;
  std::string s = png_script;
  replace_all(s, "set terminal pngcairo", "set terminal svg dynamic background rgb 'white'");
  replace_all(s, ".png", ".svg");
  replace_all(s, "PNG", "SVG");
  return s;
}

std::string gnuplot_quote(const std::string& text) {
  std::string out = "'";
  size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    const size_t n = utf8_sequence_length(text, i);
    if (n == 0) {  // not UTF-8
      out += '?';
      ++i;
    } else if (c == '\n') {
      out += "'.\"\\n\".'";
      ++i;
    } else if (c < 0x20 || c == 0x7f) {
      out += '?';
      ++i;
    } else if (c == '\'') {  // joined in as "'" (gnuplot's doubled '' fails at a string's start)
      out += "'.\"'\".'";
      ++i;
    } else {
      out.append(text, i, n);
      i += n;
    }
  }
  return out + "'";
}

std::string gnuplot_path(const std::string& path) {
  // An empty name would be gnuplot's "the previous file": it becomes the folder ./, no file.
  if (!path.empty() && (path[0] == '/' || path.rfind("./", 0) == 0)) return gnuplot_quote(path);
  return gnuplot_quote("./" + path);
}

std::string axis_label(Column c, Units u) { return axis_label(c, u, ""); }

std::string axis_label(Column c, Units u, const std::string& words) {
  const char* w = channel_words(c);
  const std::string unit = column_units(u)[c];
  const std::string name = std::string(w ? w : column_names()[c]) + words;
  return unit == "-" ? name : name + " (" + unit + ")";
}

std::string trajectory_plot_script(const std::string& csv, const std::string& image, Units u,
                                   const std::string& title) {
  auto col = [](Column c) { return std::to_string(static_cast<int>(c) + 1); };
  auto lbl = [&](Column c) { return gnuplot_quote(axis_label(c, u)); };
  const std::string f = gnuplot_path(csv);
  const std::string speed = column_units(u)[cU];
  std::ostringstream o;
  o << "set datafile separator ','\nset terminal pngcairo size 1500,900 noenhanced\n"
    << "set output " << gnuplot_path(image) << "\nset multiplot layout 2,3 title " << gnuplot_quote(title)
    << "\nset grid\nset key below\n"
    << "set title 'track (equal scale)'\nset size ratio -1\nset xlabel " << lbl(cY) << "\nset ylabel " << lbl(cX)
    << "\nplot " << f << " every ::1 using " << col(cY) << ":" << col(cX) << " with lines lw 2 title 'track'\n"
    << "set size noratio\nset xlabel " << lbl(cT) << "\n"
    << "set title 'depth'\nset ylabel " << lbl(cZ) << "\nset yrange [*:*] reverse\nplot " << f
    << " every ::1 using 1:" << col(cZ) << " with lines lw 2 title 'z (down)'\nset yrange [*:*] noreverse\n"
    << "set title 'roll and pitch'\nset ylabel 'angle (deg)'\nplot " << f << " every ::1 using 1:" << col(cPhi)
    << " with lines lw 2 title 'phi', '' every ::1 using 1:" << col(cTheta) << " with lines lw 2 title 'theta'\n"
    << "set title 'heading (unwrapped)'\nset ylabel " << lbl(cPsi) << "\nplot " << f
    << " every ::1 using 1:" << col(cPsi) << " with lines lw 2 title 'psi'\n"
    << "set title 'body velocities'\nset ylabel " << gnuplot_quote("velocity (" + speed + ")") << "\nplot " << f
    << " every ::1 using 1:" << col(cU) << " with lines lw 2 title 'u', '' every ::1 using 1:" << col(cV)
    << " with lines lw 2 title 'v', '' every ::1 using 1:" << col(cW) << " with lines lw 2 title 'w'\n"
    << "set title 'control surfaces'\nset ylabel 'angle (deg)'\nplot " << f << " every ::1 using 1:" << col(cDr)
    << " with lines lw 2 title 'dr', '' every ::1 using 1:" << col(cDss)
    << " with lines lw 2 title 'dss', '' every ::1 using 1:" << col(cDsp)
    << " with lines lw 2 title 'dsp', '' every ::1 using 1:" << col(cDb) << " with lines lw 2 title 'db'\n"
    << "unset multiplot\nset output\n";
  return o.str();
}

}  // namespace subsim
