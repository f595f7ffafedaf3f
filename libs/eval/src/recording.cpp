#include "insd/eval/recording.hpp"

#include <cmath>

#include "insd/asl/asl_streams.hpp"
#include "insd/asl/csv_table.hpp"
#include "insd/asl/gnss_fixes.hpp"
#include "insd/asl/nmea_log.hpp"
#include "insd/asl/nav_csv.hpp"

namespace insd::eval {

Recording read_recording(const std::filesystem::path& folder) {
  // The scored columns: p, q, v, lat/lon/alt, attitude and position variances, validity, height
  // above take-off. By name: a recording from before a column existed reads it as empty (NaN).
  static constexpr std::size_t kWanted[] = {asl::kNavP,         asl::kNavP + 1,     asl::kNavP + 2,
                                            asl::kNavQ,         asl::kNavQ + 1,     asl::kNavQ + 2,
                                            asl::kNavQ + 3,     asl::kNavV,         asl::kNavV + 1,
                                            asl::kNavV + 2,     asl::kNavLla,       asl::kNavLla + 1,
                                            asl::kNavLla + 2,   asl::kNavVarAtt,    asl::kNavVarAtt + 1,
                                            asl::kNavVarAtt + 2, asl::kNavVarP,     asl::kNavVarP + 1,
                                            asl::kNavVarP + 2,   asl::kNavValidity,
                                            asl::kNavHeightAboveTakeoff, asl::kNavOdom,
                                            asl::kNavOdom + 1,   asl::kNavOdom + 2};
  std::vector<asl::ColumnRequest> req;
  for (const std::size_t i : kWanted) {
    // Only the quaternion is required: an attitude-only estimator leaves the rest empty.
    const bool required = i >= asl::kNavQ && i < asl::kNavQ + 4;
    req.push_back({asl::kNavColumns[i].name, required});
  }
  const asl::CsvTable t = asl::read_csv(folder / "nav0" / "data.csv", req);
  std::vector<EstimateSample> samples;
  samples.reserve(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    EstimateSample s;
    s.t_ns = t.t_ns(r);
    s.p_ned_m = {t.at(r, 0), t.at(r, 1), t.at(r, 2)};
    s.q_nb = {t.at(r, 3), t.at(r, 4), t.at(r, 5), t.at(r, 6)};
    s.v_ned_m_s = {t.at(r, 7), t.at(r, 8), t.at(r, 9)};
    s.lla = {t.at(r, 10), t.at(r, 11), t.at(r, 12)};
    s.att_var_rad2 = {t.at(r, 13), t.at(r, 14), t.at(r, 15)};
    s.pos_var_m2 = {t.at(r, 16), t.at(r, 17), t.at(r, 18)};
    // The estimator's own validity bits, where the recording has them: what it declares invalid
    // (an attitude before levelling, a position before the first fix) is not scored.
    s.height_above_takeoff_m = t.at(r, 20);
    s.odom_ned_m = {t.at(r, 21), t.at(r, 22), t.at(r, 23)};
    const double validity = t.at(r, 19);
    if (std::isfinite(validity)) {
      const auto bits = static_cast<std::uint32_t>(validity);
      if ((bits & kNavAttitudeValid) == 0) continue;
      if ((bits & kNavPositionValid) == 0) s.p_ned_m = s.lla = s.pos_var_m2 = kNaN3;
    }
    if (!std::isfinite(s.q_nb[0])) continue;  // no attitude yet: nothing to score
    samples.push_back(s);
  }
  Recording rec;
  rec.nav_stats = t.stats();
  rec.track = EstimateTrack(std::move(samples));
  rec.info = asl::read_dataset_info(folder);
  if (std::filesystem::exists(folder / "imu0" / "data.csv")) rec.imu = asl::read_imu(folder);
  if (std::filesystem::exists(asl::nmea_log_file(folder))) rec.gnss = asl::read_gnss_fixes(folder);
  return rec;
}

namespace {
bool same_sample(const ImuSample& a, const ImuSample& b) {
  auto close = [](double x, double y) { return std::abs(x - y) <= 1e-6 * (1.0 + std::abs(y)); };
  for (int i = 0; i < 3; ++i) {
    if (!close(a.gyro_rad_s[i], b.gyro_rad_s[i]) || !close(a.accel_m_s2[i], b.accel_m_s2[i])) return false;
  }
  return true;
}
}  // namespace

std::optional<std::int64_t> imu_time_offset(const std::vector<ImuSample>& recorded,
                                            const std::vector<ImuSample>& dataset) {
  if (recorded.size() < 2) return std::nullopt;
  // Two consecutive samples must match, with the same spacing, so a repeated value is not taken.
  for (std::size_t k = 0; k + 1 < dataset.size(); ++k) {
    if (same_sample(recorded[0], dataset[k]) && same_sample(recorded[1], dataset[k + 1])) {
      return recorded[0].t_ns - dataset[k].t_ns;
    }
  }
  return std::nullopt;
}

}  // namespace insd::eval
