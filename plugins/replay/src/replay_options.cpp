#include "insd/replay/replay_options.hpp"

#include <cmath>
#include <string>

#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/option_view.hpp"

namespace insd::replay {

Status parse_replay_options(const toml::table& options, ReplayOptions& out) {
  const Options o(options, kReplayOptions);
  out = ReplayOptions{};
  const std::optional<std::string> path = o.has("path") ? std::optional{o.text("path")} : std::nullopt;
  if (!path || path->empty()) return Status::error("option 'path' (the data-set folder) is required");
  out.path = *path;
  if (const std::optional<std::string> k = o.keyword("speed")) {
    if (*k != "max") return Status::error("option 'speed': expected a number or \"max\", got \"" + *k + "\"");
  } else {
    out.speed = o.number("speed");
  }
  out.start_s = o.number("start_s");
  out.stop_s = o.maybe_number("stop_s").value_or(kNaN);  // absent: to the end
  if (std::isfinite(out.stop_s) && out.stop_s <= out.start_s) {
    return Status::error("option 'stop_s' (" + std::to_string(out.stop_s) + ") must be after 'start_s' (" +
                         std::to_string(out.start_s) + ")");
  }
  for (const auto& [t0, t1] : o.pairs("gnss_outages")) {
    if (!(t1 > t0)) return Status::error("option 'gnss_outages': each window needs t1 > t0");
    out.gnss_outages_s.emplace_back(t0, t1);
  }
  const std::optional<std::vector<double>> rpy = o.maybe_numbers("axis_remap");
  const std::optional<std::vector<std::vector<double>>> m = o.maybe_matrix("axis_remap_matrix");
  if (rpy && m) return Status::error("options 'axis_remap' and 'axis_remap_matrix' exclude each other");
  if (rpy && rpy->size() == 3) {
    out.axis_remap = navmath::quat_from_euler(navmath::deg_to_rad((*rpy)[0]), navmath::deg_to_rad((*rpy)[1]),
                                              navmath::deg_to_rad((*rpy)[2]))
                         .toRotationMatrix();
    out.remapped = true;
  }
  if (m && m->size() == 3) {
    for (std::size_t r = 0; r < 3; ++r) {
      const std::vector<double>& row = (*m)[r];
      if (row.size() != 3) return Status::error("option 'axis_remap_matrix': expected 3 rows of 3 numbers");
      for (std::size_t c = 0; c < 3; ++c) out.axis_remap(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = row[c];
    }
    const double orth = (out.axis_remap * out.axis_remap.transpose() - Eigen::Matrix3d::Identity()).norm();
    if (!(orth < 1e-6) || !(std::abs(out.axis_remap.determinant() - 1.0) < 1e-6)) {
      return Status::error("option 'axis_remap_matrix' is not a rotation (orthonormal, determinant +1)");
    }
    out.remapped = true;
  }
  const std::string frame = o.text("body_frame");
  if (frame == "FRD") out.body_frame = BodyFrame::kFrd;
  if (frame == "FLU") out.body_frame = BodyFrame::kFlu;
  if (frame == "sensor") out.body_frame = BodyFrame::kSensor;
  out.truth = o.flag("truth");
  out.gnss = o.flag("gnss");
  out.mag = o.flag("mag");
  out.baro = o.flag("baro");
  return Status::ok();
}

}  // namespace insd::replay
