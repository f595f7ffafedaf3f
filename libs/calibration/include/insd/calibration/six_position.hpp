// Accelerometer six-position calibration: the board held still with each axis in turn pointing
// up and down. At rest the accelerometer reads specific force, +g on the axis pointing up, so
// for axis i with readings u (axis up) and d (axis down):
//   offset_i = (u + d) / 2,   scale_i = 2 g / (u - d)
// which is what the runtime applies: accel = scale .* (raw - offset). The off-axis readings of
// each position (after calibration) measure misalignment plus how square the board was placed;
// they are reported, not applied, because the runtime's model is per-axis only.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>

#include "insd/calibration/outcome.hpp"
#include "insd/calibration/static_detector.hpp"

namespace insd::calibration {

// Which body axis points up.
enum class Face { kPlusX = 0, kMinusX, kPlusY, kMinusY, kPlusZ, kMinusZ };
inline constexpr int kFaces = 6;

// "+X", "-Z", ...
std::string face_name(Face f);
// What to tell the person: "place the board with +X up (pointing at the sky), keep it still".
std::string face_guidance(Face f);
// The face of a still reading: its dominant axis and sign, when that axis holds >= 90 % of the
// norm (else the board was not square to gravity and the position is not used).
std::optional<Face> face_of(const Eigen::Vector3d& accel_m_s2);

struct SixPosition {
  Eigen::Vector3d offset_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  std::array<Eigen::Vector3d, kFaces> mean_m_s2{};  // raw mean of each position
  std::array<double, kFaces> tilt_deg{};  // calibrated reading's angle from its ideal axis
  double norm_rms_error_m_s2 = 0.0;       // | |calibrated| - g | RMS over the positions
};

// Which faces the segments already hold (for progress while recording).
std::array<bool, kFaces> faces_seen(std::span<const StaticSegment> segments);

Outcome<SixPosition> calibrate_six_position(std::span<const StaticSegment> segments, double gravity_m_s2);

}  // namespace insd::calibration
