// A signed axis permutation from a chip's own axes to the source's common chip frame, written in
// the config as three names: axes = ["y", "x", "-z"] means out = (in.y, in.x, -in.z).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "insd/records.hpp"

namespace insd::imu_io {

struct AxisMap {
  std::array<std::uint8_t, 3> from{0, 1, 2};
  std::array<double, 3> sign{1.0, 1.0, 1.0};

  Vec3 apply(const Vec3& v) const {
    return {sign[0] * v[from[0]], sign[1] * v[from[1]], sign[2] * v[from[2]]};
  }

  // Each name is "x", "y" or "z", optionally prefixed by '-' or '+'; every axis exactly once.
  static bool parse(const std::array<std::string_view, 3>& names, AxisMap& out, std::string& error) {
    AxisMap m;
    unsigned used = 0;
    for (int i = 0; i < 3; ++i) {
      std::string_view n = names[static_cast<std::size_t>(i)];
      double s = 1.0;
      if (!n.empty() && (n[0] == '-' || n[0] == '+')) {
        s = n[0] == '-' ? -1.0 : 1.0;
        n.remove_prefix(1);
      }
      if (n.size() != 1 || n[0] < 'x' || n[0] > 'z') {
        error = "axis name '" + std::string(names[static_cast<std::size_t>(i)]) + "' is not x, y or z (optionally signed)";
        return false;
      }
      const auto axis = static_cast<std::uint8_t>(n[0] - 'x');
      if (used & (1u << axis)) {
        error = "axis '" + std::string(n) + "' appears twice";
        return false;
      }
      used |= 1u << axis;
      m.from[static_cast<std::size_t>(i)] = axis;
      m.sign[static_cast<std::size_t>(i)] = s;
    }
    out = m;
    return true;
  }
};

}  // namespace insd::imu_io
