// insd-calibrate: measures a source's magnetometer, gyro or accelerometer calibration from a live
// source or an ASL data set and writes the [source.calibration] table the runtime applies.
//
//   insd-calibrate mag|gyro|accel (--config FILE [--source N] [--duration S] | --dataset DIR)
//                  [--from-s S] [--to-s S] [--output FILE] [--model auto|2d|3d] [--field-uT F]
//                  [--gravity-m-s2 G] [--plot OUT.png]
//
// stdout (or --output) gets only the TOML; progress and the quality report go to stderr.
// Exit: 0 written, 1 refused or failed (the message says why), 2 usage.
#include <charconv>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "insd/asl/asl_streams.hpp"
#include "insd/calibrate/calibration_toml.hpp"
#include "insd/calibrate/live_recorder.hpp"
#include "insd/calibrate/mag_plot.hpp"
#include "insd/calibration/gyro_bias.hpp"
#include "insd/calibration/mag_calibrate.hpp"
#include "insd/calibration/six_position.hpp"
#include "insd/calibration/static_detector.hpp"

namespace {

using namespace insd;
using namespace insd::calibration;

constexpr const char* kUsage =
    "usage: insd-calibrate mag|gyro|accel (--config FILE [--source N] [--duration S] | --dataset DIR)\n"
    "                      [--from-s S] [--to-s S] [--output FILE] [--model auto|2d|3d]\n"
    "                      [--field-uT F] [--gravity-m-s2 G] [--plot OUT.png]\n"
    "  mag    turn the device through every orientation (a ground vehicle: drive full circles)\n"
    "  gyro   keep the device perfectly still for the whole recording\n"
    "  accel  hold it still with each axis up and down in turn (+X, -X, +Y, -Y, +Z, -Z)\n"
    "  --field-uT: local field magnitude the calibrated sphere gets (3-D; its horizontal part\n"
    "  for 2-D); default the fitted mean radius. Live recording reads raw data: the source's\n"
    "  calibration and mounting in FILE are ignored while recording.\n";

struct Args {
  std::string mode, config, dataset, output, plot;
  std::size_t source = 0;
  double duration_s = 60.0, from_s = 0.0, to_s = 0.0, field_uT = 0.0, gravity_m_s2 = 9.80665;
  ModelChoice model = ModelChoice::kAuto;
};

bool to_number(const std::string& s, double& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc{} && r.ptr == s.data() + s.size();
}

std::optional<Args> parse(int argc, char** argv, std::string& error) {
  Args a;
  if (argc < 2) return error = "no mode given", std::nullopt;
  a.mode = argv[1];
  if (a.mode != "mag" && a.mode != "gyro" && a.mode != "accel")
    return error = "unknown mode '" + a.mode + "' (mag, gyro or accel)", std::nullopt;
  for (int i = 2; i < argc; ++i) {
    const std::string key = argv[i];
    if (i + 1 >= argc) return error = key + " needs a value", std::nullopt;
    const std::string val = argv[++i];
    double num = 0.0;
    const bool numeric = to_number(val, num);
    auto need_number = [&](double& dst) {
      if (!numeric) return error = key + ": '" + val + "' is not a number", false;
      dst = num;
      return true;
    };
    if (key == "--config") a.config = val;
    else if (key == "--dataset") a.dataset = val;
    else if (key == "--output") a.output = val;
    else if (key == "--plot") a.plot = val;
    else if (key == "--source") {
      if (!numeric || num < 0 || num != static_cast<double>(static_cast<std::size_t>(num)))
        return error = "--source: expected an index 0, 1, ...", std::nullopt;
      a.source = static_cast<std::size_t>(num);
    } else if (key == "--duration") { if (!need_number(a.duration_s)) return std::nullopt; }
    else if (key == "--from-s") { if (!need_number(a.from_s)) return std::nullopt; }
    else if (key == "--to-s") { if (!need_number(a.to_s)) return std::nullopt; }
    else if (key == "--field-uT") { if (!need_number(a.field_uT)) return std::nullopt; }
    else if (key == "--gravity-m-s2") { if (!need_number(a.gravity_m_s2)) return std::nullopt; }
    else if (key == "--model") {
      if (val == "auto") a.model = ModelChoice::kAuto;
      else if (val == "2d") a.model = ModelChoice::k2d;
      else if (val == "3d") a.model = ModelChoice::k3d;
      else return error = "--model: expected auto, 2d or 3d", std::nullopt;
    } else {
      return error = "unknown option " + key, std::nullopt;
    }
  }
  if (a.config.empty() == a.dataset.empty()) return error = "give exactly one of --config and --dataset", std::nullopt;
  if (!a.plot.empty() && a.mode != "mag") return error = "--plot is for mag only", std::nullopt;
  return a;
}

template <class T>
std::vector<T> window(const std::vector<T>& v, double from_s, double to_s, std::int64_t t0_ns) {
  std::vector<T> out;
  for (const T& s : v) {
    const double t = static_cast<double>(s.t_ns - t0_ns) * 1e-9;
    if (t >= from_s && (to_s <= 0.0 || t <= to_s)) out.push_back(s);
  }
  return out;
}

Points mag_points(const std::vector<MagSample>& mag) {
  Points p;
  p.reserve(mag.size());
  for (const MagSample& m : mag) {
    const Eigen::Vector3d v(m.mag_uT[0], m.mag_uT[1], m.mag_uT[2]);
    if ((m.flags & kMagValid) && !(m.flags & kMagSaturated) && v.allFinite()) p.push_back(v);
  }
  return p;
}

// What the person sees once a second while recording live.
bool progress(const Args& a, const calibrate::Recording& r) {
  if (a.mode == "mag") {
    const Points p = mag_points(r.mag);
    const CloudShape shape = cloud_shape(p);
    std::fprintf(stderr, "\rmag: %zu samples, sphere of directions %3.0f %% covered, XY circle %3.0f %%   ",
                 p.size(), 100.0 * sphere_coverage(p, shape.centroid), 100.0 * circle_coverage(p, shape.centroid));
    return false;
  }
  if (a.mode == "gyro") {
    const ImuStats s = imu_stats(r.imu);
    std::fprintf(stderr, "\rgyro: %zu samples, gyro std %.4f rad/s, accel std %.3f m/s^2%s   ", s.n,
                 s.gyro_std_rad_s.maxCoeff(), s.accel_std_m_s2.maxCoeff(),
                 s.n > 1 && !s.at_rest() ? "  MOVED: keep it still" : "");
    return false;
  }
  const auto seen = faces_seen(find_static_segments(r.imu));
  std::string done;
  std::optional<Face> next;
  for (int f = 0; f < kFaces; ++f) {
    if (seen[static_cast<std::size_t>(f)]) done += face_name(static_cast<Face>(f)) + " ";
    else if (!next) next = static_cast<Face>(f);
  }
  std::fprintf(stderr, "\raccel: done [ %s] %s            ", done.c_str(),
               next ? ("next: " + face_guidance(*next)).c_str() : "all six positions recorded");
  return !next;
}

std::string describe_source(const Args& a) {
  return a.dataset.empty() ? a.config + " source[" + std::to_string(a.source) + "]" : a.dataset;
}

int run_mag(const Args& a, const calibrate::Recording& rec, calibrate::CalibrationTable& table, std::string& comment) {
  const Points pts = mag_points(rec.mag);
  const auto r = calibrate_mag(pts, {.model = a.model, .field_uT = a.field_uT});
  if (!r) {
    std::cerr << "insd-calibrate: refused: " << r.refusal << '\n';
    return 1;
  }
  const MagFit& f = r->fit;
  std::ostringstream q;
  q.setf(std::ios::fixed);
  q.precision(2);
  q << "insd-calibrate mag from " << describe_source(a) << "\n"
    << "model: " << r->model_reason << "\n"
    << "points: " << r->n_points << " used " << r->n_points - r->n_outliers << ", outliers rejected "
    << r->n_outliers << "; coverage after calibration " << 100.0 * r->coverage << " % ("
    << (f.model == MagModel::k3d ? "sphere" : "XY circle") << ")\n"
    << "fitted semi-axes [" << f.semi_axes_uT.x() << ", " << f.semi_axes_uT.y() << ", " << f.semi_axes_uT.z()
    << "] uT, mean radius " << f.fitted_radius_uT << " uT; calibrated radius " << f.radius_uT << " uT"
    << (a.field_uT > 0.0 ? " (--field-uT)" : " (fitted mean)") << "\n"
    << "residual |m| - R: RMS " << r->residual_rms_uT << " uT, max " << r->residual_max_uT << " uT\n"
    << "field norm relative spread" << (f.model == MagModel::k2d ? " (XY)" : "") << ": raw "
    << 100.0 * r->norm_spread_before << " % -> calibrated " << 100.0 * r->norm_spread_after << " %\n";
  if (f.model == MagModel::k2d) q << "2-D model: z is not calibrated (offset 0, scale 1): rotation in the plane cannot observe it\n";
  comment = q.str();
  table.mag_offset_uT = f.cal.offset_uT;
  table.mag_soft_iron = f.cal.soft_iron;
  if (!a.plot.empty()) {
    std::string err;
    if (!calibrate::plot_mag(pts, *r, describe_source(a), a.plot, err)) {
      std::cerr << "insd-calibrate: " << err << '\n';
      return 1;
    }
    std::cerr << "plot written to " << a.plot << '\n';
  }
  return 0;
}

int run_gyro(const Args& a, const calibrate::Recording& rec, calibrate::CalibrationTable& table, std::string& comment) {
  const auto b = estimate_gyro_bias(rec.imu);
  if (!b) {
    std::cerr << "insd-calibrate: refused: " << b.refusal << '\n';
    const auto segs = find_static_segments(rec.imu);
    if (!segs.empty() && !rec.imu.empty()) {
      const StaticSegment* best = &segs[0];
      for (const auto& s : segs) if (s.stats.n > best->stats.n) best = &s;
      const double t0 = static_cast<double>(rec.imu.front().t_ns);
      std::fprintf(stderr, "the longest still period is %.1f .. %.1f s: try --from-s %.1f --to-s %.1f\n",
                   (static_cast<double>(best->t_begin_ns) - t0) * 1e-9, (static_cast<double>(best->t_end_ns) - t0) * 1e-9,
                   (static_cast<double>(best->t_begin_ns) - t0) * 1e-9 + a.from_s,
                   (static_cast<double>(best->t_end_ns) - t0) * 1e-9 + a.from_s);
    }
    return 1;
  }
  std::ostringstream q;
  q.precision(6);
  q << "insd-calibrate gyro from " << describe_source(a) << "\n"
    << b->stats.n << " samples at rest; gyro std " << b->stats.gyro_std_rad_s.maxCoeff() << " rad/s, accel std "
    << b->stats.accel_std_m_s2.maxCoeff() << " m/s^2; bias 1-sigma [" << b->bias_sigma_rad_s.transpose() << "] rad/s\n";
  comment = q.str();
  table.gyro_bias_rad_s = b->bias_rad_s;
  return 0;
}

int run_accel(const Args& a, const calibrate::Recording& rec, calibrate::CalibrationTable& table, std::string& comment) {
  const auto segs = find_static_segments(rec.imu);
  const auto c = calibrate_six_position(segs, a.gravity_m_s2);
  if (!c) {
    std::cerr << "insd-calibrate: refused: " << c.refusal << '\n';
    return 1;
  }
  std::ostringstream q;
  q.setf(std::ios::fixed);
  q.precision(3);
  q << "insd-calibrate accel (six positions) from " << describe_source(a) << ", g = " << a.gravity_m_s2 << " m/s^2\n"
    << segs.size() << " still periods found; | |calibrated| - g | RMS " << c->norm_rms_error_m_s2 << " m/s^2\n"
    << "tilt of each position from its axis (misalignment + placement, not applied) [deg]:";
  for (int f = 0; f < kFaces; ++f) q << ' ' << face_name(static_cast<Face>(f)) << ' ' << c->tilt_deg[static_cast<std::size_t>(f)];
  q << '\n';
  comment = q.str();
  table.accel_offset_m_s2 = c->offset_m_s2;
  table.accel_scale = c->scale;
  return 0;
}

int run(const Args& a) {
  calibrate::Recording rec;
  if (!a.dataset.empty()) {
    try {
      rec.imu = asl::read_imu(a.dataset);
      if (a.mode == "mag") rec.mag = asl::read_mag(a.dataset);
    } catch (const std::exception& e) {
      std::cerr << "insd-calibrate: " << e.what() << '\n';
      return 1;
    }
    const std::int64_t t0 = !rec.imu.empty() ? rec.imu.front().t_ns : (!rec.mag.empty() ? rec.mag.front().t_ns : 0);
    rec.imu = window(rec.imu, a.from_s, a.to_s, t0);
    rec.mag = window(rec.mag, a.from_s, a.to_s, t0);
  } else {
    if (a.mode == "accel") std::cerr << "accel: " << face_guidance(Face::kPlusX) << "; then each other axis up in turn\n";
    if (a.mode == "gyro") std::cerr << "gyro: keep the device still for " << a.duration_s << " s\n";
    if (a.mode == "mag") std::cerr << "mag: turn the device slowly through every orientation for " << a.duration_s << " s\n";
    calibrate::LiveOptions live{a.config, a.source, a.duration_s, [&](const calibrate::Recording& r) { return progress(a, r); }};
    std::string error;
    if (!calibrate::record_live(live, rec, error)) {
      std::cerr << "insd-calibrate: " << error << '\n';
      return 1;
    }
    progress(a, rec);
    std::cerr << '\n';
  }

  calibrate::CalibrationTable table;
  std::string comment;
  const int code = a.mode == "mag" ? run_mag(a, rec, table, comment)
                   : a.mode == "gyro" ? run_gyro(a, rec, table, comment)
                                      : run_accel(a, rec, table, comment);
  if (code != 0) return code;
  std::cerr << comment;
  const std::string toml = calibrate::to_toml(table, comment);
  if (a.output.empty()) {
    std::cout << toml;
  } else {
    std::ofstream out(a.output);
    out << toml;
    if (!out) {
      std::cerr << "insd-calibrate: cannot write " << a.output << '\n';
      return 1;
    }
    std::cerr << "calibration written to " << a.output << '\n';
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // The runtime logs through spdlog's default logger; stdout is for the TOML only.
  spdlog::set_default_logger(spdlog::stderr_color_mt("insd-calibrate"));
  std::string error;
  const auto args = parse(argc, argv, error);
  if (!args) {
    std::cerr << "insd-calibrate: " << error << "\n" << kUsage;
    return 2;
  }
  return run(*args);
}
