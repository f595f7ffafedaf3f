// Cuts a receiver's byte stream into sentences.
//
// A serial line delivers bytes in arbitrary pieces, with noise at power-up, baud mismatches and
// lost bytes. The framer never trusts it:
//   - a sentence starts at '$' (or '!'); bytes outside a sentence are garbage, counted and skipped;
//   - a '$' inside a sentence means bytes were lost: the partial sentence is dropped (counted
//     "interrupted") and a new one starts, so one lost LF costs one sentence, not two;
//   - CR, LF, CR LF, LF CR or blank lines all end a sentence;
//   - a byte that is not printable ASCII drops the sentence (counted) and waits for the next '$';
//   - a sentence longer than `max_len` characters (without CR/LF) is dropped (counted) and the
//     framer skips to the next start: the buffer never grows.
//
// The length limit: NMEA-0183 caps a sentence at 82 characters including '$' and CR LF, but real
// receivers exceed it (NMEA 4.10 multi-GNSS GSV/GNS with signal ids, GSA listing more PRNs, long
// TXT). The default of 120 covers every standard sentence seen from such receivers; the only
// sentences longer than that in the project's captures are proprietary diagnostics ($PMTKCHN ~190,
// $PUBX,03 ~380) that insd does not use, and they are dropped and counted as too long.
//
// push() never allocates: the buffer is sized once in the constructor.
//
// One rule for every path: the serial port (gps_nmea), a replayed gnss0/nmea.log (plugins/replay)
// and a capture read by insd-nmea all go through this framer, the text ones a line at a time
// (push_line). So " $GPRMC,..." (a receiver that sends a space, a capture with junk before the
// start character) is decoded everywhere, as gpsd decodes it, and the skipped bytes are counted
// (`garbage_bytes`) instead of costing the epoch its speed and course.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace insd::nmea {

struct FramerCounters {
  std::uint64_t lines = 0;          // sentences handed out
  std::uint64_t garbage_runs = 0;   // runs of bytes outside any sentence
  std::uint64_t garbage_bytes = 0;  // bytes in those runs
  std::uint64_t too_long = 0;       // sentences dropped for exceeding max_len
  std::uint64_t interrupted = 0;    // partial sentences cut short by a new '$'
  std::uint64_t bad_bytes = 0;      // sentences dropped for a non-printable byte
  // Events worth reporting as malformed input.
  std::uint64_t malformed() const { return garbage_runs + too_long + interrupted + bad_bytes; }
};

// "12 sentences, 1 byte skipped before a start character (1 run), 0 too long, 0 interrupted,
// 0 with a bad byte": the framing part of a source's statistics line.
std::string describe(const FramerCounters& c);

class LineFramer {
 public:
  static constexpr std::size_t kDefaultMaxLen = 120;

  explicit LineFramer(std::size_t max_len = kDefaultMaxLen) : buf_(max_len == 0 ? 1 : max_len) {}

  // on_line(std::string_view sentence): called for every complete sentence, without CR/LF. The
  // view is valid only during the call.
  template <class F>
  void push(std::string_view bytes, F&& on_line) {
    push(bytes, 0, [&](std::string_view line, std::int64_t) { on_line(line); });
  }

  // Same, for bytes that arrived at monotonic time t_ns: on_line(sentence, t_first_byte_ns) gets the
  // arrival time of the push that carried the sentence's first byte.
  template <class F>
  void push(std::string_view bytes, std::int64_t t_ns, F&& on_line) {
    for (char c : bytes) {
      const bool start = c == '$' || c == '!';
      const bool end = c == '\r' || c == '\n';
      switch (state_) {
        case State::kIdle:
          if (start) {
            begin(c, t_ns);
          } else if (!end) {
            if (!in_garbage_) ++counters_.garbage_runs;
            in_garbage_ = true;
            ++counters_.garbage_bytes;
          }
          break;
        case State::kLine:
          if (end) {
            ++counters_.lines;
            state_ = State::kIdle;
            on_line(std::string_view(buf_.data(), len_), line_t_ns_);
          } else if (start) {
            ++counters_.interrupted;
            begin(c, t_ns);
          } else if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) {
            ++counters_.bad_bytes;
            state_ = State::kDiscard;
          } else if (len_ == buf_.size()) {
            ++counters_.too_long;
            state_ = State::kDiscard;
          } else {
            buf_[len_++] = c;
          }
          break;
        case State::kDiscard:
          if (start) {
            begin(c, t_ns);
          } else if (end) {
            state_ = State::kIdle;
          }
          break;
      }
    }
  }

  // One line of text that holds a sentence (a capture's line, a nmea.log line after its timestamp):
  // framed by the same rule as the serial stream, and ended by the line's end even when it carries
  // no CR/LF, so nothing of it is left pending for the next line.
  template <class F>
  void push_line(std::string_view line, std::int64_t t_ns, F&& on_line) {
    push(line, t_ns, on_line);
    push(std::string_view("\n", 1), t_ns, on_line);
  }

  // Forget a partial sentence (after the port was reopened: its rest will never come).
  void reset() {
    state_ = State::kIdle;
    len_ = 0;
    in_garbage_ = false;
  }

  std::size_t max_len() const { return buf_.size(); }
  const FramerCounters& counters() const { return counters_; }

 private:
  enum class State : std::uint8_t { kIdle, kLine, kDiscard };

  void begin(char c, std::int64_t t_ns) {
    state_ = State::kLine;
    in_garbage_ = false;
    buf_[0] = c;
    len_ = 1;
    line_t_ns_ = t_ns;
  }

  std::vector<char> buf_;
  std::size_t len_ = 0;
  State state_ = State::kIdle;
  bool in_garbage_ = false;
  std::int64_t line_t_ns_ = 0;
  FramerCounters counters_{};
};

}  // namespace insd::nmea
