// insd-eval: scores a recording (the recorder sink's folder) against a data set's ground truth.
//
//   insd-eval --truth DATASET_DIR --estimate RECORDING_DIR [--json] [--plot OUT.png]
//             [--time-offset-ns N] [--min-gap-s S]
//
// Exit status: 0 scored; 1 bad usage or unreadable data; 2 not scorable (frame mismatch, no
// overlap in time), with the reason on stderr (and in the JSON).
#include <charconv>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>

#include "insd/asl/asl_streams.hpp"
#include "insd/asl/data_error.hpp"
#include "insd/asl/dataset_info.hpp"
#include "insd/asl/gnss_fixes.hpp"
#include "insd/asl/nmea_log.hpp"
#include "insd/eval/evaluate.hpp"
#include "insd/eval/gnss_scores.hpp"
#include "insd/eval/recording.hpp"
#include "plot.hpp"
#include "report.hpp"

namespace {

constexpr const char* kUsage =
    "usage: insd-eval --truth DATASET_DIR --estimate RECORDING_DIR [--json] [--plot OUT.png]\n"
    "                 [--time-offset-ns N] [--min-gap-s S]\n"
    "Scores the recorder's nav0/data.csv against the data set's ground truth, as its dataset.toml\n"
    "says (metric \"broad\": BROAD's total/heading/inclination RMSE over moving samples; navigation\n"
    "truth: position, velocity, Euler and height above take-off RMSE, the raw GPS's own RMSE over\n"
    "its fixes, and the horizontal error at the end of each gap in the fixes longer than\n"
    "--min-gap-s, default 2). The fixes are the recording's gnss0/ (what the estimator was given)\n"
    "when it has one, else the data set's. A real-time recording is aligned to the data set's\n"
    "clock by its first raw IMU sample unless --time-offset-ns is given.\n";

struct Args {
  std::string truth, estimate, plot;
  bool json = false;
  std::optional<std::int64_t> time_offset_ns;
  double min_gap_s = 2.0;
};

std::optional<Args> parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string_view k = argv[i];
    auto value = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    if (k == "--truth") {
      const char* v = value();
      if (v == nullptr) return std::nullopt;
      a.truth = v;
    } else if (k == "--estimate") {
      const char* v = value();
      if (v == nullptr) return std::nullopt;
      a.estimate = v;
    } else if (k == "--plot") {
      const char* v = value();
      if (v == nullptr) return std::nullopt;
      a.plot = v;
    } else if (k == "--json") {
      a.json = true;
    } else if (k == "--time-offset-ns") {
      const char* v = value();
      if (v == nullptr) return std::nullopt;
      std::int64_t n = 0;
      const auto [end, ec] = std::from_chars(v, v + std::strlen(v), n);
      if (ec != std::errc{} || *end != '\0') return std::nullopt;
      a.time_offset_ns = n;
    } else if (k == "--min-gap-s") {
      const char* v = value();
      if (v == nullptr) return std::nullopt;
      double s = 0.0;
      const auto [end, ec] = std::from_chars(v, v + std::strlen(v), s);
      if (ec != std::errc{} || *end != '\0' || !(s > 0.0)) return std::nullopt;
      a.min_gap_s = s;
    } else {
      return std::nullopt;
    }
  }
  if (a.truth.empty() || a.estimate.empty()) return std::nullopt;
  return a;
}

bool overlaps(const insd::eval::EstimateTrack& est, const std::vector<insd::eval::TruthSample>& truth) {
  if (est.empty() || truth.empty()) return false;
  return est.samples().front().t_ns <= truth.back().t_ns && est.samples().back().t_ns >= truth.front().t_ns;
}

int run(const Args& args) {
  using namespace insd;
  const asl::DatasetInfo info = asl::read_dataset_info(args.truth);
  if (info.truth == asl::TruthKind::kNone) {
    std::cerr << "insd-eval: " << args.truth << " has no ground truth (dataset.toml truth = ...)\n";
    return 1;
  }
  const std::vector<eval::TruthSample> truth = eval::truth_in_ned(asl::read_truth(args.truth), info);
  const eval::Recording rec = eval::read_recording(args.estimate);

  eval::EvalOptions opt;
  if (rec.info.present) {
    opt.estimate_body_frame_known = true;
    opt.estimate_body_frame = rec.info.body_frame;
  }
  if (args.time_offset_ns) {
    opt.time_offset_ns = *args.time_offset_ns;
  } else if (!overlaps(rec.track, truth) && !rec.imu.empty()) {
    // A real-time replay is stamped in CLOCK_MONOTONIC: find the constant offset back to the
    // data set's clock from the raw IMU the recorder kept.
    if (const auto off = eval::imu_time_offset(rec.imu, asl::read_imu(args.truth))) opt.time_offset_ns = *off;
  }
  const eval::Evaluation ev = eval::evaluate(truth, info, rec.track, opt);
  eval_tool::GnssReport gnss;
  if (info.truth == asl::TruthKind::kNavigation) {
    // What the estimator was given: the recording's fixes (a replay's gnss_outages removed some),
    // on the recording's clock; else the data set's own, on the data set's clock.
    eval::GnssScoreOptions g;
    g.min_gap_s = args.min_gap_s;
    g.estimate_time_offset_ns = opt.time_offset_ns;
    std::vector<GnssFix> fixes = rec.gnss;
    if (!fixes.empty()) {
      gnss.from = "recording";
      g.fix_time_offset_ns = opt.time_offset_ns;
    } else if (std::filesystem::exists(asl::nmea_log_file(args.truth))) {
      gnss.from = "data set";
      fixes = asl::read_gnss_fixes(args.truth);
    }
    if (!gnss.from.empty()) gnss.scores = eval::score_gnss(truth, info, fixes, rec.track, g);
  }
  if (args.json) {
    eval_tool::print_json(std::cout, info, ev, gnss, opt.time_offset_ns);
  } else if (ev.ok) {
    eval_tool::print_text(std::cout, info, ev, gnss, opt.time_offset_ns);
  }
  if (!ev.ok) {
    if (!args.json) eval_tool::print_local(std::cout, ev.displacement);  // a static data set's drift
    std::cerr << "insd-eval: " << args.estimate << " not scored: " << ev.problem << "\n";
    return 2;
  }
  if (!args.plot.empty()) {
    const std::string err = eval_tool::plot_errors(ev, info.name, args.plot);
    if (!err.empty()) {
      std::cerr << "insd-eval: no plot: " << err << "\n";
      return 1;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::optional<Args> args = parse(argc, argv);
  if (!args) {
    std::cerr << kUsage;
    return 1;
  }
  try {
    return run(*args);
  } catch (const std::exception& e) {
    std::cerr << "insd-eval: " << e.what() << "\n";
    return 1;
  }
}
