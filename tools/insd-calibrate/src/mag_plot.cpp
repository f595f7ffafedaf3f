#include "insd/calibrate/mag_plot.hpp"

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>

#include <Eigen/Eigenvalues>

namespace insd::calibrate {
namespace {

using calibration::MagModel;
using calibration::MagReport;
using calibration::Points;

constexpr std::size_t kMaxPlotted = 6000;  // more only slows gnuplot; the shape is the same
constexpr int kOutlineSteps = 240;

struct Plane {
  int i, j, k;  // plotted axes and the projected-away one
  const char* name;
};
constexpr Plane kPlanes[3] = {{0, 1, 2, "XY"}, {0, 2, 1, "XZ"}, {1, 2, 0, "YZ"}};
constexpr const char* kAxis[3] = {"x", "y", "z"};

// The fitted ellipsoid's outline projected on plane (i, j): its shadow, whose quadratic form is
// the Schur complement of the projected-away axis in Q = S^T S / R^2.
void outline(std::ostream& out, const MagReport& r, const Plane& p) {
  const Eigen::Matrix3d q = r.fit.cal.soft_iron.transpose() * r.fit.cal.soft_iron / (r.fit.radius_uT * r.fit.radius_uT);
  Eigen::Matrix2d qp;
  qp << q(p.i, p.i), q(p.i, p.j), q(p.j, p.i), q(p.j, p.j);
  if (r.fit.model == MagModel::k3d) {
    const Eigen::Vector2d b(q(p.i, p.k), q(p.j, p.k));
    qp -= b * b.transpose() / q(p.k, p.k);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(qp);
  const Eigen::Matrix2d inv_sqrt = eig.operatorInverseSqrt();
  const Eigen::Vector2d o(r.fit.cal.offset_uT[p.i], r.fit.cal.offset_uT[p.j]);
  for (int s = 0; s <= kOutlineSteps; ++s) {
    const double t = 2.0 * std::numbers::pi * s / kOutlineSteps;
    const Eigen::Vector2d e = o + inv_sqrt * Eigen::Vector2d(std::cos(t), std::sin(t));
    out << e.x() << ' ' << e.y() << '\n';
  }
}

void circle(std::ostream& out, double radius) {
  for (int s = 0; s <= kOutlineSteps; ++s) {
    const double t = 2.0 * std::numbers::pi * s / kOutlineSteps;
    out << radius * std::cos(t) << ' ' << radius * std::sin(t) << '\n';
  }
}

}  // namespace

bool plot_mag(const Points& raw_uT, const MagReport& r, const std::string& title,
              const std::string& png_path, std::string& error) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(3);
  const std::size_t step = raw_uT.size() / kMaxPlotted + 1;
  s << "$raw << EOD\n";
  for (std::size_t n = 0; n < raw_uT.size(); n += step)
    if (r.inlier[n]) s << raw_uT[n].x() << ' ' << raw_uT[n].y() << ' ' << raw_uT[n].z() << '\n';
  s << "EOD\n$outliers << EOD\n";
  bool any_outlier = false;
  for (std::size_t n = 0; n < raw_uT.size(); ++n)
    if (!r.inlier[n]) {
      s << raw_uT[n].x() << ' ' << raw_uT[n].y() << ' ' << raw_uT[n].z() << '\n';
      any_outlier = true;
    }
  if (!any_outlier) s << "NaN NaN NaN\n";
  s << "EOD\n$cal << EOD\n";
  for (std::size_t n = 0; n < raw_uT.size(); n += step) {
    if (!r.inlier[n]) continue;
    const Eigen::Vector3d c = r.fit.cal.apply(raw_uT[n]);
    s << c.x() << ' ' << c.y() << ' ' << c.z() << '\n';
  }
  s << "EOD\n";
  const bool is3d = r.fit.model == MagModel::k3d;
  for (int p = 0; p < 3; ++p) {
    s << "$fit" << p << " << EOD\n";
    if (is3d || p == 0) outline(s, r, kPlanes[p]);
    else s << "NaN NaN\n";
    s << "EOD\n$circle" << p << " << EOD\n";
    if (is3d || p == 0) circle(s, r.fit.radius_uT);
    else s << "NaN NaN\n";
    s << "EOD\n";
  }
  s << "set terminal pngcairo size 1500,1000 font 'Sans,10' noenhanced\n"
    << "set output '" << png_path << "'\n"
    << "set size ratio -1\nset grid\nset key top left box opaque font ',8'\n"
    << "set multiplot layout 2,3 title \"" << title << "\\nmodel " << (is3d ? "3-D ellipsoid" : "2-D ellipse (eq. 10)")
    << ": |m| relative spread " << 100.0 * r.norm_spread_before << " % raw -> " << 100.0 * r.norm_spread_after
    << " % calibrated, residual RMS " << r.residual_rms_uT << " uT\"\n";
  for (int p = 0; p < 3; ++p) {
    const Plane& pl = kPlanes[p];
    const int ci = pl.i + 1, cj = pl.j + 1;
    s << "set title 'raw " << pl.name << "'\nset xlabel 'm_" << kAxis[pl.i] << " [uT]'\nset ylabel 'm_"
      << kAxis[pl.j] << " [uT]'\n"
      << "plot $raw using " << ci << ':' << cj << " with points pt 7 ps 0.2 lc rgb '#3060c0' title 'raw', "
      << "$outliers using " << ci << ':' << cj << " with points pt 2 ps 0.6 lc rgb '#d02020' title 'rejected', "
      << "$fit" << p << " with lines lw 2 lc rgb '#e08000' title '" << (is3d || p == 0 ? "fitted outline" : "not fitted (2-D)") << "'\n";
  }
  for (int p = 0; p < 3; ++p) {
    const Plane& pl = kPlanes[p];
    const int ci = pl.i + 1, cj = pl.j + 1;
    s << "set title 'calibrated " << pl.name << "'\nset xlabel 'm_" << kAxis[pl.i] << " [uT]'\nset ylabel 'm_"
      << kAxis[pl.j] << " [uT]'\n"
      << "plot $cal using " << ci << ':' << cj << " with points pt 7 ps 0.2 lc rgb '#208040' title 'calibrated', "
      << "$circle" << p << " with lines lw 2 lc rgb '#e08000' title 'R = " << r.fit.radius_uT << " uT'\n";
  }
  s << "unset multiplot\n";

  // gnuplot's stdout is ours, which holds only the TOML: with an output file it cannot open, it
  // would write the PNG there. Its messages (stderr) go with our report.
  FILE* gp = popen("gnuplot >/dev/null", "w");
  if (!gp) {
    error = "cannot run gnuplot (install gnuplot-nox)";
    return false;
  }
  const std::string script = s.str();
  const bool written = std::fwrite(script.data(), 1, script.size(), gp) == script.size();
  const int status = pclose(gp);
  if (!written || status != 0) {
    error = "gnuplot failed (exit status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : status) +
            ") writing " + png_path;
    return false;
  }
  return true;
}

}  // namespace insd::calibrate
