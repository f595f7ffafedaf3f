// dataset.toml: what a data-set folder says about itself (frames, origin, field, how to score).
//
// Keys (all optional except that a malformed value is an error naming the file and key):
//   name, body_frame = "FRD" | "FLU" | "sensor", world_frame = "NED" | "ENU",
//   vehicle = "generic" | "multirotor" | "ground" (what carried the sensors; default generic),
//   imu_model = a chip's noise preset (interfaces/insd/imu_noise_presets.hpp; absent = unknown),
//   truth = "orientation" | "navigation" | "none", imu_rate_hz, magnetic_field_uT = [x, y, z]
//   (in world_frame), magnetic_declination_deg, magnetic_dip_deg,
//   gnss_time_utc_start = "YYYY-MM-DDTHH:MM:SS[.fff]Z" (UTC of t = 0),
//   gnss_latency_s (from each fix's epoch to its reception time in gnss0/nmea.log, >= 0),
//   [origin] lat_deg, lon_deg, alt_m; [evaluation] metric = "broad" | "navigation".
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "insd/asl/data_error.hpp"
#include "insd/plugin.hpp"
#include "insd/records.hpp"

namespace insd::asl {

enum class WorldFrame : std::uint8_t { kNed, kEnu };
enum class TruthKind : std::uint8_t { kNone, kOrientation, kNavigation };

struct DatasetInfo {
  bool present = false;  // false: there was no dataset.toml, these are the defaults
  std::string name;
  BodyFrame body_frame = BodyFrame::kFrd;
  VehicleKind vehicle = VehicleKind::kGeneric;
  std::string imu_model;  // the IMU chip, "" = unknown (the estimators check the name)
  WorldFrame world_frame = WorldFrame::kNed;
  TruthKind truth = TruthKind::kNone;
  double imu_rate_hz = kNaN;
  Vec3 magnetic_field_uT = kNaN3;  // in world_frame
  // A data set that states no declination has its headings from magnetic north (BROAD), so for
  // scoring against its truth the declination to use is 0.
  double magnetic_declination_deg = 0.0;
  double magnetic_dip_deg = kNaN;
  double origin_lat_deg = kNaN;
  double origin_lon_deg = kNaN;
  double origin_alt_m = kNaN;
  std::string gnss_time_utc_start;  // as written
  std::int64_t gnss_utc_start_ns = 0;  // parsed (0 = not given)
  std::int64_t gnss_latency_ns = -1;   // gnss_latency_s (-1 = not given: unknown)
  std::string metric;  // "broad", "navigation" (default from truth kind), or "" for no truth
  // The receiver's wandering position error (SiteInfo::gnss_error_tau_s/sigma_m): NaN = not
  // stated = white (NaveGo's drives).
  double gnss_error_tau_s = kNaN;
  double gnss_error_sigma_m = kNaN;

  bool has_origin() const { return origin_lat_deg == origin_lat_deg; }  // not NaN
};

// Reads <folder>/dataset.toml; a missing file gives the defaults (present = false).
DatasetInfo read_dataset_info(const std::filesystem::path& folder);
// Parses the text of a dataset.toml; `source` names it in errors.
DatasetInfo parse_dataset_info(std::string_view toml_text, const std::filesystem::path& source);

// SiteInfo for the runtime: field converted to NED, declination in radians.
SiteInfo site_info_of(const DatasetInfo& info);

// "2024-03-01T12:00:00Z" -> ns since the Unix epoch (years 1900..2200); throws DataError naming
// `source`.
std::int64_t parse_utc_iso8601(std::string_view text, const std::filesystem::path& source);

std::string_view to_string(BodyFrame f);
std::string_view to_string(WorldFrame f);
std::string_view to_string(TruthKind k);

}  // namespace insd::asl
