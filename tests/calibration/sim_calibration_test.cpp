// The simulated robot's hard/soft iron, recorded live through the runtime exactly as
// insd-calibrate does it, is recovered by the 3-D fit; the heading error with the fitted
// calibration matches the heading error with the true one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>

#include <unistd.h>

#include <Eigen/Geometry>

#include "insd/calibrate/calibration_toml.hpp"
#include "insd/calibrate/live_recorder.hpp"
#include "insd/calibration/mag_calibrate.hpp"
#include "insd/config/service_config.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"

using namespace insd;
using namespace insd::calibration;

namespace {

const Eigen::Vector3d kTrueOffset_uT{12.1, -8.4, 20.3};
const Eigen::Matrix3d kTrueSoftIron =
    (Eigen::Matrix3d() << 0.98, 0.01, 0.0, 0.01, 1.03, 0.0, 0.0, 0.0, 0.99).finished();
const Eigen::Vector3d kField_ned_uT{27.5, -1.0, 10.6};

// Eight headings 45 deg apart, each with a climb and a descent of 40 deg: the robot's field
// directions then fill a wide band of the sphere, enough for the 3-D model. The file's own
// calibration is deliberately wrong: the recorder must ignore it.
std::string sim_config() {
  std::string course = "course = [";
  for (int i = 0; i < 8; ++i) {
    course += "{kind = \"turn\", duration_s = 4.0, yaw_rate_deg_s = 15.0},"
              "{kind = \"slope\", duration_s = 6.0, pitch_deg = 40.0},"
              "{kind = \"slope\", duration_s = 6.0, pitch_deg = -40.0},";
  }
  course.back() = ']';
  return "[runtime]\nlock_memory = false\n[[source]]\nplugin = \"sim\"\nspeed = \"max\"\n"
         "duration_s = 128.0\ngps_enabled = false\nmounting = [0.0, 0.0, 90.0]\n" +
         course +
         "\n[source.calibration]\nmag_offset_uT = [1.0, 2.0, 3.0]\n"
         "mag_soft_iron = [[2.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 2.0]]\n"
         "";
}

struct SimRun {
  calibrate::Recording rec;
  bool ok = false;
};

const SimRun& sim_run() {
  static const SimRun run = [] {
    SimRun r;
    const auto path = std::filesystem::temp_directory_path() / ("insd_cal_sim_" + std::to_string(::getpid()) + ".toml");
    std::ofstream(path) << sim_config();
    std::string error;
    r.ok = calibrate::record_live({path.string(), 0, 0.0, {}}, r.rec, error);
    EXPECT_TRUE(r.ok) << error;
    std::filesystem::remove(path);
    return r;
  }();
  return run;
}

Points points_of(const calibrate::Recording& rec) {
  Points p;
  for (const auto& m : rec.mag) p.emplace_back(m.mag_uT[0], m.mag_uT[1], m.mag_uT[2]);
  return p;
}

// RMS of the magnetic heading error: the calibrated field rotated into NED by the true attitude,
// its horizontal direction against the reference field's.
double heading_rms_deg(const calibrate::Recording& rec, const MagCalibration& cal) {
  std::map<std::int64_t, Quat> truth;
  for (const auto& t : rec.truth) truth[t.t_ns] = t.q_nb;
  const double ref = std::atan2(kField_ned_uT.y(), kField_ned_uT.x());
  double ss = 0.0;
  std::size_t n = 0;
  for (const auto& m : rec.mag) {
    const auto it = truth.find(m.t_ns);
    if (it == truth.end()) continue;
    const Eigen::Vector3d m_n = navmath::to_eigen(it->second) * cal.apply(navmath::to_eigen(m.mag_uT));
    const double e = navmath::wrap_pi(std::atan2(m_n.y(), m_n.x()) - ref);
    ss += e * e;
    ++n;
  }
  EXPECT_GT(n, 1000u);
  return n ? navmath::rad_to_deg(std::sqrt(ss / static_cast<double>(n))) : 1e9;
}

}  // namespace

TEST(SimCalibration, RecorderDeliversRawDataInChipAxes) {
  const SimRun& r = sim_run();
  ASSERT_TRUE(r.ok);
  ASSERT_GT(r.rec.mag.size(), 10000u);
  // With the true calibration (not the file's, not rotated by its mounting) the norm is the field's.
  MagCalibration truth_cal{kTrueOffset_uT, kTrueSoftIron};
  double worst = 0.0;
  for (const auto& m : r.rec.mag)
    worst = std::max(worst, std::abs(truth_cal.apply(navmath::to_eigen(m.mag_uT)).norm() - kField_ned_uT.norm()));
  EXPECT_LT(worst, 2.0);  // 0.3 uT noise per axis, ~6 sigma
}

TEST(SimCalibration, RecoversTheSimulatedHardAndSoftIron) {
  const SimRun& r = sim_run();
  ASSERT_TRUE(r.ok);
  const auto report = calibrate_mag(points_of(r.rec), {.field_uT = kField_ned_uT.norm()});
  ASSERT_TRUE(report) << report.refusal;
  EXPECT_EQ(report->fit.model, MagModel::k3d) << report->model_reason;
  EXPECT_LT((report->fit.cal.offset_uT - kTrueOffset_uT).norm(), 0.5);
  EXPECT_LT((report->fit.cal.soft_iron - kTrueSoftIron).cwiseAbs().maxCoeff(), 0.02);
  EXPECT_LT(report->norm_spread_after, 0.02);
}

TEST(SimCalibration, HeadingErrorWithFittedCalibrationMatchesTrueCalibration) {
  const SimRun& r = sim_run();
  ASSERT_TRUE(r.ok);
  const auto report = calibrate_mag(points_of(r.rec), {.field_uT = kField_ned_uT.norm()});
  ASSERT_TRUE(report) << report.refusal;
  const double fitted = heading_rms_deg(r.rec, report->fit.cal);
  const double ideal = heading_rms_deg(r.rec, {kTrueOffset_uT, kTrueSoftIron});
  const double uncalibrated = heading_rms_deg(r.rec, {});
  std::cout << "heading RMS: uncalibrated " << uncalibrated << " deg, fitted " << fitted
            << " deg, true calibration " << ideal << " deg\n";
  EXPECT_LT(std::abs(fitted - ideal), 0.5);
  EXPECT_GT(uncalibrated, fitted + 5.0);  // the calibration matters at all
}

TEST(CalibrationToml, RoundTripsThroughTheRuntimeConfig) {
  calibrate::CalibrationTable t;
  t.mag_offset_uT = kTrueOffset_uT;
  t.mag_soft_iron = kTrueSoftIron;
  t.gyro_bias_rad_s = Eigen::Vector3d(0.002, -0.001, 0.0005);
  t.accel_offset_m_s2 = Eigen::Vector3d(0.1, -0.2, 0.3);
  t.accel_scale = Eigen::Vector3d(1.01, 0.99, 1.0);
  const std::string text = "[[source]]\nplugin = \"sim\"\n" + calibrate::to_toml(t, "a comment\nover two lines");
  loader::PluginLoader loader;
  const auto cfg = config::parse_service_config(text, "roundtrip.toml", loader);
  ASSERT_TRUE(cfg.config) << config::format_issues(cfg.issues) << "\n" << text;
  const config::Calibration& c = cfg.config->sources.at(0).calibration;
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(c.mag_offset_uT[static_cast<std::size_t>(i)], kTrueOffset_uT[i]);
    EXPECT_DOUBLE_EQ(c.accel_scale[static_cast<std::size_t>(i)], (*t.accel_scale)[i]);
    for (int j = 0; j < 3; ++j)
      EXPECT_DOUBLE_EQ(c.mag_soft_iron[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)], kTrueSoftIron(i, j));
  }
  EXPECT_DOUBLE_EQ(c.gyro_bias_rad_s[1], -0.001);
}
