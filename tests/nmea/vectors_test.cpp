// The peer test suites (minmea, pynmea2) as data: every case must give the expected acceptance
// or rejection, and every expected value must match what insd decodes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "insd/nmea/fields.hpp"
#include "insd/nmea/messages.hpp"
#include "insd/nmea/sentence.hpp"
#include "test_data.hpp"

namespace insd::nmea {
namespace {

using testing::Vector;

// Keys that carry no value to compare, or whose value is a peer library's internal
// representation of something compared under another key.
const std::set<std::string> kMetaKeys = {"api", "src", "note", "reason", "why", "strict_ok", "asserted",
                                         "len", "xor", "fmt", "fmt2"};
// minmea's fixed-point form of lat/lon (compared as degrees under lat/lon) and unit letters
// (validated to be 'M' by the parser, not stored).
const std::set<std::string> kRepresentationKeys = {"lat_raw", "lon_raw", "alt_units", "geoid_units"};

std::string num(double v) {
  if (std::isnan(v)) return "empty";
  char b[40];
  std::snprintf(b, sizeof b, "%.12g", v);
  return b;
}
std::string num(int v, int absent = -1) { return v == absent ? "empty" : std::to_string(v); }
std::string chr(char c) { return c == '\0' ? "0" : std::string(1, c); }
std::string time_str(const std::optional<TimeOfDay>& t) {
  if (!t) return "empty";
  char b[40];
  std::snprintf(b, sizeof b, "%02d:%02d:%02d.%06d", t->hour, t->minute, t->second, t->nanosecond / 1000);
  return b;
}
std::string date_str(const std::optional<Date>& d, bool iso) {
  if (!d) return "empty";
  char b[40];
  if (iso) {
    std::snprintf(b, sizeof b, "%04d-%02d-%02d", full_year(d->year), d->month, d->day);
  } else {
    std::snprintf(b, sizeof b, d->year >= 100 ? "%02d-%02d-%04d" : "%02d-%02d-%02d", d->day, d->month, d->year);
  }
  return b;
}

// Splits on the separators the vector files use inside one value.
std::vector<std::string> tokens(const std::string& s) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == '|' || c == '/' || c == ',' || c == ':') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

bool is_empty_word(const std::string& t) { return t == "empty" || t == "None" || t.rfind("(empty", 0) == 0; }

// Expected values may carry a comment in parentheses: "0(absent)", "+11.3(E)", "0.0(empty->0)".
std::string strip_comment(const std::string& v) {
  if (v.find("(empty") != std::string::npos) return "empty";
  const auto p = v.find('(');
  return p == std::string::npos ? v : v.substr(0, p);
}

void expect_same(const std::string& key, const std::string& expected_raw, const std::string& actual, const Vector& v) {
  const std::string expected = strip_comment(expected_raw);
  const auto e = tokens(expected);
  const auto a = tokens(actual);
  ASSERT_EQ(e.size(), a.size()) << "line " << v.line << " key " << key << ": expected " << expected << ", got " << actual;
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (is_empty_word(e[i]) || is_empty_word(a[i])) {
      EXPECT_TRUE(is_empty_word(e[i]) && is_empty_word(a[i]))
          << "line " << v.line << " key " << key << ": expected " << expected << ", got " << actual;
      continue;
    }
    char* end_e = nullptr;
    char* end_a = nullptr;
    const double de = std::strtod(e[i].c_str(), &end_e);
    const double da = std::strtod(a[i].c_str(), &end_a);
    if (!e[i].empty() && *end_e == '\0' && !a[i].empty() && *end_a == '\0') {
      EXPECT_NEAR(de, da, 1e-7) << "line " << v.line << " key " << key;
    } else {
      EXPECT_EQ(e[i], a[i]) << "line " << v.line << " key " << key;
    }
  }
}

using Actual = std::map<std::string, std::string>;

Actual describe(const Message& m, const Sentence& s, bool iso_dates) {
  Actual a;
  a["talker"] = std::string(m.talker.data(), 2);
  if (auto* g = std::get_if<Gga>(&m.data)) {
    a["time"] = time_str(g->time);
    a["lat"] = num(g->lat_deg);
    a["lon"] = num(g->lon_deg);
    a["fix_quality"] = num(g->quality);
    a["sats"] = num(g->satellites);
    a["hdop"] = num(g->hdop);
    a["alt"] = num(g->alt_msl_m);
    a["geoid_sep"] = num(g->geoid_sep_m);
    a["dgps_age"] = num(g->dgps_age_s);
    a["dgps_station"] = num(g->dgps_station);
    a["is_valid"] = g->quality > 0 ? "1" : "0";
  } else if (auto* r = std::get_if<Rmc>(&m.data)) {
    a["time"] = time_str(r->time);
    a["valid"] = a["is_valid"] = r->valid() ? "1" : "0";
    a["status"] = r->status == '\0' ? "empty" : chr(r->status);
    a["lat"] = num(r->lat_deg);
    a["lon"] = num(r->lon_deg);
    a["speed_kn"] = num(r->speed_kn);
    a["course"] = num(r->course_deg);
    a["date"] = date_str(r->date, iso_dates);
    a["variation"] = num(r->magvar_deg);
    a["mode"] = !r->has_mode ? "absent" : (r->mode == '\0' ? "empty" : chr(r->mode));
    a["nav_status"] = !r->has_nav_status ? "absent" : (r->nav_status == '\0' ? "empty" : chr(r->nav_status));
  } else if (auto* t = std::get_if<Vtg>(&m.data)) {
    a["track_true"] = num(t->course_true_deg);
    a["track_mag"] = a["mag_track"] = num(t->course_mag_deg);
    a["speed_kn"] = num(t->speed_kn);
    a["speed_kph"] = a["spd_kmph"] = num(t->speed_kmh);
    a["faa_mode"] = chr(t->mode);
  } else if (auto* gsa = std::get_if<Gsa>(&m.data)) {
    a["mode"] = chr(gsa->selection);
    a["fix_type"] = num(gsa->fix_mode, 0);
    std::string sats;
    for (std::size_t i = 0; i < 12; ++i) sats += (i ? "," : "") + std::to_string(gsa->prn[i]);
    a["sats"] = sats;
    a["pdop"] = num(gsa->pdop);
    a["hdop"] = num(gsa->hdop);
    a["vdop"] = num(gsa->vdop);
    a["is_valid"] = gsa->fix_mode >= 2 ? "1" : "0";
  } else if (auto* gsv = std::get_if<Gsv>(&m.data)) {
    a["total_msgs"] = num(gsv->total_messages);
    a["msg_nr"] = num(gsv->message_number);
    a["total_sats"] = num(gsv->satellites_in_view);
    std::string sats;
    for (std::size_t i = 0; i < 4; ++i) {
      const GsvSatellite& b = gsv->satellites[i];
      sats += i ? "|" : "";
      sats += (static_cast<int>(i) >= gsv->n_blocks || b.prn < 0)
                  ? "empty"
                  : num(b.prn) + "/" + num(b.elevation_deg) + "/" + num(b.azimuth_deg) + "/" + num(b.snr_dbhz);
      a["snr_" + std::to_string(i + 1)] = static_cast<int>(i) < gsv->n_blocks ? num(b.snr_dbhz) : "empty";
    }
    a["sats"] = sats;
  } else if (auto* l = std::get_if<Gll>(&m.data)) {
    a["lat"] = num(l->lat_deg);
    a["lon"] = num(l->lon_deg);
    a["time"] = time_str(l->time);
    a["status"] = chr(l->status);
    a["mode"] = chr(l->mode);
    a["is_valid"] = l->valid() ? "1" : "0";
  } else if (auto* z = std::get_if<Zda>(&m.data)) {
    a["time"] = time_str(z->time);
    a["date"] = date_str(z->date(), iso_dates);
    a["hour_offset"] = std::to_string(z->zone_hours);
    a["minute_offset"] = std::to_string(z->zone_minutes);
  } else if (auto* p = std::get_if<PubxPosition>(&m.data)) {
    a["manufacturer"] = std::string(m.manufacturer.data(), 3);
    a["msg"] = std::string(s.field(0));
    a["time"] = time_str(p->time);
    a["lat"] = num(p->lat_deg);
    a["lat_dir"] = p->lat_deg < 0.0 ? "S" : "N";
  } else if (m.type == MessageType::kProprietary) {
    a["manufacturer"] = std::string(m.manufacturer.data(), 3);
    // The first data field, which names the message within a manufacturer's set (PUBX,00).
    a["msg"] = std::string(s.field(0));
  }
  return a;
}

// Keys of proprietary sentences that describe their payload: insd recognises proprietary
// sentences (their framing, checksum and manufacturer) but decodes none of them except u-blox's
// PUBX,00 (above) and MTK's PMTK001 acknowledgement (mtk_test.cpp).
const std::set<std::string> kProprietaryPayloadKeys = {"data0", "time", "lat", "lat_dir", "date", "clk_bias", "num_sv"};

void check_values(const Vector& v, const Message& m, const Sentence& s, bool iso_dates) {
  const Actual a = describe(m, s, iso_dates);
  for (const auto& [key, expected] : v.kv) {
    if (kMetaKeys.count(key) || kRepresentationKeys.count(key)) continue;
    if (m.type == MessageType::kProprietary && kProprietaryPayloadKeys.count(key)) continue;
    auto it = a.find(key);
    ASSERT_NE(it, a.end()) << "line " << v.line << ": no decoded value for expected key " << key;
    expect_same(key, expected, it->second, v);
  }
}

TEST(MinmeaVectors, EverySentenceCaseIsAcceptedOrRejectedAsExpectedWithItsValues) {
  const auto vectors = testing::load_vectors(testing::data_dir() + "/nmea/minmea_vectors.txt");
  ASSERT_GT(vectors.size(), 60u);
  for (const Vector& v : vectors) {
    SCOPED_TRACE("minmea_vectors.txt line " + std::to_string(v.line));
    const std::string api = v.get("api");
    if (api == "checksum") {
      EXPECT_EQ(checksum(v.text), std::stoi(v.get("xor"), nullptr, 16));
      continue;
    }
    Sentence s;
    const Reject lenient = split_sentence(v.text, CheckOptions{false, false, 0}, s);
    EXPECT_EQ(lenient == Reject::kNone, v.expect_ok) << to_string(lenient);
    if (v.has("strict_ok")) {
      const Reject strict = split_sentence(v.text, CheckOptions{true, false, 0}, s);
      EXPECT_EQ(strict == Reject::kNone, v.get("strict_ok") == "1") << to_string(strict);
    }
    if (api == "check" || !v.expect_ok) continue;

    Message m;
    const Reject r = parse_message(v.text, ParseOptions{false, false, 0}, m);
    // GBS, GST and BWC are valid sentences insd has no use for: they must frame correctly (above)
    // and be reported as unsupported, never as malformed.
    if (api == "parse_gbs" || api == "parse_gst" || api == "scan_bwc") {
      EXPECT_EQ(r, Reject::kUnsupported);
      continue;
    }
    ASSERT_EQ(r, Reject::kNone) << to_string(r);
    ASSERT_EQ(split_sentence(v.text, CheckOptions{false, false, 0}, s), Reject::kNone);
    check_values(v, m, s, false);
  }
}

TEST(Pynmea2Vectors, EveryCaseIsAcceptedOrRejectedAsExpectedWithItsValues) {
  // pynmea2 parses text lines: surrounding whitespace and a missing '$' are tolerated and the
  // checksum is verified only when present, which is insd's lenient text mode.
  const ParseOptions text_mode{false, true, 0};
  const auto vectors = testing::load_vectors(testing::data_dir() + "/nmea/pynmea2_vectors.txt");
  ASSERT_GT(vectors.size(), 50u);
  for (const Vector& v : vectors) {
    SCOPED_TRACE("pynmea2_vectors.txt line " + std::to_string(v.line) + ": " + v.text);
    Message m;
    const Reject r = parse_message(v.text, text_mode, m);
    EXPECT_EQ(r == Reject::kNone, v.expect_ok) << to_string(r);
    if (r != Reject::kNone) continue;
    Sentence s;
    ASSERT_EQ(split_sentence(v.text, CheckOptions{false, true, 0}, s), Reject::kNone);
    check_values(v, m, s, true);
  }
}

TEST(Pynmea2Vectors, CorruptTruncatedSentenceIsRejectedEvenWithoutChecksumCheck) {
  Message m;
  EXPECT_EQ(parse_message("$GPRMC,172142.00,A,4805.30256324,N,11629.09084774,W,0.D", ParseOptions{false, false, 0}, m),
            Reject::kSyntax);
  EXPECT_EQ(parse_message("$GPRMC,172142.00,A,4805.30256324,N,11629.09084774,W,0.D", ParseOptions{true, false, 0}, m),
            Reject::kChecksumMissing);
}

TEST(NmeaParser, QuerySentenceNamesTalkerAndListener) {
  Sentence s;
  ASSERT_EQ(split_sentence("CCGPQ,GGA", CheckOptions{false, true, 0}, s), Reject::kNone);
  EXPECT_EQ(s.kind, AddressKind::kQuery);
  EXPECT_EQ(s.talker, "CC");
  EXPECT_EQ(s.type, "GP");
  EXPECT_EQ(s.field(0), "GGA");
}

TEST(NmeaParser, StreamModeRejectsWhatTextModeTolerates) {
  Message m;
  const ParseOptions stream{false, false, 0};
  EXPECT_EQ(parse_message("GPGSV,3,3,09,24,03,046,*47", stream, m), Reject::kGarbage);
  EXPECT_EQ(parse_message("  $GPGSV,3,3,09,24,03,046,*47", stream, m), Reject::kGarbage);
  EXPECT_EQ(parse_message("$GPGSV,3,3,09,24,03,046,*47  ", stream, m), Reject::kChecksumMismatch);
  EXPECT_EQ(parse_message("$GPGSV,3,3,09,24,03,046,*47\r\n", stream, m), Reject::kNone);
}

// ---------------------------------------------------------------------------------------------
// minmea's field scanners

// Scans `text` with a minmea-style format (f decimal, i integer, d direction, T time, D date,
// _ skip; after '/' fields are optional): a required field past the end fails, like minmea_scan.
bool scan(const std::string& fmt, std::string_view text, std::map<std::string, std::string>& got) {
  std::vector<std::string_view> fields;
  for (std::size_t start = 0;;) {
    const auto comma = text.find(',', start);
    fields.push_back(text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  bool optional = false;
  std::size_t i = 0;
  for (char c : fmt) {
    if (c == '/') {
      optional = true;
      continue;
    }
    if (i >= fields.size()) {
      if (optional) {
        got["scale"] = "0";
        continue;
      }
      return false;
    }
    const std::string_view f = fields[i++];
    switch (c) {
      case '_': break;
      case 'f': {
        double v = 0;
        if (!parse_decimal(f, v)) return false;
        got["f"] = num(v);
        break;
      }
      case 'i': {
        std::optional<std::int64_t> v;
        if (!parse_integer(f, v)) return false;
        got["value"] = std::to_string(v.value_or(0));  // minmea reads an empty integer as 0
        break;
      }
      case 'd': {
        int sign = 0;
        if (!parse_hemisphere(f, sign)) return false;
        got["dir"] = std::to_string(sign);
        break;
      }
      case 'T': {
        std::optional<TimeOfDay> t;
        if (!parse_time(f, t)) return false;
        got["h"] = t ? std::to_string(t->hour) : "-1";
        got["m"] = t ? std::to_string(t->minute) : "-1";
        got["s"] = t ? std::to_string(t->second) : "-1";
        got["us"] = t ? std::to_string(t->nanosecond / 1000) : "-1";
        break;
      }
      case 'D': {
        std::optional<Date> d;
        if (!parse_date(f, d)) return false;
        got["d"] = d ? std::to_string(d->day) : "-1";
        got["mo"] = d ? std::to_string(d->month) : "-1";
        got["y"] = d ? std::to_string(d->year) : "-1";
        break;
      }
      default: ADD_FAILURE() << "format letter " << c; return false;
    }
  }
  return true;
}

TEST(MinmeaFieldVectors, EveryFieldCaseIsAcceptedOrRejectedAsExpectedWithItsValues) {
  const auto vectors = testing::load_vectors(testing::data_dir() + "/nmea/minmea_field_vectors.txt");
  ASSERT_GT(vectors.size(), 50u);
  for (const Vector& v : vectors) {
    SCOPED_TRACE("minmea_field_vectors.txt line " + std::to_string(v.line) + ": " + v.text);
    const std::string fmt = v.has("fmt2") ? v.get("fmt2") : v.get("fmt");
    std::map<std::string, std::string> got;
    if (fmt == "t") {
      Sentence s;
      const bool ok = split_sentence(v.text, CheckOptions{false, false, 0}, s) == Reject::kNone &&
                      s.kind == AddressKind::kStandard;
      ASSERT_EQ(ok, v.expect_ok);
      if (ok) {
        EXPECT_EQ(s.talker, v.get("talker"));
        EXPECT_EQ(s.type, v.get("type"));
      }
    } else if (fmt == "gettime") {
      if (!v.expect_ok) {
        // "date year=-1 or time hours=-1": an empty date or time yields nothing to convert.
        std::optional<Date> d;
        std::optional<TimeOfDay> t;
        ASSERT_TRUE(parse_date("", d) && parse_time("", t));
        EXPECT_FALSE(d.has_value() || t.has_value());
        continue;
      }
      int day = 0, month = 0, year = 0, h = 0, mi = 0, sec = 0, us = 0;
      ASSERT_EQ(std::sscanf(v.text.c_str(), "date=%d-%d-%d time=%d:%d:%d.%d", &day, &month, &year, &h, &mi, &sec, &us), 7);
      const std::int64_t t = utc_ns(Date{day, month, year}, TimeOfDay{h, mi, sec, us * 1000});
      EXPECT_EQ(full_year(year), std::stoi(v.get("tm_year")));
      EXPECT_EQ(t / kNsPerSecond, std::stoll(v.get("tv_sec")));
    } else if (fmt == "tocoord") {
      const auto slash = v.text.find('/');
      const double value = std::stod(v.text.substr(0, slash));
      const double scale = std::stod(v.text.substr(slash + 1));
      const double deg = ddmm_to_degrees(scale == 0 ? kAbsent : value / scale);
      if (v.get("deg") == "NaN") {
        EXPECT_TRUE(std::isnan(deg));
      } else {
        EXPECT_NEAR(deg, std::stod(v.get("deg")), 1e-12);
      }
    } else {
      const bool ok = scan(fmt, v.text, got);
      ASSERT_EQ(ok, v.expect_ok);
      if (!ok) continue;
      for (const char* k : {"h", "m", "s", "us", "d", "mo", "y", "dir"}) {
        if (v.has(k)) {
          EXPECT_EQ(got[k], v.get(k)) << k;
        }
      }
      if (fmt == "i" && v.has("value")) {
        EXPECT_EQ(got["value"], v.get("value"));
      }
      if (fmt.find('f') != std::string::npos) {
        const double scale = std::stod(v.get("scale"));
        if (scale == 0) {
          EXPECT_TRUE(got.count("scale") || got["f"] == "empty");
        } else {
          // minmea keeps an int32 mantissa and truncates excess decimals: insd keeps the double,
          // which must agree to minmea's resolution.
          const double expected = std::stod(v.get("value")) / scale;
          EXPECT_NEAR(std::stod(got["f"]), expected, 1.0 / scale);
        }
      }
    }
  }
}

}  // namespace
}  // namespace insd::nmea
