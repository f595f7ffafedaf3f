// MediaTek (MTK) receiver set-up: the PMTK commands for the seed's LS20031 and their replies.
//
// Commands are "$PMTK<id>,<args>*hh\r\n"; the receiver answers each with "$PMTK001,<id>,<flag>"
// (flag 0 invalid command, 1 unsupported, 2 valid but failed, 3 success). A baud-rate change
// (PMTK251) takes effect at once, so its reply, if any, arrives at the new rate. Reference:
// /work/shared/data/nmea/mtk_ls20031_notes.txt.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace insd::nmea {

// "$<body>*hh\r\n" with the checksum of body.
std::string nmea_command(std::string_view body);

// PMTK220: fix/output interval. Only 1, 5 and 10 Hz are offered (what the LS20031 supports).
std::optional<std::string> mtk_set_rate(int rate_hz);
// PMTK251: baud rate (4800, 9600, 14400, 19200, 38400, 57600, 115200).
std::optional<std::string> mtk_set_baud(int baud);
// PMTK314: output selection from sentence names ("GLL", "RMC", "VTG", "GGA", "GSA", "GSV"), each
// output at every fix. An unknown name gives nullopt.
std::optional<std::string> mtk_set_output(const std::vector<std::string>& sentences);

struct MtkAck {
  int command = 0;  // the acknowledged command id (220, 251, 314, ...)
  int flag = -1;    // 0 invalid, 1 unsupported, 2 failed, 3 success
  bool success() const { return flag == 3; }
};
const char* mtk_flag_meaning(int flag);

// A $PMTK001 acknowledgement, or nullopt for any other (or malformed) sentence.
std::optional<MtkAck> parse_mtk_ack(std::string_view sentence);

// Tracks the commands sent to a receiver until each is acknowledged or times out.
class MtkSetup {
 public:
  enum class State : std::uint8_t { kPending, kAcknowledged, kRefused, kNoReply };
  struct Step {
    int command = 0;
    std::string text;  // what to write, with CR LF
    State state = State::kPending;
    int flag = -1;
    std::int64_t sent_ns = 0;
  };

  // Plan from the configuration (0 / empty = leave the receiver's setting alone). Returns an
  // error message in `error` and an empty setup when the values are not supported.
  static MtkSetup plan(int rate_hz, int baud, const std::vector<std::string>& sentences, std::string& error);

  std::vector<Step>& steps() { return steps_; }
  const std::vector<Step>& steps() const { return steps_; }
  // Apply an acknowledgement; returns the step it settled, or nullptr.
  const Step* on_ack(const MtkAck& ack);
  // Steps sent before now_ns - timeout_ns and still pending become kNoReply; returns them.
  std::vector<const Step*> expire(std::int64_t now_ns, std::int64_t timeout_ns);
  bool settled() const;

 private:
  std::vector<Step> steps_;
};

}  // namespace insd::nmea
