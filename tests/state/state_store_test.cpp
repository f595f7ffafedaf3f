// The state file on its own: format round trip, every refusal, the atomic write, the seqlock.
#include "insd/core/state_store.hpp"

#include <gtest/gtest.h>

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include "../eval/temp_dir.hpp"
#include "insd/core/latest_value.hpp"

using namespace insd;
using namespace insd::core;
using insd::test::TempDir;

namespace {

EstimatorState learnt(double bx) {
  EstimatorState s;
  s.valid = kStateGyroBias | kStateMagReference;
  s.t_ns = 123'456'789;
  s.gyro_bias_rad_s = {bx, -0.002, 0.003};
  s.mag_ref_norm_uT = 48.5;
  s.mag_ref_dip_rad = 0.35;
  return s;
}

StateFile sample_file() {
  StateFile f;
  f.source = "sim/imu random_seed=1";
  f.saved_utc_ns = 1'700'000'000'000'000'000;
  f.estimators.push_back({"ekf", "1.0", learnt(0.01)});
  f.estimators.push_back({"complementary", "1.0", learnt(0.02)});
  return f;
}

// A file in the scratch folder.
std::string in(const TempDir& dir, const char* name) { return (dir.path() / name).string(); }

void write_raw(const std::string& path, const std::string& bytes, mode_t mode = 0600) {
  std::ofstream(path, std::ios::binary) << bytes;
  chmod(path.c_str(), mode);
}

std::size_t entries_in(const std::string& dir) {
  std::size_t n = 0;
  DIR* d = opendir(dir.c_str());
  while (dirent* e = readdir(d))
    if (e->d_name[0] != '.') ++n;
  closedir(d);
  return n;
}

}  // namespace

TEST(StateFile, RoundTripsEveryField) {
  const StateFile in = sample_file();
  StateFile out;
  ASSERT_EQ(decode_state_file(encode_state_file(in), out), "");
  EXPECT_EQ(out.source, in.source);
  EXPECT_EQ(out.saved_utc_ns, in.saved_utc_ns);
  ASSERT_EQ(out.estimators.size(), 2u);
  EXPECT_EQ(out.estimators[1].plugin, "complementary");
  EXPECT_EQ(out.estimators[1].version, "1.0");
  EXPECT_EQ(out.estimators[1].state.gyro_bias_rad_s, in.estimators[1].state.gyro_bias_rad_s);
  EXPECT_EQ(out.estimators[0].state.mag_ref_dip_rad, 0.35);
  EXPECT_EQ(out.estimators[0].state.valid, kStateGyroBias | kStateMagReference);
}

TEST(StateFile, RefusesAFlippedBitAsCorrupt) {
  std::string bytes = encode_state_file(sample_file());
  for (std::size_t at : {std::size_t{40}, bytes.size() / 2, bytes.size() - 1}) {
    std::string bad = bytes;
    bad[at] = static_cast<char>(bad[at] ^ 0x10);
    StateFile out;
    EXPECT_NE(decode_state_file(bad, out).find("checksum"), std::string::npos) << "byte " << at;
  }
}

TEST(StateFile, RefusesTruncatedAndOverlongFiles) {
  const std::string bytes = encode_state_file(sample_file());
  StateFile out;
  EXPECT_NE(decode_state_file(bytes.substr(0, bytes.size() - 8), out).find("truncated"), std::string::npos);
  EXPECT_NE(decode_state_file(bytes.substr(0, 20), out).find("truncated"), std::string::npos);
  EXPECT_NE(decode_state_file(bytes + "x", out).find("too long"), std::string::npos);
  EXPECT_NE(decode_state_file("", out).find("not an insd state file"), std::string::npos);
}

TEST(StateFile, RefusesOtherMagicAndOtherFormatVersion) {
  std::string bytes = encode_state_file(sample_file());
  StateFile out;
  std::string other = bytes;
  other[0] = 'X';
  EXPECT_NE(decode_state_file(other, out).find("not an insd state file"), std::string::npos);
  std::string newer = bytes;
  newer[8] = static_cast<char>(kStateFormatVersion + 1);  // the format version, little-endian
  EXPECT_NE(decode_state_file(newer, out).find("format version"), std::string::npos);
}

TEST(StateFile, FindsOnlyTheSamePluginAtTheSameVersion) {
  const StateFile f = sample_file();
  std::string why;
  ASSERT_NE(find_saved(f, "complementary", "1.0", why), nullptr);
  EXPECT_EQ(find_saved(f, "complementary", "1.0", why)->state.gyro_bias_rad_s[0], 0.02);
  EXPECT_EQ(find_saved(f, "ekf", "2.0", why), nullptr);
  EXPECT_NE(why.find("ekf 1.0"), std::string::npos) << why;  // says what the file has
  EXPECT_EQ(find_saved(f, "madgwick", "1.0", why), nullptr);
}

TEST(StateFile, Crc32IsTheIeeeOne) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926u);  // the standard check value
}

TEST(StateFileIo, AtomicWriteLeavesOnlyTheFileOwnerReadable) {
  TempDir dir;
  const std::string path = in(dir, "state.bin");
  ASSERT_EQ(write_file_atomically(path, encode_state_file(sample_file())), "");
  ASSERT_EQ(write_file_atomically(path, encode_state_file(sample_file())), "");  // replaces
  EXPECT_EQ(entries_in(dir.path().string()), 1u);  // no temporary left behind
  struct stat st {};
  ASSERT_EQ(stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  StateFile out;
  EXPECT_EQ(read_state_file(path, out), "");
  EXPECT_EQ(out.estimators.size(), 2u);
}

TEST(StateFileIo, FailedWriteKeepsThePreviousFile) {
  TempDir dir;
  const std::string path = in(dir, "state.bin");
  ASSERT_EQ(write_file_atomically(path, encode_state_file(sample_file())), "");
  const std::string err = write_file_atomically(in(dir, "missing/state.bin"), "x");
  EXPECT_NE(err.find("missing/state.bin"), std::string::npos) << err;
  StateFile out;
  EXPECT_EQ(read_state_file(path, out), "");
}

TEST(StateFileIo, RefusesGroupOrWorldWritableFilesNamingThem) {
  TempDir dir;
  for (mode_t mode : {mode_t{0620}, mode_t{0602}, mode_t{0666}}) {
    const std::string path = in(dir, "state.bin");
    write_raw(path, encode_state_file(sample_file()), mode);
    StateFile out;
    const std::string why = read_state_file(path, out);
    EXPECT_NE(why.find(path), std::string::npos) << why;
    EXPECT_NE(why.find("writable by group or others"), std::string::npos) << why;
  }
}

TEST(StateFileIo, RefusesSomethingThatIsNotARegularFile) {
  TempDir dir;
  StateFile out;
  EXPECT_NE(read_state_file(dir.path().string(), out).find("not a regular file"), std::string::npos);
  const std::string link = in(dir, "link");
  write_raw(in(dir, "real"), encode_state_file(sample_file()));
  ASSERT_EQ(symlink(in(dir, "real").c_str(), link.c_str()), 0);
  EXPECT_NE(read_state_file(link, out), "");  // a symlink could point anywhere: not followed
}

TEST(LatestValue, ReaderSeesNothingBeforeTheFirstStoreThenTheNewest) {
  LatestValue<EstimatorState> v;
  EstimatorState out;
  std::uint64_t version = 0;
  EXPECT_FALSE(v.load(out, version));
  v.store(learnt(0.1));
  v.store(learnt(0.2));
  ASSERT_TRUE(v.load(out, version));
  EXPECT_EQ(out.gyro_bias_rad_s[0], 0.2);
  EXPECT_EQ(version, 2u);
}

// A reader racing a writer never sees a torn value: every field of a copy comes from one store.
TEST(LatestValue, ConcurrentReaderNeverSeesATornValue) {
  LatestValue<EstimatorState> v;
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (int i = 1; i <= 20000; ++i) {
      EstimatorState s;
      s.t_ns = i;
      s.gyro_bias_rad_s = {double(i), double(i), double(i)};
      s.mag_ref_norm_uT = double(i);
      v.store(s);
    }
    done.store(true);
  });
  std::uint64_t torn = 0, reads = 0;
  while (!done.load()) {
    EstimatorState s;
    std::uint64_t version = 0;
    if (!v.load(s, version)) continue;
    ++reads;
    const double i = static_cast<double>(s.t_ns);
    if (s.gyro_bias_rad_s[0] != i || s.gyro_bias_rad_s[2] != i || s.mag_ref_norm_uT != i) ++torn;
  }
  writer.join();
  EXPECT_EQ(torn, 0u) << "of " << reads << " reads";
}
