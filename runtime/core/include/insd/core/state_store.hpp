// The estimator state file: its format, the atomic write and the refusing read.
//
// Format (host byte order: the file never leaves the machine that wrote it), fixed size:
//   magic "INSDSTAT", format version, sizeof(EstimatorState), CRC-32 (IEEE) of the whole image
//   with the CRC field zeroed, CLOCK_REALTIME of the save, the IMU source's identity, and up to
//   kSavedEstimators entries {plugin name, plugin version, EstimatorState}.
// A file is refused, with the reason, when it is truncated or too long, not an insd state file,
// of another format version or layout, corrupt (CRC), or saved for another IMU source; an entry
// applies only to the same plugin at the same version.
//
// Write: a temporary file in the same directory (mode 0600), write, fsync, rename over the old
// one, fsync the directory; so after a power cut the file is the old state or the new one, never
// a mixture. Read: only a regular file owned by root or by us and writable by nobody else (the
// state decides the biases the autopilot's attitude is computed with).
//
// Not real-time: file I/O and allocation. The service calls it from its main thread.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "insd/state.hpp"

namespace insd::core {

inline constexpr std::uint32_t kStateFormatVersion = 1;
inline constexpr std::size_t kSavedEstimators = 2;  // primary and fallback

struct SavedEstimator {
  std::string plugin;
  std::string version;
  EstimatorState state;
};

struct StateFile {
  std::string source;             // identity of the IMU source the biases belong to
  std::int64_t saved_utc_ns = 0;  // CLOCK_REALTIME at the save
  std::vector<SavedEstimator> estimators;  // at most kSavedEstimators
};

// The file's bytes (names longer than their fields are cut; at most kSavedEstimators entries).
std::string encode_state_file(const StateFile& file);
// "" and `out` filled, or why the bytes are refused (the caller names the file).
std::string decode_state_file(std::string_view bytes, StateFile& out);

// "" or the error, naming the file.
std::string write_file_atomically(const std::string& path, std::string_view bytes);
// Reads and decodes `path` after the safety checks. "" or the reason, naming the file.
std::string read_state_file(const std::string& path, StateFile& out);

// The entry for `plugin` at `version`, or null with `why` saying what the file has instead.
const SavedEstimator* find_saved(const StateFile& file, std::string_view plugin,
                                 std::string_view version, std::string& why);

// Why a decoded state is not a learnt one (NaN, or biases / field reference beyond what any
// sensor has), or "": checked before an estimator is given it, whatever the file's CRC says.
std::string implausible_state(const EstimatorState& s);

// IEEE 802.3 CRC-32 (the zlib/PNG one), for the file's integrity check.
std::uint32_t crc32(std::string_view bytes);

}  // namespace insd::core
