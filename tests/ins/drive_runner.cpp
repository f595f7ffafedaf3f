#include "drive_runner.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <random>

#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/navmath/wgs84.hpp"
#include "insd/asl/csv_table.hpp"
#include "insd/nmea/fix_assembler.hpp"

namespace insd::ins::testing {

namespace wgs84 = navmath::wgs84;

std::filesystem::path data_dir() {
  const char* d = std::getenv("INSD_DATA_DIR");
  return d != nullptr ? std::filesystem::path(d) : std::filesystem::path("/work/shared/data");
}

DriveData load_drive(const std::filesystem::path& folder) {
  DriveData d;
  d.info = asl::read_dataset_info(folder);
  d.imu = asl::read_imu(folder);
  if (std::filesystem::exists(folder / "mag0" / "data.csv")) d.mag = asl::read_mag(folder);
  d.nmea = asl::read_nmea_log(folder);
  if (std::filesystem::exists(folder / "baro0" / "data.csv")) {
    static constexpr std::array<asl::ColumnRequest, 2> kColumns{{{"pressure"}, {"temperature", false}}};
    const asl::CsvTable t = asl::read_csv(folder / "baro0" / "data.csv", kColumns);
    d.baro.resize(t.rows());
    for (std::size_t i = 0; i < t.rows(); ++i) {
      d.baro[i].t_ns = t.t_ns(i);
      d.baro[i].pressure_pa = t.at(i, 0);
      d.baro[i].temperature_degc = t.at(i, 1);
    }
  }
  d.truth = eval::truth_in_ned(asl::read_truth(folder), d.info);
  return d;
}

namespace {

bool in_outage(std::int64_t t_ns, std::int64_t t0_ns, const std::vector<Outage>& outages) {
  const double t = static_cast<double>(t_ns - t0_ns) * 1e-9;
  for (const Outage& o : outages) {
    if (t >= o.start_s && t < o.end_s) return true;
  }
  return false;
}

}  // namespace

LearntBiases final_biases(const DriveRun& run) {
  LearntBiases b;
  if (run.nav.empty()) return b;
  b.gyro_rad_s = navmath::to_eigen(run.nav.back().gyro_bias_rad_s);
  b.accel_m_s2 = navmath::to_eigen(run.nav.back().accel_bias_m_s2);
  return b;
}

DriveRun run_drive(Estimator& est, const DriveData& data, const std::vector<Outage>& outages) {
  return run_drive_with_vertical_velocity(est, data, outages, 0.0);
}

DriveRun run_drive_with_vertical_velocity(Estimator& est, const DriveData& data,
                                          const std::vector<Outage>& outages, double sigma_m_s) {
  std::mt19937 rng(20261217);
  std::normal_distribution<double> noise(0.0, sigma_m_s > 0.0 ? sigma_m_s : 1.0);
  // The nav drives' nmea.log stamps each burst 50 ms after its epoch.
  constexpr std::int64_t kEpochToReceive_ns = 50'000'000;
  auto deliver = [&](GnssFix f) {
    if (sigma_m_s > 0.0 && f.fix_type != FixType::kNone) {
      const std::int64_t epoch = f.t_ns - kEpochToReceive_ns;
      auto it = std::lower_bound(data.truth.begin(), data.truth.end(), epoch,
                                 [](const eval::TruthSample& t, std::int64_t v) { return t.t_ns < v; });
      if (it != data.truth.end() && std::isfinite(it->v_ned_m_s[2])) {
        f.vel_down_m_s = it->v_ned_m_s[2] + noise(rng);
        f.flags |= kGnssHasVerticalVelocity;
      }
    }
    est.on_gnss(f);
  };
  DriveRun run;
  run.track.reserve(data.imu.size());
  run.nav.reserve(data.imu.size());
  nmea::FixAssembler fixes;
  const std::int64_t t0 = data.imu.empty() ? 0 : data.imu.front().t_ns;
  std::size_t im = 0, ig = 0, ib = 0;
  for (const ImuSample& s : data.imu) {
    // Everything received up to this IMU sample's time goes first.
    while (im < data.mag.size() && data.mag[im].t_ns <= s.t_ns) est.on_mag(data.mag[im++]);
    while (ib < data.baro.size() && data.baro[ib].t_ns <= s.t_ns) est.on_baro(data.baro[ib++]);
    while (ig < data.nmea.size() && data.nmea[ig].t_ns <= s.t_ns) {
      const std::int64_t t = data.nmea[ig].t_ns;
      const bool drop = in_outage(t, t0, outages);
      // A burst's sentences share their reception time: the epoch is complete after the last.
      for (; ig < data.nmea.size() && data.nmea[ig].t_ns == t; ++ig) {
        if (drop) continue;
        if (auto f = fixes.feed(data.nmea[ig].sentence, t)) deliver(*f);
      }
      if (!drop) {
        if (auto f = fixes.poll(t, true)) deliver(*f);
      }
    }
    est.on_imu(s);
    NavState nav;
    est.output(nav);
    if ((nav.validity & kNavPositionValid) == 0) continue;
    eval::EstimateSample e;
    e.t_ns = nav.t_ns;
    e.q_nb = nav.q_nb;
    e.p_ned_m = nav.p_ned_m;
    e.v_ned_m_s = nav.v_ned_m_s;
    e.lla = {nav.lat_deg, nav.lon_deg, nav.alt_m};
    e.att_var_rad2 = nav.att_var_rad2;
    e.pos_var_m2 = nav.pos_var_m2;
    run.track.push_back(e);
    run.nav.push_back(nav);
  }
  return run;
}

eval::Evaluation score(const DriveData& data, const DriveRun& run) {
  eval::EvalOptions opt;
  opt.estimate_body_frame = BodyFrame::kFrd;
  opt.estimate_body_frame_known = true;
  return eval::evaluate(data.truth, data.info, eval::EstimateTrack(run.track), opt);
}

namespace {

// Horizontal error of a run's sample against the truth at the same time (truth at IMU rate).
double horizontal_error_at(const DriveData& data, const NavState& nav) {
  auto it = std::lower_bound(data.truth.begin(), data.truth.end(), nav.t_ns,
                             [](const eval::TruthSample& a, std::int64_t t) { return a.t_ns < t; });
  if (it == data.truth.end()) return kNaN;
  const wgs84::Geodetic origin{navmath::deg_to_rad(data.info.origin_lat_deg),
                               navmath::deg_to_rad(data.info.origin_lon_deg),
                               data.info.origin_alt_m};
  const Eigen::Vector3d p = wgs84::ned_from_geodetic(
      origin, {navmath::deg_to_rad(nav.lat_deg), navmath::deg_to_rad(nav.lon_deg), nav.alt_m});
  return std::hypot(p.x() - it->p_ned_m[0], p.y() - it->p_ned_m[1]);
}

}  // namespace

std::vector<OutageError> outage_errors(const DriveData& data, const DriveRun& run,
                                       const std::vector<Outage>& outages) {
  std::vector<OutageError> out;
  const std::int64_t t0 = data.imu.empty() ? 0 : data.imu.front().t_ns;
  for (const Outage& o : outages) {
    const std::int64_t t_end = t0 + static_cast<std::int64_t>(o.end_s * 1e9);
    // The last estimate before the first fix after the outage could be processed.
    const NavState* last = nullptr;
    for (const NavState& n : run.nav) {
      if (n.t_ns > t_end) break;
      last = &n;
    }
    out.push_back({last != nullptr ? horizontal_error_at(data, *last) : kNaN});
  }
  return out;
}

double heading_rmse_moving_deg(const DriveData& data, const DriveRun& run, double min_speed) {
  double sum = 0.0;
  std::size_t n = 0, j = 0;
  for (const NavState& nav : run.nav) {
    while (j < data.truth.size() && data.truth[j].t_ns < nav.t_ns) ++j;
    if (j >= data.truth.size()) break;
    const eval::TruthSample& t = data.truth[j];
    if (std::hypot(t.v_ned_m_s[0], t.v_ned_m_s[1]) < min_speed) continue;
    const double yt = navmath::euler_from_quat(t.q_nb).z();
    const double ye = nav.euler_rad[2];
    const double e = navmath::rad_to_deg(navmath::wrap_pi(ye - yt));
    sum += e * e;
    ++n;
  }
  return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : kNaN;
}

}  // namespace insd::ins::testing
