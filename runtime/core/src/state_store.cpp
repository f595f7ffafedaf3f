#include "insd/core/state_store.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <type_traits>

namespace insd::core {
namespace {

constexpr char kMagic[8] = {'I', 'N', 'S', 'D', 'S', 'T', 'A', 'T'};
constexpr std::size_t kSourceLen = 128;
constexpr std::size_t kPluginLen = 32;
constexpr std::size_t kVersionLen = 24;

// The file, byte for byte. Zeroed before it is filled, so padding and unused fields are zero and
// the CRC covers only meaningful, reproducible bytes.
struct Image {
  char magic[8];
  std::uint32_t format_version;
  std::uint32_t state_size;
  std::uint32_t crc;
  std::uint32_t count;
  std::int64_t saved_utc_ns;
  char source[kSourceLen];
  struct Entry {
    char plugin[kPluginLen];
    char version[kVersionLen];
    EstimatorState state;
  } entries[kSavedEstimators];
};
static_assert(std::is_trivially_copyable_v<Image>);

template <std::size_t N>
void put(char (&dst)[N], std::string_view src) {
  const std::size_t n = std::min(src.size(), N - 1);
  std::memcpy(dst, src.data(), n);
  dst[n] = '\0';
}

template <std::size_t N>
std::string get(const char (&src)[N]) {
  return std::string(src, strnlen(src, N));
}

// put() always leaves a terminator; a field without one was not written by insd.
template <std::size_t N>
bool terminated(const char (&src)[N]) {
  return strnlen(src, N) < N;
}

std::string errno_text(int e) { return std::strerror(e); }

// Writes all of `bytes` or fails (a short write on a full disk is an error, not a success).
bool write_all(int fd, std::string_view bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = ENOSPC;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  return true;
}

bool finite3(const Vec3& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

std::string parent_dir(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

std::uint32_t crc32(std::string_view bytes) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (const char ch : bytes) c = table[(c ^ static_cast<std::uint8_t>(ch)) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

std::string encode_state_file(const StateFile& file) {
  Image img;
  std::memset(static_cast<void*>(&img), 0, sizeof img);
  std::memcpy(img.magic, kMagic, sizeof kMagic);
  img.format_version = kStateFormatVersion;
  img.state_size = sizeof(EstimatorState);
  img.saved_utc_ns = file.saved_utc_ns;
  put(img.source, file.source);
  const std::size_t n = std::min(file.estimators.size(), kSavedEstimators);
  img.count = static_cast<std::uint32_t>(n);
  for (std::size_t i = 0; i < n; ++i) {
    put(img.entries[i].plugin, file.estimators[i].plugin);
    put(img.entries[i].version, file.estimators[i].version);
    img.entries[i].state = file.estimators[i].state;
  }
  std::string bytes(reinterpret_cast<const char*>(&img), sizeof img);
  img.crc = crc32(bytes);
  std::memcpy(bytes.data() + offsetof(Image, crc), &img.crc, sizeof img.crc);
  return bytes;
}

std::string decode_state_file(std::string_view bytes, StateFile& out) {
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    return "not an insd state file (no INSDSTAT header)";
  if (bytes.size() < offsetof(Image, crc))
    return "truncated: " + std::to_string(bytes.size()) + " bytes";
  Image img;
  std::memset(static_cast<void*>(&img), 0, sizeof img);
  std::memcpy(&img, bytes.data(), std::min(bytes.size(), sizeof img));
  if (img.format_version != kStateFormatVersion || img.state_size != sizeof(EstimatorState))
    return "state format version " + std::to_string(img.format_version) + " (" +
           std::to_string(img.state_size) + "-byte records); this insd reads version " +
           std::to_string(kStateFormatVersion) + " (" + std::to_string(sizeof(EstimatorState)) +
           "-byte records)";
  if (bytes.size() != sizeof img)
    return (bytes.size() < sizeof img ? "truncated: " : "too long: ") + std::to_string(bytes.size()) +
           " bytes, a state file has " + std::to_string(sizeof img);
  std::string zeroed(bytes);
  std::memset(zeroed.data() + offsetof(Image, crc), 0, sizeof img.crc);
  if (crc32(zeroed) != img.crc) return "corrupt: checksum mismatch";
  if (img.count > kSavedEstimators) return "corrupt: " + std::to_string(img.count) + " entries";
  bool names_ok = terminated(img.source);
  for (std::uint32_t i = 0; i < img.count; ++i)
    names_ok = names_ok && terminated(img.entries[i].plugin) && terminated(img.entries[i].version);
  if (!names_ok) return "corrupt: a name without its terminator";
  out = StateFile{};
  out.source = get(img.source);
  out.saved_utc_ns = img.saved_utc_ns;
  for (std::uint32_t i = 0; i < img.count; ++i)
    out.estimators.push_back(
        SavedEstimator{get(img.entries[i].plugin), get(img.entries[i].version), img.entries[i].state});
  return {};
}

std::string write_file_atomically(const std::string& path, std::string_view bytes) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0600);
  if (fd < 0) return "cannot create " + tmp + ": " + errno_text(errno);
  // fchmod: the umask must not leave a state file that others may rewrite.
  if (!write_all(fd, bytes) || ::fchmod(fd, 0600) != 0 || ::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    return "cannot write " + tmp + ": " + errno_text(e);
  }
  if (::close(fd) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    return "cannot write " + tmp + ": " + errno_text(e);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    return "cannot rename " + tmp + " to " + path + ": " + errno_text(e);
  }
  // The rename is durable only once the directory entry is on disk.
  const std::string dir = parent_dir(path);
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) return "cannot open " + dir + " to sync it: " + errno_text(errno);
  const bool synced = ::fsync(dfd) == 0;
  const int e = errno;
  ::close(dfd);
  if (!synced) return "cannot sync " + dir + ": " + errno_text(e);
  return {};
}

std::string read_state_file(const std::string& path, StateFile& out) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
  if (fd < 0) return "cannot open state file " + path + ": " + errno_text(errno);
  // The checks are on the opened file (fstat), so it cannot be swapped between check and read.
  struct stat st {};
  std::string why;
  if (::fstat(fd, &st) != 0)
    why = "cannot stat: " + errno_text(errno);
  else if (!S_ISREG(st.st_mode))
    why = "not a regular file";
  else if ((st.st_mode & (S_IWGRP | S_IWOTH)) != 0)
    why = "writable by group or others (chmod go-w " + path + ")";
  else if (st.st_uid != 0 && st.st_uid != ::geteuid())
    why = "owned by uid " + std::to_string(st.st_uid) + ", neither root nor this user";
  else if (st.st_size > 65536)
    why = "too long: " + std::to_string(st.st_size) + " bytes";
  std::string bytes;
  if (why.empty()) {
    bytes.resize(static_cast<std::size_t>(st.st_size));
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) {
        why = "cannot read: " + errno_text(errno);
        break;
      }
      if (n == 0) break;
      done += static_cast<std::size_t>(n);
    }
    bytes.resize(done);
  }
  ::close(fd);
  if (why.empty()) why = decode_state_file(bytes, out);
  return why.empty() ? std::string{} : "state file " + path + " refused: " + why;
}

const SavedEstimator* find_saved(const StateFile& file, std::string_view plugin,
                                 std::string_view version, std::string& why) {
  std::string has;
  for (const SavedEstimator& e : file.estimators) {
    if (e.plugin == plugin && e.version == version) return &e;
    has += (has.empty() ? "" : ", ") + e.plugin + " " + e.version;
  }
  why = "no state for estimator " + std::string(plugin) + " " + std::string(version) +
        " (the file has " + (has.empty() ? std::string("none") : has) + ")";
  return nullptr;
}

std::string implausible_state(const EstimatorState& s) {
  if ((s.valid & kStateGyroBias) && (!finite3(s.gyro_bias_rad_s) || std::abs(s.gyro_bias_rad_s[0]) > 1.0 ||
                                     std::abs(s.gyro_bias_rad_s[1]) > 1.0 || std::abs(s.gyro_bias_rad_s[2]) > 1.0))
    return "gyro bias not finite or beyond 1 rad/s";
  if ((s.valid & kStateAccelBias) && (!finite3(s.accel_bias_m_s2) || std::abs(s.accel_bias_m_s2[0]) > 5.0 ||
                                      std::abs(s.accel_bias_m_s2[1]) > 5.0 || std::abs(s.accel_bias_m_s2[2]) > 5.0))
    return "accelerometer bias not finite or beyond 5 m/s^2";
  if ((s.valid & kStateMagReference) && !(s.mag_ref_norm_uT > 1.0 && s.mag_ref_norm_uT < 1000.0 &&
                                          std::abs(s.mag_ref_dip_rad) <= M_PI / 2))
    return "magnetic reference out of range";
  return {};
}

}  // namespace insd::core
