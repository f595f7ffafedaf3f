#include "report.hpp"

#include <cmath>
#include <cstdio>
#include <iomanip>

namespace insd::eval_tool {

namespace {

std::string num(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string json_num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// A figure that may be missing: "n/a", never a 0 that reads as perfect.
std::string num_or_na(double v, int decimals) { return std::isfinite(v) ? num(v, decimals) : "n/a"; }

void print_json_displacement(std::ostream& out, const eval::DisplacementScores& d) {
  out << ", \"rests\": " << d.rests << ", \"displacement_true_m\": " << json_num(d.true_m)
      << ", \"displacement_measured_m\": " << json_num(d.measured_m)
      << ", \"displacement_error_m\": " << json_num(d.error_m)
      << ", \"rest_drift_max_m\": " << json_num(d.rest_drift_max_m)
      << ", \"rest_drift_absolute_max_m\": " << json_num(d.rest_drift_absolute_max_m);
}

}  // namespace

std::string json_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

void print_local(std::ostream& out, const eval::DisplacementScores& d) {
  // The local position's displacements (displacement.hpp), where the recording has one.
  if (!std::isfinite(d.rest_drift_max_m)) return;
  out << "local      first to last rest: measured " << num_or_na(d.measured_m, 3) << " m of "
      << num_or_na(d.true_m, 3) << " m, error " << num_or_na(d.error_m, 3) << " m; at rest moved "
      << num(d.rest_drift_max_m, 3) << " m at most (absolute position " << num_or_na(d.rest_drift_absolute_max_m, 3)
      << " m), " << d.rests << " rests\n";
}

void print_text(std::ostream& out, const asl::DatasetInfo& info, const eval::Evaluation& ev,
                const GnssReport& gnss, std::int64_t time_offset_ns) {
  const eval::Scores& s = ev.scores;
  out << "data set   " << info.name << " (metric " << s.metric << ", truth " << asl::to_string(info.truth)
      << ", body " << asl::to_string(info.body_frame) << ")\n";
  out << "scored     " << s.scored << " of " << s.truth_samples << " truth samples";
  if (time_offset_ns != 0) out << " (estimate times shifted by " << time_offset_ns << " ns)";
  out << "\n";
  out << "attitude   total " << num(s.total_rmse_deg, 3) << " deg, heading " << num(s.heading_rmse_deg, 3)
      << " deg, inclination " << num(s.inclination_rmse_deg, 3) << " deg (RMSE)\n";
  if (s.metric == "navigation") {
    out << "position   horizontal RMSE " << num(s.horizontal_rmse_m, 3) << " m (max " << num(s.horizontal_max_m, 3)
        << "), vertical RMSE " << num(s.vertical_rmse_m, 3) << " m (max " << num(s.vertical_max_m, 3) << "), "
        << s.position_scored << " samples\n";
    out << "velocity   RMSE " << num(s.velocity_rmse_m_s, 3) << " m/s\n";
    out << "euler      roll " << num(s.roll_rmse_deg, 3) << " deg, pitch " << num(s.pitch_rmse_deg, 3)
        << " deg, heading " << num(s.yaw_rmse_deg, 3) << " deg (RMSE)\n";
    out << "height     above take-off RMSE " << num_or_na(s.height_above_takeoff_rmse_m, 3) << " m (max "
        << num_or_na(s.height_above_takeoff_max_m, 3) << "), " << s.height_scored
        << " samples (truth: height above its first sample)\n";
    print_local(out, ev.displacement);
  }
  if (!gnss.from.empty()) {
    const eval::GnssScores& g = gnss.scores;
    out << "raw GPS    horizontal RMSE " << num_or_na(g.horizontal_rmse_m, 3) << " m, vertical RMSE "
        << num_or_na(g.vertical_rmse_m, 3) << " m, " << g.scored << " of " << g.fixes << " fixes (the "
        << gnss.from << "'s gnss0, at their " << (g.fix_time_from_utc ? "UTC" : "reception time") << ")\n";
    out << "GNSS gaps  " << g.gaps.size() << ", end-of-gap horizontal error max " << num_or_na(g.gap_end_max_m, 3)
        << " m, inside a gap max " << num_or_na(g.gap_max_m, 3) << " m\n";
    for (const eval::GnssGap& gap : g.gaps) {
      out << "  gap at " << num(gap.start_s, 2) << " s, " << num(gap.length_s, 2) << " s long: horizontal error "
          << num_or_na(gap.end_horizontal_error_m, 3) << " m at its end, " << num_or_na(gap.max_horizontal_error_m, 3)
          << " m at most\n";
    }
    out << "align      first position " << num_or_na(g.time_to_position_s, 2) << " s after the first fix\n";
  }
  if (std::isfinite(s.nees_attitude) || std::isfinite(s.nees_position)) {
    out << "NEES       attitude " << num(s.nees_attitude, 2) << ", position " << num(s.nees_position, 2)
        << " (mean; 3 is consistent)\n";
  }
}

void print_json(std::ostream& out, const asl::DatasetInfo& info, const eval::Evaluation& ev,
                const GnssReport& gnss, std::int64_t time_offset_ns) {
  const eval::Scores& s = ev.scores;
  out << "{\"dataset\": \"" << json_escape(info.name) << "\", \"metric\": \"" << s.metric << "\"";
  if (!ev.ok) {
    // A static data set scores no attitude (no moving sample) but its local position's drift.
    out << ", \"error\": \"" << json_escape(ev.problem) << "\"";
    print_json_displacement(out, ev.displacement);
    out << "}\n";
    return;
  }
  out << ", \"scored\": " << s.scored << ", \"truth_samples\": " << s.truth_samples
      << ", \"time_offset_ns\": " << time_offset_ns << ", \"total_rmse_deg\": " << json_num(s.total_rmse_deg)
      << ", \"heading_rmse_deg\": " << json_num(s.heading_rmse_deg)
      << ", \"inclination_rmse_deg\": " << json_num(s.inclination_rmse_deg)
      << ", \"horizontal_rmse_m\": " << json_num(s.horizontal_rmse_m)
      << ", \"horizontal_max_m\": " << json_num(s.horizontal_max_m)
      << ", \"vertical_rmse_m\": " << json_num(s.vertical_rmse_m)
      << ", \"vertical_max_m\": " << json_num(s.vertical_max_m)
      << ", \"velocity_rmse_m_s\": " << json_num(s.velocity_rmse_m_s)
      << ", \"roll_rmse_deg\": " << json_num(s.roll_rmse_deg) << ", \"pitch_rmse_deg\": " << json_num(s.pitch_rmse_deg)
      << ", \"yaw_rmse_deg\": " << json_num(s.yaw_rmse_deg) << ", \"nees_attitude\": " << json_num(s.nees_attitude)
      << ", \"nees_position\": " << json_num(s.nees_position)
      << ", \"height_scored\": " << s.height_scored
      << ", \"height_above_takeoff_rmse_m\": " << json_num(s.height_above_takeoff_rmse_m)
      << ", \"height_above_takeoff_max_m\": " << json_num(s.height_above_takeoff_max_m);
  print_json_displacement(out, ev.displacement);
  if (!gnss.from.empty()) {
    const eval::GnssScores& g = gnss.scores;
    out << ", \"gnss_from\": \"" << gnss.from << "\", \"gnss_fixes\": " << g.fixes
        << ", \"gnss_scored\": " << g.scored << ", \"gnss_time\": \"" << (g.fix_time_from_utc ? "utc" : "received")
        << "\", \"gnss_horizontal_rmse_m\": " << json_num(g.horizontal_rmse_m)
        << ", \"gnss_vertical_rmse_m\": " << json_num(g.vertical_rmse_m)
        << ", \"gnss_gap_end_max_m\": " << json_num(g.gap_end_max_m)
        << ", \"gnss_gap_max_m\": " << json_num(g.gap_max_m)
        << ", \"time_to_position_s\": " << json_num(g.time_to_position_s) << ", \"gnss_gaps\": [";
    for (std::size_t i = 0; i < g.gaps.size(); ++i) {
      out << (i == 0 ? "" : ", ") << "{\"start_s\": " << json_num(g.gaps[i].start_s)
          << ", \"length_s\": " << json_num(g.gaps[i].length_s)
          << ", \"end_horizontal_error_m\": " << json_num(g.gaps[i].end_horizontal_error_m)
          << ", \"max_horizontal_error_m\": " << json_num(g.gaps[i].max_horizontal_error_m) << "}";
    }
    out << "]";
  }
  out << "}\n";
}

}  // namespace insd::eval_tool
