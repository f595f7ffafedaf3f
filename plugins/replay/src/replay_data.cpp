#include "insd/replay/replay_data.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>

#include "insd/asl/asl_streams.hpp"
#include "insd/asl/gnss_fixes.hpp"
#include "insd/asl/nmea_log.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/nmea/line_framer.hpp"

namespace insd::replay {

namespace {


std::int64_t seconds_to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

Vec3 rotate(const Eigen::Matrix3d& r, const Vec3& v) { return navmath::to_array(r * navmath::to_eigen(v)); }

template <typename T>
void crop(std::vector<T>& v, std::int64_t from, std::int64_t to) {
  std::erase_if(v, [&](const T& s) { return s.t_ns < from || s.t_ns > to; });
}

// <folder>/baro0/data.csv: pressure [Pa], temperature [degC] (optional column).
std::vector<BaroSample> read_baro(const std::filesystem::path& folder, std::uint16_t source_id,
                                  asl::ReadStats& stats, asl::ReadLimit limit) {
  static constexpr std::array<asl::ColumnRequest, 2> kColumns{{{"pressure"}, {"temperature", false}}};
  const asl::CsvTable t = asl::read_csv(folder / "baro0" / "data.csv", kColumns, limit);
  std::vector<BaroSample> out(t.rows());
  for (std::size_t i = 0; i < t.rows(); ++i) {
    out[i].t_ns = t.t_ns(i);
    out[i].pressure_pa = t.at(i, 0);
    out[i].temperature_degc = t.at(i, 1);
    out[i].counter = static_cast<std::uint32_t>(i);
    out[i].source_id = source_id;
  }
  stats = t.stats();
  return out;
}

std::vector<Truth> convert_truth(const asl::TruthTable& table, const asl::DatasetInfo& info,
                                 const ReplayOptions& o, std::uint16_t source_id) {
  const bool enu = info.world_frame == asl::WorldFrame::kEnu;
  const bool navigation = info.truth == asl::TruthKind::kNavigation;
  const Eigen::Matrix3d ned_from_enu = navmath::enu_from_ned();  // its own inverse
  const Eigen::Quaterniond remap_inv(o.axis_remap.transpose());
  std::vector<Truth> out;
  out.reserve(table.rows.size());
  for (const asl::TruthRow& r : table.rows) {
    Truth t;
    t.t_ns = r.t_ns;
    t.source_id = source_id;
    const Eigen::Quaterniond q = navmath::to_eigen(r.q);
    if (std::isfinite(q.w()) && std::isfinite(q.x()) && std::isfinite(q.y()) && std::isfinite(q.z()) &&
        q.norm() > 0.5) {
      Eigen::Quaterniond q_nb = enu ? navmath::ned_attitude_from_enu(q.normalized()) : q.normalized();
      if (o.remapped) q_nb = (q_nb * remap_inv).normalized();
      t.q_nb = navmath::to_array(q_nb);
      t.flags |= kTruthHasAttitude;
    } else {
      t.q_nb = {kNaN, kNaN, kNaN, kNaN};
    }
    if (navigation && table.has_position) {
      t.p_ned_m = enu ? navmath::to_array(ned_from_enu * navmath::to_eigen(r.p_m)) : r.p_m;
      t.flags |= kTruthHasPosition;
    }
    if (table.has_velocity) {
      t.v_ned_m_s = enu ? navmath::to_array(ned_from_enu * navmath::to_eigen(r.v_m_s)) : r.v_m_s;
      t.flags |= kTruthHasVelocity;
    }
    if (r.moving) t.flags |= kTruthMoving;
    out.push_back(t);
  }
  return out;
}

}  // namespace

ReplayData ReplayData::load(const ReplayOptions& o, const asl::DatasetInfo& info, std::uint16_t source_id) {
  ReplayData d;
  asl::ReadStats st;
  // With stop_s, nothing after it is even read (a short replay of a long recording stays fast).
  const bool stops = std::isfinite(o.stop_s);
  d.imu_ = asl::read_imu(o.path, &st, stops ? asl::ReadLimit{seconds_to_ns(o.stop_s), true} : asl::ReadLimit{});
  d.malformed_ += st.skipped_time;
  if (d.imu_.empty()) asl::throw_data_error(o.path / "imu0" / "data.csv", 0, "no IMU sample");
  const std::int64_t t0 = d.imu_.front().t_ns;
  const std::int64_t from = t0 + seconds_to_ns(o.start_s);
  const std::int64_t to = stops ? t0 + seconds_to_ns(o.stop_s) : std::numeric_limits<std::int64_t>::max();
  const asl::ReadLimit until{to, false};

  for (ImuSample& s : d.imu_) {
    s.source_id = source_id;
    if (o.remapped) {
      s.gyro_rad_s = rotate(o.axis_remap, s.gyro_rad_s);
      s.accel_m_s2 = rotate(o.axis_remap, s.accel_m_s2);
    }
  }
  if (o.mag && std::filesystem::exists(o.path / "mag0" / "data.csv")) {
    d.mag_ = asl::read_mag(o.path, &st, until);
    d.malformed_ += st.skipped_time;
    for (MagSample& s : d.mag_) {
      s.source_id = source_id;
      if (o.remapped) s.mag_uT = rotate(o.axis_remap, s.mag_uT);
    }
  }
  if (o.baro && std::filesystem::exists(o.path / "baro0" / "data.csv")) {
    d.baro_ = read_baro(o.path, source_id, st, until);
    d.malformed_ += st.skipped_time;
  }
  if (o.gnss && std::filesystem::exists(asl::nmea_log_file(o.path))) {
    asl::GnssFixReadStats gst;
    d.gnss_ = asl::read_gnss_fixes(o.path, source_id, &gst);
    d.malformed_ += gst.malformed;
    // The receiver's latency as the data set declares it (-1: it does not say).
    for (GnssFix& f : d.gnss_) f.latency_ns = info.gnss_latency_ns;
    d.nmea_framing_ = gst.framing;
    std::erase_if(d.gnss_, [&](const GnssFix& f) {
      return std::any_of(o.gnss_outages_s.begin(), o.gnss_outages_s.end(), [&](const auto& w) {
        return f.t_ns >= t0 + seconds_to_ns(w.first) && f.t_ns <= t0 + seconds_to_ns(w.second);
      });
    });
  }
  if (o.truth && info.truth != asl::TruthKind::kNone && std::filesystem::exists(asl::truth_file(o.path))) {
    d.truth_ = convert_truth(asl::read_truth(o.path, &st, until), info, o, source_id);
    d.malformed_ += st.skipped_time;
  }
  crop(d.imu_, from, to);
  crop(d.mag_, from, to);
  crop(d.gnss_, from, to);
  crop(d.baro_, from, to);
  crop(d.truth_, from, to);
  std::int64_t first = std::numeric_limits<std::int64_t>::max(), last = std::numeric_limits<std::int64_t>::min();
  auto span = [&](const auto& v) {
    if (v.empty()) return;
    first = std::min(first, v.front().t_ns);
    last = std::max(last, v.back().t_ns);
  };
  span(d.imu_);
  span(d.mag_);
  span(d.gnss_);
  span(d.baro_);
  span(d.truth_);
  d.first_t_ns_ = d.size() == 0 ? 0 : first;
  d.last_t_ns_ = d.size() == 0 ? 0 : last;
  return d;
}

std::optional<SensorRecord> ReplayData::next() {
  constexpr std::int64_t kEnd = std::numeric_limits<std::int64_t>::max();
  const std::int64_t t_imu = i_imu_ < imu_.size() ? imu_[i_imu_].t_ns : kEnd;
  const std::int64_t t_mag = i_mag_ < mag_.size() ? mag_[i_mag_].t_ns : kEnd;
  const std::int64_t t_gnss = i_gnss_ < gnss_.size() ? gnss_[i_gnss_].t_ns : kEnd;
  const std::int64_t t_baro = i_baro_ < baro_.size() ? baro_[i_baro_].t_ns : kEnd;
  const std::int64_t t_truth = i_truth_ < truth_.size() ? truth_[i_truth_].t_ns : kEnd;
  const std::int64_t t = std::min({t_imu, t_mag, t_gnss, t_baro, t_truth});
  if (t == kEnd) {
    // Exhausted, unless a stream holds a sample at exactly the int64 maximum: none does in practice.
    if (i_imu_ >= imu_.size() && i_mag_ >= mag_.size() && i_gnss_ >= gnss_.size() && i_baro_ >= baro_.size() &&
        i_truth_ >= truth_.size())
      return std::nullopt;
  }
  if (t_imu == t) return SensorRecord::of(imu_[i_imu_++]);
  if (t_mag == t) return SensorRecord::of(mag_[i_mag_++]);
  if (t_gnss == t) return SensorRecord::of(gnss_[i_gnss_++]);
  if (t_baro == t) return SensorRecord::of(baro_[i_baro_++]);
  return SensorRecord::of(truth_[i_truth_++]);
}

}  // namespace insd::replay
