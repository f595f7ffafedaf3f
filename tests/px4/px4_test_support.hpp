// Shared by the px4 tests: estimates in the attitudes the issue names, and a sink on a private
// domain over loopback.
#pragma once

#include <cmath>
#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "../dds/dds_test_support.hpp"
#include "../support/output_record.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/px4/px4_sink.hpp"

namespace insd::px4::test {

inline constexpr double kDeg = M_PI / 180.0;

// A healthy INS estimate at t_ns with yaw/pitch/roll (ZYX), climbing at climb_m_s.
inline NavState nav_at(std::int64_t t_ns, double yaw_deg, double pitch_deg, double roll_deg, double climb_m_s = 0.0) {
  NavState n;
  n.t_ns = t_ns;
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch_deg * kDeg, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitX());
  n.q_nb = navmath::to_array(q);
  n.euler_rad = {roll_deg * kDeg, pitch_deg * kDeg, yaw_deg * kDeg};
  n.rate_rad_s = {0.01, -0.02, 0.3};
  n.v_ned_m_s = {2.0, 1.0, -climb_m_s};
  n.p_ned_m = {12.5, -3.25, -10.0};
  n.lat_deg = 47.408123456789;
  n.lon_deg = 8.507712345678;
  n.alt_m = 558.0;
  n.alt_msl_m = 510.0;
  n.att_var_rad2 = {1e-4, 4e-4, 9e-4};
  n.vel_var_m2_s2 = {0.01, 0.02, 0.04};
  n.pos_var_m2 = {1.0, 2.25, 4.0};
  n.validity = kNavAttitudeValid | kNavHeadingValid | kNavVelocityValid | kNavPositionValid;
  n.health = 0;
  return n;
}

inline OutputRecord record_of(const NavState& n) { return insd::test::output_of(n); }

inline toml::table px4_options(const std::string& ns, double rate_hz = 1000.0) {
  toml::table t = dds::test::sink_options(ns);
  t.insert("rate_hz", rate_hz);
  return t;
}

inline std::unique_ptr<Px4Sink> started_px4_sink(const toml::table& options) {
  return dds::test::started_sink<Px4Sink>(options, "sink[0] px4_dds");
}

}  // namespace insd::px4::test
