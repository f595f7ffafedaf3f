// A data set loaded for replay: its streams in insd's conventions, merged into one sequence in
// timestamp order (ties: IMU, magnetometer, GNSS, barometer, truth), cut to [start_s, stop_s].
//
// - IMU and magnetometer vectors are rotated by the axis_remap (v' = R v).
// - GNSS: gnss0/nmea.log goes through insd_nmea's LineFramer and FixAssembler exactly as a serial
//   receiver's bytes would (bytes before a sentence's '$' skipped and counted); each fix keeps the reception time of its epoch's first sentence. The whole log is
//   assembled up front so the fixes can be merged in time order (the assembler hands an epoch out
//   only when the next one starts, after later IMU samples). Fixes in a gnss_outages window are
//   dropped. Each fix's latency_ns is dataset.toml's gnss_latency_s (-1 when it says none).
// - Barometer: baro0/data.csv, "#timestamp [ns],pressure [Pa],temperature [degC]" (the
//   recorder's form), as BaroSample records; a row with an empty (unknown) temperature keeps NaN.
// - Truth: always q body -> NED (BROAD's sensor -> ENU converted), position in NED metres from the
//   data set's origin only for "navigation" truth (BROAD's position is a marker's, not a navigation
//   truth), velocity where the file has it, the moving flag; a lost truth sample keeps NaN and no
//   kTruthHasAttitude. With an axis_remap, q becomes q * R^T so it still maps the (new) body to NED.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "insd/asl/dataset_info.hpp"
#include "insd/nmea/line_framer.hpp"
#include "insd/records.hpp"
#include "insd/replay/replay_options.hpp"

namespace insd::replay {

class ReplayData {
 public:
  // Reads everything; throws asl::DataError (missing imu0, malformed line naming file and line).
  static ReplayData load(const ReplayOptions& options, const asl::DatasetInfo& info, std::uint16_t source_id);

  // The next record in time order; nullopt at the end.
  std::optional<SensorRecord> next();
  std::int64_t first_t_ns() const { return first_t_ns_; }  // first record's time (data clock)
  std::int64_t last_t_ns() const { return last_t_ns_; }
  std::uint64_t malformed() const { return malformed_; }  // NaN/non-monotonic rows, bad sentences
  std::size_t size() const { return imu_.size() + mag_.size() + gnss_.size() + baro_.size() + truth_.size(); }
  // How gnss0/nmea.log framed: sentences, bytes skipped before a start character, drops.
  const nmea::FramerCounters& nmea_framing() const { return nmea_framing_; }
  std::size_t imu_count() const { return imu_.size(); }
  std::size_t mag_count() const { return mag_.size(); }
  std::size_t gnss_count() const { return gnss_.size(); }
  std::size_t baro_count() const { return baro_.size(); }
  std::size_t truth_count() const { return truth_.size(); }

 private:
  std::vector<ImuSample> imu_;
  std::vector<MagSample> mag_;
  std::vector<GnssFix> gnss_;
  std::vector<BaroSample> baro_;
  std::vector<Truth> truth_;
  std::size_t i_imu_ = 0, i_mag_ = 0, i_gnss_ = 0, i_baro_ = 0, i_truth_ = 0;
  std::int64_t first_t_ns_ = 0, last_t_ns_ = 0;
  std::uint64_t malformed_ = 0;
  nmea::FramerCounters nmea_framing_{};
};

}  // namespace insd::replay
