// The mbed protocol: the DBC file and the C++ header describe the same frames, and encoding then
// decoding returns the value to within half a step, up to the scale limits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <cstdio>
#include <sstream>
#include <string>

#include "can/insd_mbed_protocol.hpp"
#include "mbed_traffic.hpp"

namespace insd::test {
namespace {

struct DbcSignal {
  std::uint32_t frame_id = 0;
  std::string frame;
  int start = 0, length = 0;
  bool little_endian = false, is_signed = false;
  double factor = 0, offset = 0, min = 0, max = 0;
  std::string unit;
  int dlc = 0;
};

// A small DBC reader: BO_ and SG_ lines, which is all this protocol uses. (sscanf, not
// std::regex: GCC 12's <regex> trips -Wmaybe-uninitialized in optimised sanitizer builds.)
std::map<std::string, DbcSignal> read_dbc(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::map<std::string, DbcSignal> out;
  std::string line, frame;
  std::uint32_t id = 0;
  int dlc = 0;
  while (std::getline(in, line)) {
    char name[64] = {}, unit[64] = {};
    unsigned bo_id = 0;
    int bo_dlc = 0;
    if (std::sscanf(line.c_str(), "BO_ %u %63[^:]: %d", &bo_id, name, &bo_dlc) == 3) {
      id = bo_id;
      frame = name;
      dlc = bo_dlc;
      continue;
    }
    if (line.rfind(" SG_", 0) != 0) continue;
    DbcSignal s;
    char order = 0, sign = 0;
    const int n = std::sscanf(line.c_str(), " SG_ %63s : %d|%d@%c%c (%lf,%lf) [%lf|%lf] \"%63[^\"]\"", name, &s.start,
                              &s.length, &order, &sign, &s.factor, &s.offset, &s.min, &s.max, unit);
    if (n < 9) {
      ADD_FAILURE() << "unparsed signal line: " << line;
      continue;
    }
    s.frame_id = id;
    s.frame = frame;
    s.dlc = dlc;
    s.little_endian = order == '1';
    s.is_signed = sign == '-';
    s.unit = unit;
    out[frame + "." + name] = s;
  }
  return out;
}

std::string dbc_path() {
  const char* src = std::getenv("INSD_SOURCE_DIR");
  return std::string(src ? src : ".") + "/interfaces/can/insd_mbed.dbc";
}

TEST(MbedProtocol, DbcAndHeaderDeclareTheSameSignals) {
  const auto dbc = read_dbc(dbc_path());
  ASSERT_EQ(dbc.size(), static_cast<std::size_t>(insd_mbed::kSignalCount));
  for (const insd_mbed::Signal& h : insd_mbed::kSignals) {
    const std::string key = std::string(h.frame) + "." + h.name;
    auto it = dbc.find(key);
    ASSERT_NE(it, dbc.end()) << key << " is in the header but not in the DBC";
    const DbcSignal& d = it->second;
    EXPECT_EQ(d.frame_id, h.frame_id) << key;
    EXPECT_EQ(d.dlc, insd_mbed::kFrameDlc) << key;
    EXPECT_EQ(d.start, h.start_bit) << key;
    EXPECT_EQ(d.length, h.length) << key;
    EXPECT_TRUE(d.little_endian) << key;
    EXPECT_EQ(d.is_signed, h.is_signed) << key;
    EXPECT_DOUBLE_EQ(d.factor, h.factor) << key;
    EXPECT_DOUBLE_EQ(d.offset, h.offset) << key;
    EXPECT_EQ(d.unit, h.unit) << key;
    // The DBC's physical range is what the raw bits can hold (scaled signals: exactly; enumerations
    // and counters may declare less).
    const double raw_min = h.is_signed ? -std::ldexp(1.0, h.length - 1) : 0.0;
    const double raw_max = h.is_signed ? std::ldexp(1.0, h.length - 1) - 1.0 : std::ldexp(1.0, h.length) - 1.0;
    EXPECT_GE(d.min, raw_min * h.factor + h.offset - 1e-9) << key;
    EXPECT_LE(d.max, raw_max * h.factor + h.offset + 1e-9) << key;
    if (h.factor != 1.0) {
      EXPECT_NEAR(d.min, raw_min * h.factor + h.offset, 1e-9) << key;
      EXPECT_NEAR(d.max, raw_max * h.factor + h.offset, 1e-9) << key;
    }
    EXPECT_LE(h.start_bit + h.length, 64) << key << " does not fit classic CAN's 8 bytes";
  }
}

TEST(MbedProtocol, SignalsOfOneFrameDoNotOverlap) {
  for (const insd_mbed::Signal& a : insd_mbed::kSignals)
    for (const insd_mbed::Signal& b : insd_mbed::kSignals) {
      if (&a == &b || a.frame_id != b.frame_id) continue;
      const bool overlap = a.start_bit < b.start_bit + b.length && b.start_bit < a.start_bit + a.length;
      EXPECT_FALSE(overlap) << a.frame << "." << a.name << " overlaps " << b.name;
    }
}

// Decode a frame the way a DBC tool would, from the DBC's own bit positions.
double dbc_decode(const DbcSignal& s, const can_frame& f) {
  std::uint64_t w = 0;
  for (int i = 7; i >= 0; --i) w = (w << 8) | f.data[i];
  std::uint64_t raw = (w >> s.start) & ((s.length == 64) ? ~0ull : ((1ull << s.length) - 1));
  double v = static_cast<double>(raw);
  if (s.is_signed && (raw >> (s.length - 1))) v -= std::ldexp(1.0, s.length);
  return v * s.factor + s.offset;
}

TEST(MbedProtocol, FramesEncodedByTheHeaderDecodeWithTheDbc) {
  const auto dbc = read_dbc(dbc_path());
  MbedSample s{.counter = 0xBEEF, .time_us = 0xFEDCBA98u, .gyro_rad_s = {1.234, -0.5, 30.0},
               .accel_m_s2 = {-150.0, 9.81, 0.005}, .mag_uT = Vec3{-1000.0, 48.25, 0.05}, .baro = std::nullopt};
  const auto frames = frames_of(s);
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(dbc_decode(dbc.at("IMU_TIME.Counter"), frames[0]), 0xBEEF);
  EXPECT_EQ(dbc_decode(dbc.at("IMU_TIME.TimeUs"), frames[0]), 0xFEDCBA98u);
  EXPECT_EQ(dbc_decode(dbc.at("IMU_TIME.MagInSample"), frames[0]), 1.0);
  EXPECT_NEAR(dbc_decode(dbc.at("IMU_GYRO.RateX"), frames[1]), 1.234, 0.0005);
  EXPECT_NEAR(dbc_decode(dbc.at("IMU_GYRO.RateZ"), frames[1]), 30.0, 0.0005);
  EXPECT_EQ(dbc_decode(dbc.at("IMU_GYRO.Counter"), frames[1]), 0xBEEF);
  EXPECT_NEAR(dbc_decode(dbc.at("IMU_ACCEL.AccelX"), frames[2]), -150.0, 0.0025);
  EXPECT_NEAR(dbc_decode(dbc.at("IMU_MAG.MagY"), frames[3]), 48.25, 0.025);
  const can_frame st = status_frame(123456, insd_mbed::kFaultMag, 7);
  EXPECT_EQ(dbc_decode(dbc.at("MBED_STATUS.UptimeMs"), st), 123456);
  EXPECT_EQ(dbc_decode(dbc.at("MBED_STATUS.Faults"), st), insd_mbed::kFaultMag);
  EXPECT_EQ(dbc_decode(dbc.at("MBED_STATUS.TxDropped"), st), 7);
  EXPECT_EQ(dbc_decode(dbc.at("MBED_STATUS.ProtocolVersion"), st), insd_mbed::kProtocolVersion);
}

TEST(MbedProtocol, BarometerFrameDecodesWithTheDbcAndRoundTripsToTheHundredthPascal) {
  const auto dbc = read_dbc(dbc_path());
  MbedSample s = mbed_sample(0x1234, 99);
  s.baro = {{100653.27, -12.34}};
  const auto frames = frames_of(s);
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(dbc_decode(dbc.at("IMU_TIME.BaroInSample"), frames[0]), 1.0);
  EXPECT_EQ(dbc_decode(dbc.at("IMU_TIME.MagInSample"), frames[0]), 0.0);
  EXPECT_EQ(frames[3].can_id, insd_mbed::kIdImuBaro);
  EXPECT_EQ(dbc_decode(dbc.at("IMU_BARO.Counter"), frames[3]), 0x1234);
  EXPECT_NEAR(dbc_decode(dbc.at("IMU_BARO.Pressure"), frames[3]), 100653.27, 0.005);
  EXPECT_NEAR(dbc_decode(dbc.at("IMU_BARO.Temperature"), frames[3]), -12.34, 0.005);
  for (double p : {0.0, 0.01, 1000.0, 31400.25, 100653.27, 120000.0, 42949672.95}) {
    insd_mbed::Baro in{.counter = 1, .pressure_pa = p, .temperature_degc = 85.0f}, out;
    std::uint8_t d[8];
    ASSERT_TRUE(insd_mbed::encode_baro(in, d)) << p;
    ASSERT_TRUE(insd_mbed::decode_baro(d, 8, out));
    EXPECT_NEAR(out.pressure_pa, p, 0.005 + 1e-9 * p) << p;
    EXPECT_NEAR(out.temperature_degc, 85.0f, 0.006f);
  }
  insd_mbed::Baro negative{.counter = 1, .pressure_pa = -5.0, .temperature_degc = 400.0f};
  std::uint8_t d[8];
  EXPECT_FALSE(insd_mbed::encode_baro(negative, d)) << "clamped, and said so";
  EXPECT_FALSE(insd_mbed::decode_baro(d, 7, negative)) << "a short frame";
}

class VectorRoundTrip : public ::testing::TestWithParam<std::uint32_t> {};

TEST_P(VectorRoundTrip, ReturnsEveryValueWithinHalfAStepUpToTheLimits) {
  const std::uint32_t id = GetParam();
  const int first = insd_mbed::vector_signals(id);
  ASSERT_GE(first, 0);
  const double step = insd_mbed::kSignals[first + 1].factor;
  const double lo = -32768 * step, hi = 32767 * step;
  for (double v : {lo, lo + step, -step, 0.0, step / 3.0, 1.0, hi - step, hi}) {
    insd_mbed::Vector3 in;
    in.counter = 65535;
    in.x = static_cast<float>(v);
    in.y = static_cast<float>(-v / 2.0);
    in.z = static_cast<float>(v / 3.0);
    std::uint8_t d[8];
    EXPECT_TRUE(insd_mbed::encode_vector(id, in, d)) << v;
    insd_mbed::Vector3 out;
    ASSERT_TRUE(insd_mbed::decode_vector(id, d, 8, out));
    EXPECT_EQ(out.counter, 65535);
    const double tol = step / 2.0 + std::fabs(v) * 1e-7;  // float storage of the physical value
    EXPECT_NEAR(out.x, v, tol);
    EXPECT_NEAR(out.y, -v / 2.0, tol);
    EXPECT_NEAR(out.z, v / 3.0, tol);
  }
}

TEST_P(VectorRoundTrip, ClampsBeyondTheLimitsAndSaysSo) {
  const std::uint32_t id = GetParam();
  const double step = insd_mbed::kSignals[insd_mbed::vector_signals(id) + 1].factor;
  insd_mbed::Vector3 in;
  in.x = static_cast<float>(40000 * step);
  in.y = static_cast<float>(-40000 * step);
  in.z = std::nanf("");
  std::uint8_t d[8];
  EXPECT_FALSE(insd_mbed::encode_vector(id, in, d));
  insd_mbed::Vector3 out;
  ASSERT_TRUE(insd_mbed::decode_vector(id, d, 8, out));
  EXPECT_NEAR(out.x, 32767 * step, step / 2);
  EXPECT_NEAR(out.y, -32768 * step, step / 2);
  EXPECT_EQ(out.z, 0.0f);
}

INSTANTIATE_TEST_SUITE_P(AllVectorFrames, VectorRoundTrip,
                         ::testing::Values(insd_mbed::kIdImuGyro, insd_mbed::kIdImuAccel, insd_mbed::kIdImuMag));

TEST(MbedProtocol, SampleTimeRoundTripsAtTheCounterAndClockLimits) {
  for (std::uint32_t t : {0u, 1u, 0x7FFFFFFFu, 0xFFFFFFFFu}) {
    insd_mbed::SampleTime in;
    in.counter = static_cast<std::uint16_t>(t);
    in.time_us = t;
    in.mag_in_sample = t & 1;
    in.accel_saturated = true;
    std::uint8_t d[8];
    insd_mbed::encode_sample_time(in, d);
    insd_mbed::SampleTime out;
    ASSERT_TRUE(insd_mbed::decode_sample_time(d, 8, out));
    EXPECT_EQ(out.counter, in.counter);
    EXPECT_EQ(out.time_us, t);
    EXPECT_EQ(out.mag_in_sample, in.mag_in_sample);
    EXPECT_TRUE(out.accel_saturated);
    EXPECT_FALSE(out.gyro_saturated);
  }
}

TEST(MbedProtocol, DecodersRejectAShortFrame) {
  std::uint8_t d[8] = {};
  insd_mbed::SampleTime t;
  insd_mbed::Vector3 v;
  insd_mbed::MbedStatus s;
  EXPECT_FALSE(insd_mbed::decode_sample_time(d, 6, t));
  EXPECT_FALSE(insd_mbed::decode_vector(insd_mbed::kIdImuGyro, d, 7, v));
  EXPECT_FALSE(insd_mbed::decode_status(d, 0, s));
  EXPECT_FALSE(insd_mbed::decode_vector(0x555, d, 8, v));
}

}  // namespace
}  // namespace insd::test
