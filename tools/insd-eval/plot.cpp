#include "plot.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>

namespace insd::eval_tool {

namespace {

std::string quoted(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

}  // namespace

std::string plot_errors(const eval::Evaluation& ev, const std::string& title, const std::filesystem::path& png) {
  if (ev.series.empty()) return "nothing to plot";
  const std::filesystem::path data =
      std::filesystem::temp_directory_path() / ("insd-eval-" + std::to_string(getpid()) + ".dat");
  {
    std::ofstream out(data);
    out.precision(9);
    for (const eval::ErrorPoint& p : ev.series) {
      out << p.t_s << ' ' << p.total_deg << ' ' << p.heading_deg << ' ' << p.inclination_deg << ' '
          << p.horizontal_m << ' '
          << p.vertical_m << ' ' << p.est_e_m << ' ' << p.est_n_m << ' '
          << p.truth_e_m << ' ' << p.truth_n_m << '\n';
    }
    if (!out) return "cannot write " + data.string();
  }
  const bool navigation = ev.scores.position_scored > 0;
  std::string script = "set terminal pngcairo size 1200," + std::string(navigation ? "1000" : "500") +
                       " font 'sans,10' noenhanced\nset output " + quoted(png.string()) +
                       "\nset datafile missing 'nan'\nset grid\nset key top left\n";
  const std::string d = quoted(data.string());
  if (navigation) script += "set multiplot layout 2,2 title " + quoted(title) + "\n";
  else script += "set title " + quoted(title) + "\n";
  script += "set xlabel 'time (s)'\nset ylabel 'attitude error (deg)'\n";
  script += "plot " + d + " using 1:2 with lines title 'total', " + d + " using 1:3 with lines title 'heading', " +
            d + " using 1:4 with lines title 'inclination'\n";
  if (navigation) {
    script += "set ylabel 'position error (m)'\nplot " + d + " using 1:5 with lines title 'horizontal', " + d +
              " using 1:6 with lines title 'vertical (down)'\n";
    script += "set xlabel 'east (m)'\nset ylabel 'north (m)'\nset size ratio -1\nplot " + d +
              " using 9:10 with lines lw 2 title 'truth', " + d + " using 7:8 with lines title 'estimate'\n";
    script += "unset multiplot\n";
  }
  std::FILE* gp = popen("gnuplot 2>&1", "w");
  if (gp == nullptr) {
    std::filesystem::remove(data);
    return "cannot start gnuplot (Debian package gnuplot-nox)";
  }
  std::fwrite(script.data(), 1, script.size(), gp);
  const int rc = pclose(gp);
  std::error_code ec;
  std::filesystem::remove(data, ec);
  if (rc != 0) return "gnuplot failed (exit status " + std::to_string(rc) + ")";
  return "";
}

}  // namespace insd::eval_tool
