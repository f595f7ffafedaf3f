#include "insd/nmea/messages.hpp"

#include <cmath>

namespace insd::nmea {
namespace {

constexpr std::string_view kTalkers[] = {"GP", "GN", "GL", "GA", "GB", "BD"};
constexpr std::string_view kRmcModes = "ADEFMNPRS";
// NMEA 4.10 defines S, C, U, V; other letters occur (pynmea2's suite has "A") and mean "not safe".
constexpr std::string_view kNavStatus = "ABCDEFGHIJKLMNOPQRSTUVWXYZ";

bool supported_talker(std::string_view t) {
  for (auto k : kTalkers) {
    if (k == t) return true;
  }
  return false;
}

// An optional small count or id: empty -> `absent`.
bool parse_count(std::string_view f, int& out, int absent, std::int64_t lo, std::int64_t hi) {
  std::optional<std::int64_t> v;
  if (!parse_integer(f, v)) return false;
  if (!v) {
    out = absent;
    return true;
  }
  if (*v < lo || *v > hi) return false;
  out = static_cast<int>(*v);
  return true;
}

// A unit letter that must be `unit` or empty.
bool unit(std::string_view f, char u) { return f.empty() || (f.size() == 1 && f[0] == u); }

bool non_negative(double v) { return std::isnan(v) || v >= 0.0; }

bool decode_gga(const Sentence& s, Gga& g) {
  if (s.n_fields < 14) return false;
  return parse_time(s.field(0), g.time) &&
         parse_coordinate(s.field(1), s.field(2), true, g.lat_deg) &&
         parse_coordinate(s.field(3), s.field(4), false, g.lon_deg) &&
         parse_count(s.field(5), g.quality, 0, 0, 9) &&
         parse_count(s.field(6), g.satellites, -1, 0, 99) &&
         parse_decimal(s.field(7), g.hdop) && non_negative(g.hdop) &&
         parse_decimal(s.field(8), g.alt_msl_m) && unit(s.field(9), 'M') &&
         parse_decimal(s.field(10), g.geoid_sep_m) && unit(s.field(11), 'M') &&
         parse_decimal(s.field(12), g.dgps_age_s) &&
         parse_count(s.field(13), g.dgps_station, -1, 0, 1023);
}

bool decode_rmc(const Sentence& s, Rmc& r) {
  if (s.n_fields < 11) return false;
  int var_sign = 0;
  if (!(parse_time(s.field(0), r.time) && parse_char(s.field(1), "AV", r.status) &&
        parse_coordinate(s.field(2), s.field(3), true, r.lat_deg) &&
        parse_coordinate(s.field(4), s.field(5), false, r.lon_deg) &&
        parse_decimal(s.field(6), r.speed_kn) && non_negative(r.speed_kn) &&
        parse_decimal(s.field(7), r.course_deg) && parse_decimal(s.field(9), r.magvar_deg) &&
        parse_hemisphere(s.field(10), var_sign))) {
    return false;
  }
  // A receiver that lost its week number writes dates like "2208-1": the fix itself is still
  // good, so the date alone is dropped (and flagged) instead of the whole sentence.
  if (!parse_date(s.field(8), r.date)) {
    r.date.reset();
    r.date_malformed = true;
  }
  if (!std::isnan(r.magvar_deg) && var_sign < 0) r.magvar_deg = -r.magvar_deg;
  r.has_mode = s.n_fields >= 12;
  if (r.has_mode && !parse_char(s.field(11), kRmcModes, r.mode)) return false;
  r.has_nav_status = s.n_fields >= 13;
  if (r.has_nav_status && !parse_char(s.field(12), kNavStatus, r.nav_status)) return false;
  return true;
}

bool decode_vtg(const Sentence& s, Vtg& v) {
  if (s.n_fields < 6) return false;
  if (!(parse_decimal(s.field(0), v.course_true_deg) && unit(s.field(1), 'T') &&
        parse_decimal(s.field(2), v.course_mag_deg) && unit(s.field(3), 'M') &&
        parse_decimal(s.field(4), v.speed_kn) && unit(s.field(5), 'N') && non_negative(v.speed_kn) &&
        parse_decimal(s.field(6), v.speed_kmh) && unit(s.field(7), 'K') && non_negative(v.speed_kmh))) {
    return false;
  }
  v.has_mode = s.n_fields >= 9;
  return !v.has_mode || parse_char(s.field(8), kRmcModes, v.mode);
}

bool decode_gsa(const Sentence& s, Gsa& g) {
  if (s.n_fields < 17) return false;
  if (!(parse_char(s.field(0), "AM", g.selection) && parse_count(s.field(1), g.fix_mode, 0, 1, 3))) {
    return false;
  }
  for (std::size_t i = 0; i < 12; ++i) {
    if (!parse_count(s.field(2 + i), g.prn[i], 0, 1, 999)) return false;
  }
  return parse_decimal(s.field(14), g.pdop) && parse_decimal(s.field(15), g.hdop) &&
         parse_decimal(s.field(16), g.vdop) && non_negative(g.pdop) && non_negative(g.hdop) &&
         non_negative(g.vdop) && (s.n_fields < 18 || parse_count(s.field(17), g.system_id, -1, 0, 15));
}

bool decode_gsv(const Sentence& s, Gsv& g) {
  if (s.n_fields < 3) return false;
  const std::size_t rest = s.n_fields - 3;
  if (rest % 4 > 1 || rest / 4 > 4) return false;
  if (!(parse_count(s.field(0), g.total_messages, 0, 1, 99) &&
        parse_count(s.field(1), g.message_number, 0, 1, 99) &&
        parse_count(s.field(2), g.satellites_in_view, -1, 0, 999))) {
    return false;
  }
  if (g.total_messages == 0 || g.message_number == 0 || g.message_number > g.total_messages) return false;
  g.n_blocks = static_cast<int>(rest / 4);
  for (std::size_t b = 0; b < rest / 4; ++b) {
    GsvSatellite& sat = g.satellites[b];
    const std::size_t f = 3 + 4 * b;
    if (!(parse_count(s.field(f), sat.prn, -1, 1, 999) && parse_decimal(s.field(f + 1), sat.elevation_deg) &&
          parse_decimal(s.field(f + 2), sat.azimuth_deg) && parse_decimal(s.field(f + 3), sat.snr_dbhz))) {
      return false;
    }
  }
  return rest % 4 == 0 || parse_count(s.field(s.n_fields - 1), g.signal_id, -1, 0, 15);
}

bool decode_gll(const Sentence& s, Gll& g) {
  if (s.n_fields < 6) return false;
  if (!(parse_coordinate(s.field(0), s.field(1), true, g.lat_deg) &&
        parse_coordinate(s.field(2), s.field(3), false, g.lon_deg) && parse_time(s.field(4), g.time) &&
        parse_char(s.field(5), "AV", g.status))) {
    return false;
  }
  g.has_mode = s.n_fields >= 7;
  return !g.has_mode || parse_char(s.field(6), kRmcModes, g.mode);
}

bool decode_zda(const Sentence& s, Zda& z) {
  if (s.n_fields < 4) return false;
  if (!(parse_time(s.field(0), z.time) && parse_count(s.field(1), z.day, 0, 1, 31) &&
        parse_count(s.field(2), z.month, 0, 1, 12) && parse_count(s.field(3), z.year, 0, 1970, 9999) &&
        parse_count(s.field(4), z.zone_hours, 0, -13, 13) && parse_count(s.field(5), z.zone_minutes, 0, 0, 59))) {
    return false;
  }
  const bool any = z.day || z.month || z.year;
  return !any || (z.day && z.month && z.year);
}

bool decode_gns(const Sentence& s, Gns& g) {
  if (s.n_fields < 12) return false;
  if (!(parse_time(s.field(0), g.time) && parse_coordinate(s.field(1), s.field(2), true, g.lat_deg) &&
        parse_coordinate(s.field(3), s.field(4), false, g.lon_deg))) {
    return false;
  }
  const std::string_view modes = s.field(5);
  if (modes.size() > g.mode.size()) return false;
  for (char c : modes) {
    if (kRmcModes.find(c) == std::string_view::npos) return false;
    g.mode[static_cast<std::size_t>(g.n_modes++)] = c;
  }
  if (!(parse_count(s.field(6), g.satellites, -1, 0, 999) && parse_decimal(s.field(7), g.hdop) &&
        non_negative(g.hdop) && parse_decimal(s.field(8), g.alt_msl_m) && parse_decimal(s.field(9), g.geoid_sep_m) &&
        parse_decimal(s.field(10), g.dgps_age_s) && parse_count(s.field(11), g.dgps_station, -1, 0, 1023))) {
    return false;
  }
  g.has_nav_status = s.n_fields >= 13;
  return !g.has_nav_status || parse_char(s.field(12), kNavStatus, g.nav_status);
}

constexpr std::string_view kPubxNavStatus[] = {"NF", "DR", "G2", "G3", "D2", "D3", "RK", "TT"};

bool decode_pubx_position(const Sentence& s, PubxPosition& p) {
  // "00" plus 19 fields; the spec's last two (reserved, DR used) are read for shape only.
  if (s.n_fields < 20 || s.field(0) != "00") return false;
  const std::string_view status = s.field(7);
  bool known_status = false;
  for (auto k : kPubxNavStatus) known_status = known_status || k == status;
  if (!known_status) return false;
  p.nav_status = {status[0], status[1]};
  std::optional<std::int64_t> reserved, dr;
  return parse_time(s.field(1), p.time) &&
         parse_coordinate(s.field(2), s.field(3), true, p.lat_deg) &&
         parse_coordinate(s.field(4), s.field(5), false, p.lon_deg) &&
         parse_decimal(s.field(6), p.alt_hae_m) &&
         parse_decimal(s.field(8), p.h_acc_m) && non_negative(p.h_acc_m) &&
         parse_decimal(s.field(9), p.v_acc_m) && non_negative(p.v_acc_m) &&
         parse_decimal(s.field(10), p.speed_kmh) && non_negative(p.speed_kmh) &&
         parse_decimal(s.field(11), p.course_deg) &&
         parse_decimal(s.field(12), p.vel_down_m_s) &&
         parse_decimal(s.field(13), p.diff_age_s) && non_negative(p.diff_age_s) &&
         parse_decimal(s.field(14), p.hdop) && non_negative(p.hdop) &&
         parse_decimal(s.field(15), p.vdop) && non_negative(p.vdop) &&
         parse_decimal(s.field(16), p.tdop) && non_negative(p.tdop) &&
         parse_count(s.field(17), p.satellites, -1, 0, 999) && parse_integer(s.field(18), reserved) &&
         parse_integer(s.field(19), dr);
}

template <class T>
bool decode_into(const Sentence& s, bool (*decode)(const Sentence&, T&), Message& m) {
  T value;
  if (!decode(s, value)) return false;
  m.data = value;
  return true;
}

}  // namespace

bool Rmc::valid() const {
  if (status != 'A') return false;
  if (has_mode && (mode == '\0' || mode == 'N')) return false;
  if (has_nav_status && !(nav_status == 'S' || nav_status == 'C' || nav_status == 'U')) return false;
  return true;
}

double Vtg::speed_m_s() const {
  if (!std::isnan(speed_kn)) return speed_kn * kKnotToMetrePerSecond;
  return speed_kmh / 3.6;
}

int Gsa::satellites_used() const {
  int n = 0;
  for (int p : prn) n += p != 0;
  return n;
}

std::optional<Date> Zda::date() const {
  if (!day) return std::nullopt;
  return Date{day, month, year};
}

bool Gns::valid() const {
  if (has_nav_status && nav_status == 'V') return false;
  for (int i = 0; i < n_modes; ++i) {
    if (mode[static_cast<std::size_t>(i)] != 'N') return true;
  }
  return false;
}

bool Gns::differential() const {
  for (int i = 0; i < n_modes; ++i) {
    const char c = mode[static_cast<std::size_t>(i)];
    if (c == 'D' || c == 'R' || c == 'F' || c == 'P') return true;
  }
  return false;
}

bool PubxPosition::valid() const {
  const std::string_view st(nav_status.data(), 2);
  return (st == "G2" || st == "G3" || st == "D2" || st == "D3" || st == "RK") &&
         !std::isnan(lat_deg) && !std::isnan(lon_deg);
}

bool PubxPosition::three_d() const {
  const std::string_view st(nav_status.data(), 2);
  return st == "G3" || st == "D3" || st == "RK";
}

bool PubxPosition::differential() const {
  const std::string_view st(nav_status.data(), 2);
  return st == "D2" || st == "D3";
}

std::optional<TimeOfDay> Message::time() const {
  if (auto* g = std::get_if<Gga>(&data)) return g->time;
  if (auto* r = std::get_if<Rmc>(&data)) return r->time;
  if (auto* l = std::get_if<Gll>(&data)) return l->time;
  if (auto* z = std::get_if<Zda>(&data)) return z->time;
  if (auto* n = std::get_if<Gns>(&data)) return n->time;
  if (auto* p = std::get_if<PubxPosition>(&data)) return p->time;
  return std::nullopt;
}

Reject decode_sentence(const Sentence& s, Message& out) {
  Message m;
  if (s.kind == AddressKind::kProprietary) {
    for (std::size_t i = 0; i < 3; ++i) m.manufacturer[i] = s.type[i];
    if (s.address == "PUBX" && s.field(0) == "00") {
      if (s.fields_truncated || !decode_into<PubxPosition>(s, decode_pubx_position, m)) return Reject::kSyntax;
      m.type = MessageType::kPubxPosition;
      out = m;
      return Reject::kNone;
    }
    m.type = MessageType::kProprietary;
    out = m;
    return Reject::kNone;
  }
  m.talker = {s.talker[0], s.talker[1]};
  if (s.kind == AddressKind::kQuery) {
    m.type = MessageType::kQuery;
    out = m;
    return Reject::kNone;
  }
  if (!supported_talker(s.talker)) return Reject::kUnsupported;
  if (s.fields_truncated) return Reject::kSyntax;
  const std::string_view t = s.type;
  bool ok = false;
  if (t == "GGA") {
    m.type = MessageType::kGga;
    ok = decode_into<Gga>(s, decode_gga, m);
  } else if (t == "RMC") {
    m.type = MessageType::kRmc;
    ok = decode_into<Rmc>(s, decode_rmc, m);
  } else if (t == "VTG") {
    m.type = MessageType::kVtg;
    ok = decode_into<Vtg>(s, decode_vtg, m);
  } else if (t == "GSA") {
    m.type = MessageType::kGsa;
    ok = decode_into<Gsa>(s, decode_gsa, m);
  } else if (t == "GSV") {
    m.type = MessageType::kGsv;
    ok = decode_into<Gsv>(s, decode_gsv, m);
  } else if (t == "GLL") {
    m.type = MessageType::kGll;
    ok = decode_into<Gll>(s, decode_gll, m);
  } else if (t == "ZDA") {
    m.type = MessageType::kZda;
    ok = decode_into<Zda>(s, decode_zda, m);
  } else if (t == "GNS") {
    m.type = MessageType::kGns;
    ok = decode_into<Gns>(s, decode_gns, m);
  } else {
    return Reject::kUnsupported;
  }
  if (!ok) return Reject::kSyntax;
  out = m;
  return Reject::kNone;
}

Reject parse_message(std::string_view text, const ParseOptions& options, Message& out) {
  Sentence s;
  const CheckOptions check{options.require_checksum, options.lenient_text, options.max_len};
  if (Reject r = split_sentence(text, check, s); r != Reject::kNone) return r;
  return decode_sentence(s, out);
}

}  // namespace insd::nmea
