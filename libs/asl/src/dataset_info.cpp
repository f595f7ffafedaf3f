#include "insd/asl/dataset_info.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include <toml++/toml.h>

#include "insd/fixed_name.hpp"
#include "insd/navmath/angles.hpp"

namespace insd::asl {

namespace {

std::string key_error(std::string_view key, std::string_view expected) {
  return "key '" + std::string(key) + "': expected " + std::string(expected);
}

template <typename T>
bool read_number(const toml::table& t, std::string_view key, double& out,
                 const std::filesystem::path& source) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return false;
  const std::optional<double> v = n->value<double>();  // integers convert too
  if (!v) throw_data_error(source, n->source().begin.line, key_error(key, "a number"));
  out = *v;
  return true;
}

std::string read_string(const toml::table& t, std::string_view key, const std::filesystem::path& source) {
  const toml::node* n = t.get(key);
  if (n == nullptr) return {};
  const std::optional<std::string> v = n->value<std::string>();
  if (!v) throw_data_error(source, n->source().begin.line, key_error(key, "a string"));
  return *v;
}

[[noreturn]] void bad_choice(const toml::table& t, std::string_view key, std::string_view choices,
                             const std::filesystem::path& source) {
  throw_data_error(source, t.get(key)->source().begin.line, key_error(key, choices));
}

}  // namespace

std::string_view to_string(BodyFrame f) {
  switch (f) {
    case BodyFrame::kFrd: return "FRD";
    case BodyFrame::kFlu: return "FLU";
    case BodyFrame::kSensor: return "sensor";
  }
  return "?";
}
std::string_view to_string(WorldFrame f) { return f == WorldFrame::kNed ? "NED" : "ENU"; }
std::string_view to_string(TruthKind k) {
  switch (k) {
    case TruthKind::kNone: return "none";
    case TruthKind::kOrientation: return "orientation";
    case TruthKind::kNavigation: return "navigation";
  }
  return "?";
}

std::int64_t parse_utc_iso8601(std::string_view s, const std::filesystem::path& source) {
  auto fail = [&]() -> std::int64_t {
    throw_data_error(source, 0, "'" + std::string(s) + "' is not a UTC time YYYY-MM-DDTHH:MM:SS[.fff]Z");
  };
  auto num = [&](std::size_t pos, std::size_t len) {
    int v = 0;
    if (pos + len > s.size()) fail();
    // Digits only: from_chars would take "-1" as an hour.
    for (std::size_t i = pos; i < pos + len; ++i) {
      if (s[i] < '0' || s[i] > '9') fail();
    }
    const auto [end, ec] = std::from_chars(s.data() + pos, s.data() + pos + len, v);
    if (ec != std::errc{} || end != s.data() + pos + len) fail();
    return v;
  };
  if (s.size() < 20 || s[4] != '-' || s[7] != '-' || (s[10] != 'T' && s[10] != ' ') || s[13] != ':' ||
      s[16] != ':' || s.back() != 'Z') {
    fail();
  }
  // Nanoseconds since 1970 in an int64 reach from 1677 to 2262; a data set's clock is well inside
  // 1900..2200, and a year outside it is a typo (found by fuzz_dataset: "4048-..." overflowed).
  const int year = num(0, 4);
  if (year < 1900 || year > 2200) {
    throw_data_error(source, 0, "'" + std::string(s) + "': the year must be in 1900..2200");
  }
  const std::chrono::year_month_day ymd{std::chrono::year{year},
                                        std::chrono::month{static_cast<unsigned>(num(5, 2))},
                                        std::chrono::day{static_cast<unsigned>(num(8, 2))}};
  if (!ymd.ok()) fail();
  const int hh = num(11, 2), mm = num(14, 2), ss = num(17, 2);
  if (hh > 23 || mm > 59 || ss > 60) fail();
  std::int64_t frac_ns = 0;
  if (s.size() > 20) {
    if (s[19] != '.') fail();
    const std::string_view digits = s.substr(20, s.size() - 21);
    if (digits.empty() || digits.size() > 9) fail();
    std::int64_t scale = 1'000'000'000;
    for (const char c : digits) {
      if (c < '0' || c > '9') fail();
      scale /= 10;
      frac_ns += (c - '0') * scale;
    }
  }
  const std::int64_t days = std::chrono::sys_days{ymd}.time_since_epoch().count();
  return ((days * 24 + hh) * 60 + mm) * 60'000'000'000LL + ss * 1'000'000'000LL + frac_ns;
}

DatasetInfo parse_dataset_info(std::string_view text, const std::filesystem::path& source) {
  toml::table t;
  try {
    t = toml::parse(text, source.string());
  } catch (const toml::parse_error& e) {
    throw_data_error(source, e.source().begin.line, std::string(e.description()));
  }
  DatasetInfo info;
  info.present = true;
  info.name = read_string(t, "name", source);

  const std::string body = read_string(t, "body_frame", source);
  if (body == "FRD" || body.empty()) info.body_frame = BodyFrame::kFrd;
  else if (body == "FLU") info.body_frame = BodyFrame::kFlu;
  else if (body == "sensor") info.body_frame = BodyFrame::kSensor;
  else bad_choice(t, "body_frame", "\"FRD\", \"FLU\" or \"sensor\"", source);
  if (const std::string vehicle = read_string(t, "vehicle", source); !vehicle.empty()) {
    if (const auto kind = vehicle_kind_of(vehicle)) info.vehicle = *kind;
    else bad_choice(t, "vehicle", "\"generic\", \"multirotor\" or \"ground\"", source);
  }
  info.imu_model = read_string(t, "imu_model", source);

  const std::string world = read_string(t, "world_frame", source);
  if (world == "NED" || world.empty()) info.world_frame = WorldFrame::kNed;
  else if (world == "ENU") info.world_frame = WorldFrame::kEnu;
  else bad_choice(t, "world_frame", "\"NED\" or \"ENU\"", source);

  const std::string truth = read_string(t, "truth", source);
  if (truth.empty() || truth == "none") info.truth = TruthKind::kNone;
  else if (truth == "orientation") info.truth = TruthKind::kOrientation;
  else if (truth == "navigation") info.truth = TruthKind::kNavigation;
  else bad_choice(t, "truth", "\"orientation\", \"navigation\" or \"none\"", source);

  read_number<double>(t, "imu_rate_hz", info.imu_rate_hz, source);
  read_number<double>(t, "magnetic_declination_deg", info.magnetic_declination_deg, source);
  read_number<double>(t, "magnetic_dip_deg", info.magnetic_dip_deg, source);
  read_number<double>(t, "gnss_error_tau_s", info.gnss_error_tau_s, source);
  read_number<double>(t, "gnss_error_sigma_m", info.gnss_error_sigma_m, source);
  if (const toml::node* n = t.get("magnetic_field_uT")) {
    const toml::array* a = n->as_array();
    if (a == nullptr || a->size() != 3) {
      throw_data_error(source, n->source().begin.line, key_error("magnetic_field_uT", "3 numbers"));
    }
    for (std::size_t i = 0; i < 3; ++i) {
      const std::optional<double> v = (*a)[i].value<double>();
      if (!v) throw_data_error(source, n->source().begin.line, key_error("magnetic_field_uT", "3 numbers"));
      info.magnetic_field_uT[i] = *v;
    }
  }
  if (const toml::node* n = t.get("origin")) {
    const toml::table* o = n->as_table();
    if (o == nullptr) throw_data_error(source, n->source().begin.line, key_error("origin", "a table"));
    const bool lat = read_number<double>(*o, "lat_deg", info.origin_lat_deg, source);
    const bool lon = read_number<double>(*o, "lon_deg", info.origin_lon_deg, source);
    if (!read_number<double>(*o, "alt_m", info.origin_alt_m, source)) info.origin_alt_m = 0.0;
    if (!lat || !lon) {
      throw_data_error(source, n->source().begin.line, "[origin] needs lat_deg and lon_deg");
    }
  }
  info.gnss_time_utc_start = read_string(t, "gnss_time_utc_start", source);
  if (!info.gnss_time_utc_start.empty()) {
    info.gnss_utc_start_ns = parse_utc_iso8601(info.gnss_time_utc_start, source);
  }
  if (double latency_s = 0.0; read_number<double>(t, "gnss_latency_s", latency_s, source)) {
    if (!(latency_s >= 0.0 && latency_s <= 10.0)) {
      throw_data_error(source, t.get("gnss_latency_s")->source().begin.line,
                       key_error("gnss_latency_s", "seconds within [0, 10]"));
    }
    info.gnss_latency_ns = std::llround(latency_s * 1e9);
  }
  if (const toml::node* n = t.get("evaluation")) {
    if (const toml::table* e = n->as_table()) info.metric = read_string(*e, "metric", source);
  }
  if (info.metric.empty()) {
    if (info.truth == TruthKind::kOrientation) info.metric = "broad";
    if (info.truth == TruthKind::kNavigation) info.metric = "navigation";
  }
  if (!info.metric.empty() && info.metric != "broad" && info.metric != "navigation") {
    throw_data_error(source, 0, "[evaluation] metric: expected \"broad\" or \"navigation\", not \"" +
                                    info.metric + "\"");
  }
  return info;
}

DatasetInfo read_dataset_info(const std::filesystem::path& folder) {
  const std::filesystem::path file = folder / "dataset.toml";
  std::ifstream in(file);
  if (!in) {
    if (!std::filesystem::is_directory(folder)) throw_data_error(folder, 0, "no such data-set folder");
    return DatasetInfo{};
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_dataset_info(text.str(), file);
}

SiteInfo site_info_of(const DatasetInfo& info) {
  SiteInfo site;
  site.declination_rad = navmath::deg_to_rad(info.magnetic_declination_deg);
  const Vec3& f = info.magnetic_field_uT;
  // ENU -> NED: (e, n, u) -> (n, e, -u).
  site.field_ned_uT = info.world_frame == WorldFrame::kNed ? f : Vec3{f[1], f[0], -f[2]};
  site.origin_lat_deg = info.origin_lat_deg;
  site.origin_lon_deg = info.origin_lon_deg;
  site.origin_alt_m = info.origin_alt_m;
  site.body_frame = info.body_frame;
  site.vehicle = info.vehicle;
  site.gnss_error_tau_s = info.gnss_error_tau_s;
  site.gnss_error_sigma_m = info.gnss_error_sigma_m;
  copy_name(site.imu_model, info.imu_model);  // cut to the record's field, terminated
  return site;
}

}  // namespace insd::asl
