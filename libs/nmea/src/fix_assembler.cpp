#include "insd/nmea/fix_assembler.hpp"

#include <cmath>
#include <limits>

namespace insd::nmea {
namespace {

constexpr std::int64_t kHalfDayNs = kNsPerDay / 2;

bool has_position(double lat, double lon) { return !std::isnan(lat) && !std::isnan(lon); }

// later - earlier, saturated instead of overflowing: receive times can come from a file (a
// replayed nmea.log), so any two int64 values may meet here (found by tests/fuzz fuzz_nmea_log).
std::int64_t elapsed_ns(std::int64_t later, std::int64_t earlier) {
  std::int64_t d = 0;
  if (__builtin_sub_overflow(later, earlier, &d)) {
    return later > earlier ? std::numeric_limits<std::int64_t>::max()
                           : std::numeric_limits<std::int64_t>::min();
  }
  return d;
}

}  // namespace

FixAssembler::FixAssembler() : FixAssembler(Options{}) {}
FixAssembler::FixAssembler(Options o) : options_(o) {}

std::optional<insd::GnssFix> FixAssembler::feed(std::string_view sentence, std::int64_t t_ns) {
  Message m;
  const ParseOptions po{options_.require_checksum, false, options_.max_len};
  if (Reject r = parse_message(sentence, po, m); r != Reject::kNone) {
    counters_.count(r);
    return std::nullopt;
  }
  if (m.type == MessageType::kProprietary || m.type == MessageType::kQuery) {
    last_ = m;
    counters_.count(Reject::kUnsupported);
    return std::nullopt;
  }

  std::optional<insd::GnssFix> out;
  if (epoch_.open && elapsed_ns(t_ns, epoch_.t_last_ns) > options_.epoch_timeout_ns) out = close();

  const std::optional<TimeOfDay> time = m.time();
  if (time) {
    const std::int64_t tod = time->ns_of_day();
    if (epoch_.open && epoch_.tod_ns && *epoch_.tod_ns != tod) out = close();
    if (!epoch_.open) {
      if (last_closed_tod_ns_ == tod) {
        ++counters_.late;
        return out;
      }
      open_epoch(t_ns);
    }
    epoch_.tod_ns = tod;
  } else if (!epoch_.open) {
    if (m.type == MessageType::kGsv) {
      last_ = m;
      counters_.count(Reject::kNone);
      return out;
    }
    open_epoch(t_ns);
  }
  last_ = m;
  counters_.count(Reject::kNone);
  apply(m);
  epoch_.t_last_ns = t_ns;
  return out;
}

std::optional<insd::GnssFix> FixAssembler::poll(std::int64_t now_ns, bool force) {
  if (!epoch_.open) return std::nullopt;
  if (!force && elapsed_ns(now_ns, epoch_.t_last_ns) <= options_.epoch_timeout_ns) return std::nullopt;
  return close();
}

void FixAssembler::open_epoch(std::int64_t t_ns) {
  epoch_ = Epoch{};
  epoch_.open = true;
  epoch_.t_first_ns = t_ns;
  epoch_.t_last_ns = t_ns;
}

void FixAssembler::apply(const Message& m) {
  Epoch& e = epoch_;
  switch (m.type) {
    case MessageType::kGga: e.gga = std::get<Gga>(m.data); break;
    case MessageType::kRmc: e.rmc = std::get<Rmc>(m.data); break;
    case MessageType::kVtg: e.vtg = std::get<Vtg>(m.data); break;
    case MessageType::kGll: e.gll = std::get<Gll>(m.data); break;
    case MessageType::kZda: e.zda = std::get<Zda>(m.data); break;
    case MessageType::kGns: e.gns = std::get<Gns>(m.data); break;
    case MessageType::kPubxPosition: e.pubx = std::get<PubxPosition>(m.data); break;
    case MessageType::kGsa: {
      const Gsa& g = std::get<Gsa>(m.data);
      if (!e.has_gsa) {
        e.pdop = g.pdop;
        e.hdop = g.hdop;
        e.vdop = g.vdop;
      }
      e.has_gsa = true;
      if (g.fix_mode > e.gsa_fix_mode) e.gsa_fix_mode = g.fix_mode;
      e.gsa_used += g.satellites_used();
      break;
    }
    case MessageType::kGsv:
    case MessageType::kProprietary:
    case MessageType::kQuery:
      break;
  }
}

std::optional<insd::GnssFix> FixAssembler::close() {
  Epoch e = epoch_;
  epoch_.open = false;
  last_closed_tod_ns_ = e.tod_ns;
  if (!e.gga && !e.rmc && !e.gll && !e.gns && !e.pubx) return std::nullopt;
  return compose(e);
}

std::int64_t FixAssembler::utc_of(const Epoch& e, bool& has_date) {
  has_date = false;
  if (!e.tod_ns) return 0;
  const std::int64_t tod = *e.tod_ns;
  std::optional<Date> date;
  if (e.rmc && e.rmc->date && e.rmc->time) date = e.rmc->date;
  if (!date && e.zda && e.zda->time) date = e.zda->date();
  if (date) {
    const std::int64_t day_ns = days_from_civil(full_year(date->year), date->month, date->day) * kNsPerDay;
    day_start_utc_ns_ = correct_week_rollover(day_ns + tod, options_.rollover_pivot_utc_ns) - tod;
  } else if (day_start_utc_ns_) {
    // A time without a date: same day as the last epoch unless the clock wrapped past midnight
    // (or, for a late sentence, back before it).
    if (tod + kHalfDayNs < last_tod_ns_) {
      *day_start_utc_ns_ += kNsPerDay;
    } else if (tod > last_tod_ns_ + kHalfDayNs) {
      *day_start_utc_ns_ -= kNsPerDay;
    }
  }
  last_tod_ns_ = tod;
  if (!day_start_utc_ns_) return tod;
  has_date = true;
  return *day_start_utc_ns_ + tod;
}

insd::GnssFix FixAssembler::compose(const Epoch& e) {
  insd::GnssFix f;
  f.t_ns = e.t_first_ns;
  f.source_id = options_.source_id;
  bool has_date = false;
  f.utc_ns = utc_of(e, has_date);
  if (has_date) f.flags |= kGnssHasUtcDate;

  const bool rmc_ok = e.rmc && e.rmc->valid() && has_position(e.rmc->lat_deg, e.rmc->lon_deg);
  const bool gll_ok = e.gll && e.gll->valid() && has_position(e.gll->lat_deg, e.gll->lon_deg);
  const bool pubx_ok = e.pubx && e.pubx->valid();  // valid() includes a position
  double lat = kAbsent, lon = kAbsent, alt = kAbsent, sep = kAbsent;
  FixType type = FixType::kNone;
  bool differential = false;
  if (e.gga) {
    const Gga& g = *e.gga;
    f.gga_quality = static_cast<std::uint8_t>(g.quality);
    if (g.quality > 0 && has_position(g.lat_deg, g.lon_deg)) {
      type = std::isnan(g.alt_msl_m) ? FixType::k2D : FixType::k3D;
      lat = g.lat_deg, lon = g.lon_deg, alt = g.alt_msl_m, sep = g.geoid_sep_m;
    }
    differential = g.quality == 2 || g.quality == 4 || g.quality == 5;
  } else if (e.gns) {
    const Gns& g = *e.gns;
    if (g.valid() && has_position(g.lat_deg, g.lon_deg)) {
      type = std::isnan(g.alt_msl_m) ? FixType::k2D : FixType::k3D;
      lat = g.lat_deg, lon = g.lon_deg, alt = g.alt_msl_m, sep = g.geoid_sep_m;
      differential = g.differential();
    }
  } else if (pubx_ok) {
    // u-blox's own: the altitude is already above the ellipsoid.
    const PubxPosition& p = *e.pubx;
    type = p.three_d() && !std::isnan(p.alt_hae_m) ? FixType::k3D : FixType::k2D;
    lat = p.lat_deg, lon = p.lon_deg;
    differential = p.differential();
  } else if (rmc_ok || gll_ok) {
    type = e.gsa_fix_mode == 3 ? FixType::k3D : FixType::k2D;
    if (e.has_gsa && e.gsa_fix_mode == 1) type = FixType::kNone;
    lat = rmc_ok ? e.rmc->lat_deg : e.gll->lat_deg;
    lon = rmc_ok ? e.rmc->lon_deg : e.gll->lon_deg;
  }
  if (e.rmc && (e.rmc->mode == 'D' || e.rmc->mode == 'R' || e.rmc->mode == 'F' || e.rmc->mode == 'P')) {
    differential = true;
  }

  f.fix_type = type;
  if (type != FixType::kNone) {
    f.lat_deg = lat;
    f.lon_deg = lon;
    f.alt_msl_m = alt;
    f.alt_hae_m = alt + sep;  // NaN if either is unknown
    if (pubx_ok && std::isnan(f.alt_hae_m) && type == FixType::k3D) f.alt_hae_m = e.pubx->alt_hae_m;
    if (differential) f.flags |= kGnssDifferential;
    if (e.rmc && e.rmc->valid()) {
      f.speed_m_s = e.rmc->speed_kn * kKnotToMetrePerSecond;
      f.course_deg = e.rmc->course_deg;
    }
    if (e.vtg && e.vtg->valid()) {
      if (std::isnan(f.speed_m_s)) f.speed_m_s = e.vtg->speed_m_s();
      if (std::isnan(f.course_deg)) f.course_deg = e.vtg->course_true_deg;
    }
    if (pubx_ok) {
      if (std::isnan(f.speed_m_s)) f.speed_m_s = e.pubx->speed_kmh / 3.6;
      if (std::isnan(f.course_deg)) f.course_deg = e.pubx->course_deg;
      if (!std::isnan(e.pubx->vel_down_m_s)) {
        f.vel_down_m_s = e.pubx->vel_down_m_s;
        f.flags |= kGnssHasVerticalVelocity;
      }
    }
    if (!std::isnan(f.speed_m_s) && !std::isnan(f.course_deg)) f.flags |= kGnssHasVelocity;
  }

  double hdop = e.gga ? e.gga->hdop : (e.gns ? e.gns->hdop : kAbsent);
  if (std::isnan(hdop)) hdop = e.hdop;
  double vdop = e.vdop;
  if (e.pubx) {
    if (std::isnan(hdop)) hdop = e.pubx->hdop;
    if (std::isnan(vdop)) vdop = e.pubx->vdop;
  }
  f.hdop = static_cast<float>(hdop);
  f.pdop = static_cast<float>(e.pdop);
  f.vdop = static_cast<float>(vdop);
  int sats = e.gga ? e.gga->satellites : (e.gns ? e.gns->satellites : -1);
  if (sats < 0 && e.pubx) sats = e.pubx->satellites;
  if (sats < 0) sats = e.gsa_used;
  f.satellites = static_cast<std::uint8_t>(sats > 255 ? 255 : sats);
  return f;
}

}  // namespace insd::nmea
