#include "insd/calibrate/calibration_toml.hpp"

#include <cmath>
#include <sstream>

#include <cstdio>

namespace insd::calibrate {
namespace {

// Six significant digits: below any sensor's resolution, and a file a person can read (toml++
// would print every double with 17 digits). toml++ reads it back (tests/calibration).
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string vec(const Eigen::Vector3d& v) {
  return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
}

}  // namespace

std::string to_toml(const CalibrationTable& t, const std::string& comment) {
  std::ostringstream out;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) out << "# " << line << '\n';
  out << "[source.calibration]\n";
  if (t.mag_offset_uT) out << "mag_offset_uT = " << vec(*t.mag_offset_uT) << '\n';
  if (t.mag_soft_iron) {
    const Eigen::Matrix3d& m = *t.mag_soft_iron;
    out << "mag_soft_iron = [" << vec(m.row(0).transpose()) << ", " << vec(m.row(1).transpose()) << ", "
        << vec(m.row(2).transpose()) << "]\n";
  }
  if (t.gyro_bias_rad_s) out << "gyro_bias_rad_s = " << vec(*t.gyro_bias_rad_s) << '\n';
  if (t.accel_offset_m_s2) out << "accel_offset_m_s2 = " << vec(*t.accel_offset_m_s2) << '\n';
  if (t.accel_scale) out << "accel_scale = " << vec(*t.accel_scale) << '\n';
  return out.str();
}

}  // namespace insd::calibrate
