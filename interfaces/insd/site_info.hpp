// What a source knows about where and how it measures (SiteInfo), and what carries the sensors
// (VehicleKind). Its own header so that libraries (filter cores, their option loaders) can take
// a site without including the plugin contract (plugin.hpp).
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "insd/records.hpp"

namespace insd {

enum class BodyFrame : std::uint8_t { kFrd = 0, kFlu, kSensor };

// What carries the sensors; it decides which motion models an estimator may assume. Only a
// ground vehicle's wheels hold its body sideways and vertical velocity at zero (the non-holonomic
// constraint), and only there is the GNSS course its heading; a multirotor moves in every body
// direction and is slowed by rotor drag; generic (the default) assumes nothing.
enum class VehicleKind : std::uint8_t { kGeneric = 0, kMultirotor, kGround };
// The names used in configs and dataset.toml ("generic", "multirotor", "ground").
constexpr std::string_view to_string(VehicleKind v) {
  return v == VehicleKind::kGround ? "ground" : v == VehicleKind::kMultirotor ? "multirotor" : "generic";
}
constexpr std::optional<VehicleKind> vehicle_kind_of(std::string_view name) {
  for (VehicleKind v : {VehicleKind::kGeneric, VehicleKind::kMultirotor, VehicleKind::kGround})
    if (name == to_string(v)) return v;
  return std::nullopt;
}

// What a source knows about where and how it measures; the runtime hands the first source's
// site to the estimators (config keys in [estimator] override it).
struct SiteInfo {
  double declination_rad = kNaN;  // true heading = magnetic heading + declination
  Vec3 field_ned_uT = kNaN3;      // reference magnetic field in NED
  double origin_lat_deg = kNaN;   // fixed navigation origin (WGS-84), NaN = use the first fix
  double origin_lon_deg = kNaN;
  double origin_alt_m = kNaN;
  BodyFrame body_frame = BodyFrame::kFrd;
  VehicleKind vehicle = VehicleKind::kGeneric;  // what the source knows carries it ([estimator] vehicle overrides)
  // Added in ABI 6. What the source knows of its sensors, so that an estimator's noise defaults
  // follow the configured chips (explicit estimator option > this preset > the declared default).
  // The IMU chip ("mpu9250", "adis16405", "itg3200-adxl345", ...; empty = unknown).
  char imu_model[24] = {};
  // The GNSS receiver's position error as a first-order Gauss-Markov process per axis (a real
  // receiver's error wanders): its correlation time and 1-sigma size. NaN = unknown (the
  // estimator's default: white).
  double gnss_error_tau_s = kNaN;
  double gnss_error_sigma_m = kNaN;
};

}  // namespace insd
