// libFuzzer entry for the estimator state file (runtime/core state_store): a file on disk that a
// full disk, a crash in an older insd or a hostile user may have written. Two ways in:
//   1. the bytes as a whole file: almost all are refused before the checksum;
//   2. the bytes XORed over a real image whose checksum is then recomputed (a file written by a
//      buggy or hostile writer that knows the format), so the field checks behind the CRC and
//      the plausibility check an estimator's import relies on are reached.
// An accepted file must re-encode to an image that decodes to the same content, hold at most
// kSavedEstimators entries with bounded names, and a state called plausible must be finite.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

#include "insd/core/state_store.hpp"

namespace {

using insd::core::StateFile;

// Offset of the CRC field in the image: after "INSDSTAT", the format version and the record size.
constexpr std::size_t kCrcOffset = 16;

std::string sealed(std::string image) {
  std::memset(image.data() + kCrcOffset, 0, 4);
  const std::uint32_t crc = insd::core::crc32(image);
  std::memcpy(image.data() + kCrcOffset, &crc, 4);
  return image;
}

std::string sample_image() {
  StateFile f;
  f.source = "imu_i2c/imu bus=/dev/i2c-1 address=104";
  f.saved_utc_ns = 1'700'000'000'000'000'000;
  insd::core::SavedEstimator e{"ekf", "0.4.0", {}};
  e.state.valid = insd::kStateGyroBias | insd::kStateAccelBias | insd::kStateMagReference;
  e.state.gyro_bias_rad_s = {0.01, -0.02, 0.003};
  e.state.accel_bias_m_s2 = {0.1, 0.0, -0.05};
  e.state.mag_ref_norm_uT = 48.0;
  e.state.mag_ref_dip_rad = 1.1;
  f.estimators = {e, {"complementary", "0.4.0", e.state}};
  return insd::core::encode_state_file(f);
}

bool finite3(const insd::Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

void check_accepted(const StateFile& f) {
  if (f.estimators.size() > insd::core::kSavedEstimators || f.source.size() >= 128) std::abort();
  StateFile again;
  if (!insd::core::decode_state_file(insd::core::encode_state_file(f), again).empty()) std::abort();
  if (again.source != f.source || again.saved_utc_ns != f.saved_utc_ns ||
      again.estimators.size() != f.estimators.size())
    std::abort();
  for (std::size_t i = 0; i < f.estimators.size(); ++i) {
    const auto& a = f.estimators[i];
    if (a.plugin.size() >= 32 || a.version.size() >= 24) std::abort();
    if (again.estimators[i].plugin != a.plugin || again.estimators[i].version != a.version) std::abort();
    if (std::memcmp(&again.estimators[i].state, &a.state, sizeof a.state) != 0) std::abort();
    if (insd::core::implausible_state(a.state).empty()) {
      if ((a.state.valid & insd::kStateGyroBias) && !finite3(a.state.gyro_bias_rad_s)) std::abort();
      if ((a.state.valid & insd::kStateAccelBias) && !finite3(a.state.accel_bias_m_s2)) std::abort();
    }
    std::string why;
    (void)insd::core::find_saved(f, a.plugin, a.version, why);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  StateFile f;
  if (insd::core::decode_state_file(bytes, f).empty()) check_accepted(f);

  static const std::string base = sample_image();
  std::string image = base;
  for (std::size_t i = 0; i < size && i < image.size(); ++i) image[i] = static_cast<char>(image[i] ^ bytes[i]);
  StateFile g;
  const std::string why = insd::core::decode_state_file(sealed(image), g);
  if (size == 0 && !why.empty()) std::abort();  // the untouched image must load (kCrcOffset right)
  if (why.empty()) check_accepted(g);
  return 0;
}
