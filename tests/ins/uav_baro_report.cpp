// Prints, for each data set folder given, the INS's vertical and its height above take-off
// against the truth, with and without the data set's barometer:
//   build/release/bin/uav_baro_report build/release/uav-data/nav/uav_survey [...]
// The estimator is configured as the ekf plugin configures it (defaults, the data set's vehicle).
// The height above take-off's truth is the truth's height above its first sample (the take-off
// point). Not a test: figures for the README (insd-eval does not score the height above take-off
// yet).
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "drive_runner.hpp"
#include "insd/asl/dataset_info.hpp"
#include "insd/ins/ins_estimator.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/wgs84.hpp"
#include "insd/nmea/fix_assembler.hpp"

using namespace insd::ins;
using namespace insd::ins::testing;

namespace {

struct HatScore {
  double rmse_m = 0.0, max_m = 0.0;
  std::size_t n = 0;
};

HatScore score_hat(const DriveData& data, const DriveRun& run) {
  HatScore s;
  if (data.truth.empty()) return s;
  const double down0 = data.truth.front().p_ned_m[2];
  std::size_t j = 0;
  double sum2 = 0.0;
  for (const insd::NavState& n : run.nav) {
    if (!std::isfinite(n.height_above_takeoff_m)) continue;
    while (j < data.truth.size() && data.truth[j].t_ns < n.t_ns) ++j;
    if (j >= data.truth.size()) break;
    const double e = n.height_above_takeoff_m - (down0 - data.truth[j].p_ned_m[2]);
    sum2 += e * e;
    s.max_m = std::max(s.max_m, std::abs(e));
    ++s.n;
  }
  s.rmse_m = s.n > 0 ? std::sqrt(sum2 / static_cast<double>(s.n)) : insd::kNaN;
  return s;
}

// The receiver's own fixes against the truth at their epochs (the simulator stamps a fix with
// its epoch): what the INS has to beat.
void report_raw_gnss(const DriveData& data) {
  namespace wgs84 = insd::navmath::wgs84;
  const wgs84::Geodetic origin{insd::navmath::deg_to_rad(data.info.origin_lat_deg),
                               insd::navmath::deg_to_rad(data.info.origin_lon_deg), data.info.origin_alt_m};
  insd::nmea::FixAssembler fixes;
  double sum_h = 0.0, sum_v = 0.0;
  std::size_t n = 0, j = 0;
  auto score_fix = [&](const insd::GnssFix& f) {
    if (f.fix_type != insd::FixType::k3D) return;
    while (j < data.truth.size() && data.truth[j].t_ns < f.t_ns) ++j;
    if (j >= data.truth.size()) return;
    const double alt = std::isfinite(f.alt_hae_m) ? f.alt_hae_m : f.alt_msl_m;
    const Eigen::Vector3d p = wgs84::ned_from_geodetic(
        origin, {insd::navmath::deg_to_rad(f.lat_deg), insd::navmath::deg_to_rad(f.lon_deg), alt});
    const auto& t = data.truth[j].p_ned_m;
    sum_h += (p.x() - t[0]) * (p.x() - t[0]) + (p.y() - t[1]) * (p.y() - t[1]);
    sum_v += (p.z() - t[2]) * (p.z() - t[2]);
    ++n;
  };
  for (std::size_t i = 0; i < data.nmea.size();) {
    const std::int64_t t = data.nmea[i].t_ns;
    for (; i < data.nmea.size() && data.nmea[i].t_ns == t; ++i) {
      if (auto f = fixes.feed(data.nmea[i].sentence, t)) score_fix(*f);
    }
    if (auto f = fixes.poll(t, true)) score_fix(*f);
  }
  const double dn = static_cast<double>(n);
  std::printf("  %-8s horiz %.3f m  vert %.3f m  (%zu fixes)\n", "raw GNSS", std::sqrt(sum_h / dn),
              std::sqrt(sum_v / dn), n);
}

// SERIES=STEP_S: every STEP_S seconds, the vertical error (estimate - truth, m, down) and the
// height above take-off's (estimate - truth, m, up), to see where an error builds up.
void print_series(const DriveData& data, const DriveRun& run) {
  const char* step_env = std::getenv("SERIES");
  if (step_env == nullptr || data.truth.empty() || run.nav.empty()) return;
  const double step_s = std::atof(step_env);
  if (!(step_s > 0.0)) return;
  namespace wgs84 = insd::navmath::wgs84;
  const wgs84::Geodetic origin{insd::navmath::deg_to_rad(data.info.origin_lat_deg),
                               insd::navmath::deg_to_rad(data.info.origin_lon_deg), data.info.origin_alt_m};
  const double down0 = data.truth.front().p_ned_m[2];
  const std::int64_t t0 = data.truth.front().t_ns;
  std::size_t j = 0;
  double next_s = 0.0;
  std::printf("    t_s   up_m  vert_err_m  hat_err_m  vdown_err_m_s\n");
  for (const insd::NavState& n : run.nav) {
    const double t_s = static_cast<double>(n.t_ns - t0) * 1e-9;
    if (t_s < next_s) continue;
    next_s += step_s;
    while (j < data.truth.size() && data.truth[j].t_ns < n.t_ns) ++j;
    if (j >= data.truth.size()) break;
    const auto& tp = data.truth[j].p_ned_m;
    const Eigen::Vector3d p = wgs84::ned_from_geodetic(
        origin, {insd::navmath::deg_to_rad(n.lat_deg), insd::navmath::deg_to_rad(n.lon_deg), n.alt_m});
    std::printf("  %6.1f %6.2f  %9.3f  %9.3f  %9.3f\n", t_s, down0 - tp[2], p.z() - tp[2],
                n.height_above_takeoff_m - (down0 - tp[2]), n.v_ned_m_s[2] - data.truth[j].v_ned_m_s[2]);
  }
}

void report(const char* label, const DriveData& data) {
  InsEstimator est;
  // INS_OPTIONS: [estimator.ekf.ins] keys as TOML, for trying a parameter set.
  const char* extra = std::getenv("INS_OPTIONS");
  const toml::table options = extra != nullptr ? toml::parse(extra) : toml::table{};
  const insd::PluginConfig cfg{options, "report", "", insd::asl::site_info_of(data.info)};
  if (auto st = est.configure(cfg); !st) {
    std::printf("configure failed: %s\n", st.message().c_str());
    return;
  }
  const DriveRun run = run_drive(est, data, {});
  const insd::eval::Evaluation ev = score(data, run);
  const auto& s = ev.scores;
  const HatScore h = score_hat(data, run);
  print_series(data, run);
  const Eigen::Vector2d wash = est.filter().x.baro_wash_coef;
  std::printf("  %-8s horiz %.3f m  vert %.3f m (max %.2f)  vel %.3f m/s  height above take-off %.3f m "
              "(max %.2f, %zu samples)  wash learnt %.3f %.3f\n",
              label, s.horizontal_rmse_m, s.vertical_rmse_m, s.vertical_max_m, s.velocity_rmse_m_s,
              h.rmse_m, h.max_m, h.n, wash.x(), wash.y());
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    DriveData data = load_drive(argv[i]);
    std::printf("== %s (%zu barometer samples)\n", argv[i], data.baro.size());
    report_raw_gnss(data);
    report("baro", data);
    data.baro.clear();
    report("no-baro", data);
  }
  return 0;
}
