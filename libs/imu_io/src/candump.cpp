#include "insd/imu_io/candump.hpp"

#include <linux/can/error.h>
#include <time.h>

#include <charconv>
#include <cstring>

#include "insd/time.hpp"

namespace insd::imu_io {
namespace {

bool parse_hex(std::string_view s, std::uint32_t& v) {
  if (s.empty()) return false;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v, 16);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

bool parse_candump_line(std::string_view line, CandumpLine& out, std::string& why) {
  while (!line.empty() && (line.back() == '\r' || line.back() == '\n' || line.back() == ' ')) line.remove_suffix(1);
  // "(seconds.micro)"
  if (line.size() < 4 || line[0] != '(') { why = "does not start with a (timestamp)"; return false; }
  const std::size_t close = line.find(')');
  const std::size_t dot = line.find('.');
  if (close == std::string_view::npos || dot == std::string_view::npos || dot > close) { why = "bad (seconds.fraction) timestamp"; return false; }
  std::int64_t sec = 0;
  if (auto r = std::from_chars(line.data() + 1, line.data() + dot, sec); r.ec != std::errc() || r.ptr != line.data() + dot) { why = "bad seconds in timestamp"; return false; }
  // 1970..2100 keeps t_ns far from the int64 limit, so the replay's arithmetic on it (differences,
  // the next statistics time) cannot overflow (found by fuzz_candump: "(170000000000.0)").
  constexpr std::int64_t kMaxSeconds = 4'102'444'800;  // 2100-01-01
  if (sec < 0 || sec > kMaxSeconds) { why = "timestamp outside 1970..2100"; return false; }
  const std::string_view frac = line.substr(dot + 1, close - dot - 1);
  if (frac.empty() || frac.size() > 9) { why = "bad fraction in timestamp"; return false; }
  std::int64_t frac_ns = 0;
  for (char c : frac) {
    if (c < '0' || c > '9') { why = "bad fraction in timestamp"; return false; }
    frac_ns = frac_ns * 10 + (c - '0');
  }
  for (std::size_t i = frac.size(); i < 9; ++i) frac_ns *= 10;
  out.t_ns = sec * 1'000'000'000 + frac_ns;

  // " iface "
  std::string_view rest = line.substr(close + 1);
  if (rest.empty() || rest[0] != ' ') { why = "no interface after the timestamp"; return false; }
  rest.remove_prefix(1);
  const std::size_t space = rest.find(' ');
  if (space == 0 || space == std::string_view::npos) { why = "no frame after the interface"; return false; }
  rest = rest.substr(space + 1);

  // "ID#DATA"
  const std::size_t hash = rest.find('#');
  if (hash == std::string_view::npos) { why = "no '#' in the frame"; return false; }
  const std::string_view id_text = rest.substr(0, hash);
  std::string_view data = rest.substr(hash + 1);
  if (!data.empty() && data[0] == '#') { why = "CAN FD frame (the mbed protocol is classic CAN)"; return false; }
  std::uint32_t id = 0;
  if (!parse_hex(id_text, id)) { why = "bad identifier '" + std::string(id_text) + "'"; return false; }
  can_frame f{};
  if (id_text.size() == 3) {
    if (id > CAN_SFF_MASK) { why = "standard identifier above 0x7FF"; return false; }
    f.can_id = id;
  } else if (id_text.size() == 8) {
    // Eight digits carry the flags as candump writes them: error frames keep CAN_ERR_FLAG,
    // everything else is an extended frame.
    f.can_id = (id & CAN_ERR_FLAG) ? id : (id & CAN_EFF_MASK) | CAN_EFF_FLAG;
  } else {
    why = "identifier needs 3 (standard) or 8 (extended) hex digits";
    return false;
  }
  if (!data.empty() && (data[0] == 'R' || data[0] == 'r')) {
    f.can_id |= CAN_RTR_FLAG;
    f.len = 0;
    if (data.size() == 2 && data[1] >= '0' && data[1] <= '8') f.len = static_cast<__u8>(data[1] - '0');
    else if (data.size() != 1) { why = "bad remote-request length"; return false; }
    out.frame = f;
    return true;
  }
  if (data.size() % 2 != 0 || data.size() > 16) { why = "payload must be 0..8 bytes as hex pairs"; return false; }
  for (std::size_t i = 0; i < data.size(); i += 2) {
    const int hi = hex_digit(data[i]), lo = hex_digit(data[i + 1]);
    if (hi < 0 || lo < 0) { why = "non-hex payload"; return false; }
    f.data[i / 2] = static_cast<__u8>(hi * 16 + lo);
  }
  f.len = static_cast<__u8>(data.size() / 2);
  out.frame = f;
  return true;
}

bool CandumpSource::open() {
  in_.open(path_);
  if (!in_) {
    error_ = path_ + ": " + std::strerror(errno);
    return false;
  }
  return true;
}

CanReadStatus CandumpSource::next(CanRx& out, int timeout_ms) {
  if (has_pending_) {
    // Sleep at most timeout_ms per call, so a long pause in the log does not hide a stop request.
    const std::int64_t wait_ns = pending_.t_ns - monotonic_ns();
    const std::int64_t slice_ns = static_cast<std::int64_t>(timeout_ms) * 1'000'000;
    const std::int64_t until_ns = wait_ns > slice_ns ? monotonic_ns() + slice_ns : pending_.t_ns;
    sleep_until_monotonic_ns(until_ns);
    if (wait_ns > slice_ns) return CanReadStatus::kTimeout;
    has_pending_ = false;
    out = pending_;
    return CanReadStatus::kFrame;
  }
  std::string line;
  if (!std::getline(in_, line)) return CanReadStatus::kEnd;
  ++line_number_;
  if (line.empty() || line[0] == '#') return CanReadStatus::kTimeout;  // nothing in this line
  CandumpLine parsed;
  std::string why;
  if (!parse_candump_line(line, parsed, why)) {
    error_ = path_ + ":" + std::to_string(line_number_) + ": " + why;
    return CanReadStatus::kMalformed;
  }
  out.frame = parsed.frame;
  out.kernel_timestamp = true;  // the recording machine's kernel stamped it
  if (speed_ <= 0.0) {
    out.t_ns = parsed.t_ns;
    return CanReadStatus::kFrame;
  }
  if (first_log_ns_ < 0) {
    first_log_ns_ = parsed.t_ns;
    start_mono_ns_ = monotonic_ns();
  }
  pending_ = out;
  pending_.t_ns = start_mono_ns_ + static_cast<std::int64_t>(static_cast<double>(parsed.t_ns - first_log_ns_) / speed_);
  has_pending_ = true;
  return next(out, timeout_ms);
}

}  // namespace insd::imu_io
