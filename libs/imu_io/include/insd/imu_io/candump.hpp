// candump log files (can-utils `candump -l`) as a CAN frame source, so traffic recorded on the
// robot replays through the same decoder as live traffic.
//
// Line format: "(1700000000.123456) can0 123#DEADBEEF". The identifier has 3 hex digits for a
// standard frame and 8 for an extended one (an error frame is an 8-digit id with CAN_ERR_FLAG,
// 0x20000000, set); "123#R" is a remote request; "123##1..." is CAN FD, which this protocol
// does not use and is reported as malformed like any unreadable line.
#pragma once

#include <cstdint>
#include <fstream>
#include <string>
#include <string_view>

#include "insd/imu_io/can_frame_source.hpp"

namespace insd::imu_io {

struct CandumpLine {
  std::int64_t t_ns = 0;  // the log's timestamp (CLOCK_REALTIME of the recording machine)
  can_frame frame{};
};

// Parses one line; on failure `why` says what is wrong with it.
bool parse_candump_line(std::string_view line, CandumpLine& out, std::string& why);

class CandumpSource final : public CanFrameSource {
 public:
  // speed: factor of real time (1.0 = as recorded), or <= 0 for as fast as possible. At full
  // speed t_ns is the log's own clock (deterministic); paced, it is rebased onto CLOCK_MONOTONIC.
  CandumpSource(std::string path, double speed) : path_(std::move(path)), speed_(speed) {}
  bool open();
  CanReadStatus next(CanRx& out, int timeout_ms) override;
  const std::string& error() const override { return error_; }
  bool as_fast_as_possible() const override { return speed_ <= 0.0; }
  std::uint64_t line_number() const { return line_number_; }

 private:
  std::string path_;
  double speed_;
  std::ifstream in_;
  std::string error_;
  std::uint64_t line_number_ = 0;
  CanRx pending_{};           // paced: a frame whose time has not come yet
  bool has_pending_ = false;
  std::int64_t first_log_ns_ = -1;
  std::int64_t start_mono_ns_ = 0;
};

}  // namespace insd::imu_io
