#include "insd/replay/replay_options.hpp"

#include <cmath>
#include <string>

#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"

namespace insd::replay {

Status parse_replay_options(const toml::table& o, ReplayOptions& out) {
  out = ReplayOptions{};
  const std::optional<std::string> path = o["path"].value<std::string>();
  if (!path || path->empty()) return Status::error("option 'path' (the data-set folder) is required");
  out.path = *path;
  if (const auto s = o["speed"].value<double>()) {
    out.speed = *s;
  } else if (const auto k = o["speed"].value<std::string>(); k && *k != "max") {
    return Status::error("option 'speed': expected a number or \"max\", got \"" + *k + "\"");
  }
  out.start_s = o["start_s"].value_or(0.0);
  out.stop_s = o["stop_s"].value_or(kNaN);
  if (std::isfinite(out.stop_s) && out.stop_s <= out.start_s) {
    return Status::error("option 'stop_s' (" + std::to_string(out.stop_s) + ") must be after 'start_s' (" +
                         std::to_string(out.start_s) + ")");
  }
  if (const toml::array* a = o["gnss_outages"].as_array()) {
    for (const toml::node& row : *a) {
      const toml::array* pair = row.as_array();
      if (pair == nullptr || pair->size() != 2) return Status::error("option 'gnss_outages': expected [[t0, t1], ...]");
      const double t0 = (*pair)[0].value_or(kNaN), t1 = (*pair)[1].value_or(kNaN);
      if (!(t1 > t0)) return Status::error("option 'gnss_outages': each window needs t1 > t0");
      out.gnss_outages_s.emplace_back(t0, t1);
    }
  }
  const toml::array* rpy = o["axis_remap"].as_array();
  const toml::array* m = o["axis_remap_matrix"].as_array();
  if (rpy != nullptr && m != nullptr) return Status::error("options 'axis_remap' and 'axis_remap_matrix' exclude each other");
  if (rpy != nullptr && rpy->size() == 3) {
    out.axis_remap = navmath::quat_from_euler(navmath::deg_to_rad((*rpy)[0].value_or(0.0)),
                                              navmath::deg_to_rad((*rpy)[1].value_or(0.0)),
                                              navmath::deg_to_rad((*rpy)[2].value_or(0.0)))
                         .toRotationMatrix();
    out.remapped = true;
  }
  if (m != nullptr && m->size() == 3) {
    for (int r = 0; r < 3; ++r) {
      const toml::array* row = (*m)[static_cast<std::size_t>(r)].as_array();
      if (row == nullptr || row->size() != 3) return Status::error("option 'axis_remap_matrix': expected 3 rows of 3 numbers");
      for (int c = 0; c < 3; ++c) out.axis_remap(r, c) = (*row)[static_cast<std::size_t>(c)].value_or(kNaN);
    }
    const double orth = (out.axis_remap * out.axis_remap.transpose() - Eigen::Matrix3d::Identity()).norm();
    if (!(orth < 1e-6) || !(std::abs(out.axis_remap.determinant() - 1.0) < 1e-6)) {
      return Status::error("option 'axis_remap_matrix' is not a rotation (orthonormal, determinant +1)");
    }
    out.remapped = true;
  }
  const std::string frame = o["body_frame"].value_or(std::string("dataset"));
  if (frame == "FRD") out.body_frame = BodyFrame::kFrd;
  if (frame == "FLU") out.body_frame = BodyFrame::kFlu;
  if (frame == "sensor") out.body_frame = BodyFrame::kSensor;
  out.truth = o["truth"].value_or(true);
  out.gnss = o["gnss"].value_or(true);
  out.mag = o["mag"].value_or(true);
  out.baro = o["baro"].value_or(true);
  return Status::ok();
}

}  // namespace insd::replay
