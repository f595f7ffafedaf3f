// The "recorder" sink: writes a run to disk in the ASL layout, so a live run becomes a data set.
//
//   <path>/nav0/data.csv           NavState rows (asl/nav_csv.hpp columns: p NED from the
//                                  estimator's origin, q body->NED, v NED, WGS-84, Euler, biases,
//                                  variance diagonals, estimator, health, then MSL height,
//                                  height above take-off and its variance, wind N/E, reset
//                                  counter); unknown values empty
//   <path>/diagnostics0/data.csv   Diagnostics rows (deadline statistics, streams, failover)
//   with raw = true, what the sources delivered, readable by the replay source:
//   <path>/imu0/data.csv, mag0/data.csv, gnss0/nmea.log (GGA + RMC regenerated from each fix),
//   state_groundtruth_estimate0/data.csv (Truth records: q body->NED, NED position);
//   <path>/dataset.toml            frames (world NED, the source's body frame), origin, field
//                                  (always: insd-eval checks the frames of nav0 against it), the
//                                  IMU chip and the GNSS receiver's wander when the source names them
//   <path>/config.toml             a copy of the config the run used (config_copy, or the file
//                                  the runtime loaded)
// Numbers are written in shortest round-trip form (std::to_chars), so replaying a recording gives
// the estimators bit-identical IMU and magnetometer data. All I/O happens on the sink's thread,
// buffered, written out at flush() and stop(). A write error (full disk) is reported once per
// file; the file keeps its complete rows, later rows are dropped and counted (csv_writer.hpp).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>

#include "insd/plugin.hpp"
#include "insd/recorder/csv_writer.hpp"

namespace insd::recorder {

inline constexpr OptionSpec kRecorderOptions[] = {
    {.key = "path", .type = OptionType::kString, .default_toml = nullptr,
     .meaning = "output folder (created; files in it are replaced)"},
    {.key = "raw", .type = OptionType::kBool, .default_toml = "true",
     .meaning = "also record the raw sensor streams and truth as a replayable data set"},
    {.key = "config_copy", .type = OptionType::kString, .default_toml = "",
     .meaning = "config file to copy into the recording (default: the file the runtime loaded)"},
};

class RecorderSink final : public Sink {
 public:
  Status configure(const PluginConfig& config) override;
  std::uint32_t wanted_kinds() const override;
  Status start() override;
  void consume(const OutputRecord& record) override;
  void flush() override;
  void stop() override;

  std::uint64_t errors() const { return errors_; }
  // Rows lost to write errors (full disk, EIO), over all files.
  std::uint64_t dropped_rows() const;

 private:
  void write_nav(const NavState& n);
  void write_diag(const Diagnostics& d);
  void write_imu(const ImuSample& s);
  void write_mag(const MagSample& s);
  void write_baro(const BaroSample& s);
  void write_gnss(const GnssFix& f);
  void write_truth(const Truth& t);
  void write_dataset_toml();
  void report_failures();
  std::array<BufferedFile*, 7> files() { return {&nav_, &diag_, &imu_, &mag_, &gnss_, &truth_, &baro_}; }

  std::filesystem::path path_;
  bool raw_ = true;
  std::string config_copy_;
  SiteInfo site_;
  bool started_ = false;
  BufferedFile nav_, diag_, imu_, mag_, gnss_, truth_, baro_;
  std::uint64_t imu_count_ = 0;
  std::int64_t imu_first_ns_ = 0, imu_last_ns_ = 0;
  bool truth_has_position_ = false;
  std::uint64_t truth_count_ = 0;
  std::uint64_t errors_ = 0;
};

}  // namespace insd::recorder
