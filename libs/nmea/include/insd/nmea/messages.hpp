// The sentences insd decodes, as plain structs, and the parser that fills them.
//
// Supported: GGA, RMC, VTG, GSA, GSV, GLL, ZDA, GNS from the talkers GP (GPS), GN (combined GNSS),
// GL (GLONASS), GA (Galileo), GB and BD (BeiDou). NMEA 4.10 additions are read by position and
// never confused with older fields: RMC's navigational status (field 13), GSA's system id
// (field 18), GSV's signal id (the field left over after the 4-field satellite blocks). One
// proprietary sentence is decoded: u-blox's PUBX,00, the only common NMEA-framed output with a
// vertical velocity. Other proprietary ($P...) and query sentences are recognised and accepted but
// not decoded here.
//
// Absent values follow records.hpp: NaN for numbers, std::nullopt for times and dates, -1 for
// counts, '\0' for status letters. A sentence whose any field is malformed is rejected as a whole.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>
#include <variant>

#include "insd/nmea/fields.hpp"
#include "insd/nmea/reject.hpp"
#include "insd/nmea/sentence.hpp"

namespace insd::nmea {

inline constexpr double kAbsent = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kKnotToMetrePerSecond = 1852.0 / 3600.0;

enum class MessageType : std::uint8_t {
  kGga, kRmc, kVtg, kGsa, kGsv, kGll, kZda, kGns,
  kPubxPosition,  // u-blox $PUBX,00
  kProprietary,  // accepted, not decoded (Message::manufacturer says whose)
  kQuery,        // accepted, not decoded
};

struct Gga {
  std::optional<TimeOfDay> time;
  double lat_deg = kAbsent, lon_deg = kAbsent;
  int quality = 0;          // 0 invalid, 1 GPS, 2 DGPS, 3 PPS, 4 RTK fixed, 5 RTK float, 6 DR, ...
  int satellites = -1;      // in use
  double hdop = kAbsent;
  double alt_msl_m = kAbsent;    // antenna altitude above mean sea level (geoid)
  double geoid_sep_m = kAbsent;  // geoid above the WGS-84 ellipsoid
  double dgps_age_s = kAbsent;
  int dgps_station = -1;
};

struct Rmc {
  std::optional<TimeOfDay> time;
  char status = '\0';  // 'A' valid, 'V' warning
  double lat_deg = kAbsent, lon_deg = kAbsent;
  double speed_kn = kAbsent;
  double course_deg = kAbsent;  // true
  std::optional<Date> date;
  bool date_malformed = false;  // the date field was present but unreadable ("2208-1", see gpsd)
  double magvar_deg = kAbsent;  // east positive
  bool has_mode = false;        // NMEA 2.3 FAA mode field present (even if empty)
  char mode = '\0';             // A D E F M N P R S
  bool has_nav_status = false;  // NMEA 4.10 navigational status present (even if empty)
  char nav_status = '\0';       // S safe, C caution, U unsafe, V not valid
  // Valid fix: status A, the mode (if the field exists) one of ADEFMPRS, the navigational status
  // (if it exists) one of SCU. A field that exists but is empty does not vouch for the fix.
  bool valid() const;
};

struct Vtg {
  double course_true_deg = kAbsent, course_mag_deg = kAbsent;
  double speed_kn = kAbsent, speed_kmh = kAbsent;
  bool has_mode = false;
  char mode = '\0';
  bool valid() const { return mode != 'N'; }
  double speed_m_s() const;  // from knots, else km/h; NaN if neither
};

struct Gsa {
  char selection = '\0';  // 'A' automatic, 'M' manual 2D/3D
  int fix_mode = 0;       // 1 none, 2 2D, 3 3D, 0 empty
  std::array<int, 12> prn{};  // 0 = empty slot
  double pdop = kAbsent, hdop = kAbsent, vdop = kAbsent;
  int system_id = -1;     // NMEA 4.10: 1 GPS, 2 GLONASS, 3 Galileo, 4 BeiDou, 5 QZSS, 6 NavIC
  int satellites_used() const;
};

struct GsvSatellite {
  int prn = -1;  // -1 = empty block
  double elevation_deg = kAbsent, azimuth_deg = kAbsent, snr_dbhz = kAbsent;
};

struct Gsv {
  int total_messages = 0, message_number = 0, satellites_in_view = -1;
  std::array<GsvSatellite, 4> satellites{};
  int n_blocks = 0;     // satellite blocks present in the sentence (some may be empty)
  int signal_id = -1;   // NMEA 4.10
};

struct Gll {
  double lat_deg = kAbsent, lon_deg = kAbsent;
  std::optional<TimeOfDay> time;
  char status = '\0';
  bool has_mode = false;
  char mode = '\0';
  bool valid() const { return status == 'A' && mode != 'N'; }
};

struct Zda {
  std::optional<TimeOfDay> time;
  int day = 0, month = 0, year = 0;  // 0 = empty
  int zone_hours = 0, zone_minutes = 0;
  std::optional<Date> date() const;
};

struct Gns {
  std::optional<TimeOfDay> time;
  double lat_deg = kAbsent, lon_deg = kAbsent;
  std::array<char, 8> mode{};  // one letter per constellation (GPS, GLONASS, Galileo, BeiDou, ...)
  int n_modes = 0;
  int satellites = -1;
  double hdop = kAbsent, alt_msl_m = kAbsent, geoid_sep_m = kAbsent, dgps_age_s = kAbsent;
  int dgps_station = -1;
  bool has_nav_status = false;
  char nav_status = '\0';
  // Some constellation has a fix (a mode letter other than N) and the nav status is not V.
  bool valid() const;
  bool differential() const;
};

// u-blox $PUBX,00 (POSITION): position, accuracy estimates and the NED velocity in one sentence,
// per the u-blox 6/7/8 protocol specifications.
struct PubxPosition {
  std::optional<TimeOfDay> time;
  double lat_deg = kAbsent, lon_deg = kAbsent;
  double alt_hae_m = kAbsent;        // altitude above the user datum ellipsoid (WGS-84 by default)
  std::array<char, 2> nav_status{};  // NF DR G2 G3 D2 D3 RK TT
  double h_acc_m = kAbsent, v_acc_m = kAbsent;  // the receiver's 1-sigma accuracy estimates
  double speed_kmh = kAbsent;
  double course_deg = kAbsent;
  double vel_down_m_s = kAbsent;     // vertical velocity, positive down
  double diff_age_s = kAbsent;
  double hdop = kAbsent, vdop = kAbsent, tdop = kAbsent;
  int satellites = -1;
  // A GNSS position: stand-alone or differential 2D/3D, or GNSS combined with dead reckoning.
  bool valid() const;
  bool three_d() const;       // G3, D3, RK
  bool differential() const;  // D2, D3
};

struct Message {
  MessageType type = MessageType::kProprietary;
  std::array<char, 2> talker{};      // "GP", "GN", ... (empty for proprietary)
  std::array<char, 3> manufacturer{};  // proprietary: "MTK", "UBX", ...
  std::variant<std::monostate, Gga, Rmc, Vtg, Gsa, Gsv, Gll, Zda, Gns, PubxPosition> data;
  // The time the sentence carries (GGA, RMC, GLL, ZDA, GNS, PUBX,00), if any.
  std::optional<TimeOfDay> time() const;
};

struct ParseOptions {
  bool require_checksum = true;
  bool lenient_text = false;  // see CheckOptions
  std::size_t max_len = 0;    // 0 = no limit
};

// Frames and decodes one sentence. On success returns Reject::kNone and sets `out`; otherwise
// `out` is left exactly as it was.
Reject parse_message(std::string_view text, const ParseOptions& options, Message& out);
// The same from an already split sentence.
Reject decode_sentence(const Sentence& s, Message& out);

}  // namespace insd::nmea
