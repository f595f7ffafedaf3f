// A recorder output folder read back for scoring: nav0/data.csv as an EstimateTrack, the
// recording's own dataset.toml (its body frame), its raw imu0/ when present (to align a
// real-time recording, stamped in CLOCK_MONOTONIC, back to the data set's clock) and its raw
// gnss0/nmea.log when present (the fixes the estimator was given: gaps, raw GPS error).
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include "insd/asl/dataset_info.hpp"
#include "insd/eval/estimate_track.hpp"
#include "insd/records.hpp"

namespace insd::eval {

struct Recording {
  EstimateTrack track;
  asl::DatasetInfo info;        // info.present = false when the recording has no dataset.toml
  std::vector<ImuSample> imu;   // empty when the recording has no imu0/
  std::vector<GnssFix> gnss;    // empty when the recording has no gnss0/nmea.log
  asl::ReadStats nav_stats;
};

// Throws asl::DataError (missing nav0/data.csv, malformed line).
Recording read_recording(const std::filesystem::path& folder);

// Offset to subtract from recorded times to get the data set's clock: the replay's real-time mode
// stamps records with CLOCK_MONOTONIC = data time + (start time - first data time), and the
// recorder writes the raw IMU it received. The first recorded IMU sample is looked up by its values
// among the data set's samples (so start_s does not matter); nullopt when no sample matches.
std::optional<std::int64_t> imu_time_offset(const std::vector<ImuSample>& recorded,
                                            const std::vector<ImuSample>& dataset);

}  // namespace insd::eval
