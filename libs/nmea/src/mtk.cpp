#include "insd/nmea/mtk.hpp"

#include <array>
#include <cstdio>

#include "insd/nmea/fields.hpp"
#include "insd/nmea/sentence.hpp"

namespace insd::nmea {

std::string nmea_command(std::string_view body) {
  char tail[8];
  std::snprintf(tail, sizeof tail, "*%02X\r\n", checksum(body));
  std::string s;
  s.reserve(body.size() + 7);
  s += '$';
  s += body;
  s += tail;
  return s;
}

std::optional<std::string> mtk_set_rate(int rate_hz) {
  if (rate_hz != 1 && rate_hz != 5 && rate_hz != 10) return std::nullopt;
  return nmea_command("PMTK220," + std::to_string(1000 / rate_hz));
}

std::optional<std::string> mtk_set_baud(int baud) {
  constexpr int kRates[] = {4800, 9600, 14400, 19200, 38400, 57600, 115200};
  for (int r : kRates) {
    if (r == baud) return nmea_command("PMTK251," + std::to_string(baud));
  }
  return std::nullopt;
}

std::optional<std::string> mtk_set_output(const std::vector<std::string>& sentences) {
  // Field positions of PMTK314 (19 fields; the rest are reserved or MTK-specific).
  constexpr std::array<std::string_view, 6> kOrder = {"GLL", "RMC", "VTG", "GGA", "GSA", "GSV"};
  std::array<int, 19> rate{};
  for (const std::string& name : sentences) {
    bool known = false;
    for (std::size_t i = 0; i < kOrder.size(); ++i) {
      if (kOrder[i] == name) {
        rate[i] = 1;
        known = true;
      }
    }
    if (!known) return std::nullopt;
  }
  std::string body = "PMTK314";
  for (int r : rate) body += "," + std::to_string(r);
  return nmea_command(body);
}

const char* mtk_flag_meaning(int flag) {
  switch (flag) {
    case 0: return "invalid command";
    case 1: return "unsupported command";
    case 2: return "valid command, action failed";
    case 3: return "success";
    default: return "unknown flag";
  }
}

std::optional<MtkAck> parse_mtk_ack(std::string_view sentence) {
  Sentence s;
  if (split_sentence(sentence, CheckOptions{true, false, 0}, s) != Reject::kNone) return std::nullopt;
  if (s.address != "PMTK001" || s.n_fields < 2) return std::nullopt;
  std::optional<std::int64_t> cmd, flag;
  if (!parse_integer(s.field(0), cmd) || !parse_integer(s.field(1), flag) || !cmd || !flag) return std::nullopt;
  if (*flag < 0 || *flag > 3 || *cmd < 0 || *cmd > 999) return std::nullopt;
  return MtkAck{static_cast<int>(*cmd), static_cast<int>(*flag)};
}

MtkSetup MtkSetup::plan(int rate_hz, int baud, const std::vector<std::string>& sentences, std::string& error) {
  MtkSetup setup;
  error.clear();
  if (baud != 0) {
    auto c = mtk_set_baud(baud);
    if (!c) {
      error = "MTK baud " + std::to_string(baud) + " is not one of 4800..115200";
      return {};
    }
    setup.steps_.push_back({251, *c});
  }
  if (rate_hz != 0) {
    auto c = mtk_set_rate(rate_hz);
    if (!c) {
      error = "MTK update rate " + std::to_string(rate_hz) + " Hz is not 1, 5 or 10";
      return {};
    }
    setup.steps_.push_back({220, *c});
  }
  if (!sentences.empty()) {
    auto c = mtk_set_output(sentences);
    if (!c) {
      error = "MTK sentence selection may only name GLL, RMC, VTG, GGA, GSA, GSV";
      return {};
    }
    setup.steps_.push_back({314, *c});
  }
  return setup;
}

const MtkSetup::Step* MtkSetup::on_ack(const MtkAck& ack) {
  for (Step& s : steps_) {
    if (s.command == ack.command && s.state != State::kAcknowledged && s.state != State::kRefused) {
      s.flag = ack.flag;
      s.state = ack.success() ? State::kAcknowledged : State::kRefused;
      return &s;
    }
  }
  return nullptr;
}

std::vector<const MtkSetup::Step*> MtkSetup::expire(std::int64_t now_ns, std::int64_t timeout_ns) {
  std::vector<const Step*> out;
  for (Step& s : steps_) {
    if (s.state == State::kPending && s.sent_ns != 0 && now_ns - s.sent_ns > timeout_ns) {
      s.state = State::kNoReply;
      out.push_back(&s);
    }
  }
  return out;
}

bool MtkSetup::settled() const {
  for (const Step& s : steps_) {
    if (s.state == State::kPending) return false;
  }
  return true;
}

}  // namespace insd::nmea
