// The barometer drivers: each datasheet's compensation against a worked example, then each
// driver end to end against its register (or command) model: identity, calibration read-out,
// configuration, the chip's rules about when data is there, and the pacing of reads.
#include <gtest/gtest.h>

#include "insd/imu_io/baro_chip.hpp"
#include "insd/imu_io/baro_compensation.hpp"
#include "sim_baro_chips.hpp"

namespace insd::test {
namespace {

using imu_io::BaroReading;
using imu_io::BaroSettings;
using imu_io::make_baro_chip;

constexpr std::int64_t kMs = 1'000'000;

// ---------------------------------------------------------------------------------------------
// Compensation formulas

TEST(Bmp280Compensation, MatchesTheDatasheetWorkedExample) {
  // BMP280 datasheet 3.12: the trimming parameters of SimBmp280::kExampleTrim, adc_T = 519888,
  // adc_P = 415148 -> t_fine = 128422, T = 25.08 degC, p = 100653.27 Pa. The datasheet's pressure
  // is its double-precision formula's; the 64-bit integer one it recommends (the driver's) gives
  // 25767233 / 256 = 100653.254 Pa, within its 1/256 Pa steps plus rounding of it.
  std::uint8_t regs[imu_io::kBmp280TrimBytes];
  for (std::size_t i = 0; i < SimBmp280::kExampleTrim.size(); ++i)
    put_le16(&regs[2 * i], static_cast<std::uint16_t>(SimBmp280::kExampleTrim[i] & 0xFFFF));
  const imu_io::Bmp280Trim trim = imu_io::bmp280_trim_from_registers(regs);
  EXPECT_EQ(trim.t1, 27504);
  EXPECT_EQ(trim.t3, -1000);
  EXPECT_EQ(trim.p8, -14600);
  const imu_io::Bmp280Result r = imu_io::bmp280_compensate(trim, 519888, 415148);
  EXPECT_EQ(r.t_fine, 128422);
  EXPECT_EQ(r.temperature_cdegc, 2508);
  EXPECT_NEAR(r.pressure_q24_8 / 256.0, 100653.27, 0.02);
}

TEST(Bmp280Compensation, ABlankTrimGivesNoPressureInsteadOfDividingByZero) {
  const imu_io::Bmp280Result r = imu_io::bmp280_compensate(imu_io::Bmp280Trim{}, 519888, 415148);
  EXPECT_EQ(r.pressure_q24_8, 0u);
}

TEST(Bmp388Compensation, MatchesAPublishedVectorOfARealChip) {
  // Bosch's BMP388 datasheet gives the formulas but no worked example. This vector is a real
  // chip's NVM, one raw measurement and its result, from the elixir-sensors/bmp3xx project's
  // tests (an independent implementation); the same numbers worked with exact rationals from
  // the datasheet's formulas give 30.49931445 degC and 100876.00635 Pa.
  const imu_io::Bmp388Calib c = imu_io::bmp388_calib_from_nvm(SimBmp388::kExampleNvm);
  EXPECT_DOUBLE_EQ(c.t1, 27427.0 * 256.0);                       // NVM_PAR_T1 / 2^-8
  EXPECT_DOUBLE_EQ(c.p1, (-164.0 - 16384.0) / 1048576.0);         // (NVM_PAR_P1 - 2^14) / 2^20
  EXPECT_DOUBLE_EQ(c.p11, -60.0 / 36893488147419103232.0);        // NVM_PAR_P11 / 2^65
  // Raw bytes 0x04..0x09 were 97 9F 6D 73 D8 85: pressure 0x6D9F97, temperature 0x85D873.
  const BaroReading r = imu_io::bmp388_compensate(c, 0x85D873, 0x6D9F97);
  EXPECT_NEAR(r.temperature_degc, 30.499314453874284, 1e-9);
  EXPECT_NEAR(r.pressure_pa, 100876.00634692199, 1e-6);
}

TEST(Ms5611Compensation, MatchesTheDatasheetExample) {
  // MS5611-01BA03 datasheet: C1..C6 = 40127 36924 23317 23282 33464 28312, D1 = 9085466,
  // D2 = 8569150 -> TEMP = 2007 (20.07 degC), P = 100009 (1000.09 mbar).
  imu_io::Ms5611Prom prom{};
  for (std::size_t i = 0; i < 6; ++i) prom[i + 1] = SimMs5611::kExampleC[i];
  const imu_io::Ms5611Result r = imu_io::ms5611_compensate(prom, 9085466, 8569150);
  EXPECT_EQ(r.temperature_cdegc, 2007);
  EXPECT_EQ(r.pressure_pa, 100009);
}

TEST(Ms5611Compensation, AppliesBothSecondOrderStepsWhenCold) {
  // The datasheet has no cold example. Worked by hand (exact integers, the datasheet's
  // formulas; a Python session, not this code): D2 = 7500000 gives dT = -1066784 and a
  // first-order TEMP of -1601 (below -15 degC, so both second-order steps apply): T2 = 529,
  // OFF2 = 32418002 + 71407, SENS2 = 16209001 + 56105, hence TEMP = -2130 and P = 91910.
  imu_io::Ms5611Prom prom{};
  for (std::size_t i = 0; i < 6; ++i) prom[i + 1] = SimMs5611::kExampleC[i];
  const imu_io::Ms5611Result r = imu_io::ms5611_compensate(prom, 9085466, 7500000);
  EXPECT_EQ(r.temperature_cdegc, -2130);
  EXPECT_EQ(r.pressure_pa, 91910);
}

TEST(Ms5611Crc, MatchesTheApplicationNoteExampleAndTheSimulatorsLongDivision) {
  // AN520's example PROM 0x3132 0x3334 ... 0x4500 has CRC 0xB.
  const imu_io::Ms5611Prom an520{0x3132, 0x3334, 0x3536, 0x3738, 0x3940, 0x4142, 0x4344, 0x4500};
  EXPECT_EQ(imu_io::ms5611_crc4(an520), 0xB);
  EXPECT_EQ(SimMs5611::crc4(an520), 0xB);
  std::uint32_t x = 12345;
  for (int trial = 0; trial < 200; ++trial) {
    imu_io::Ms5611Prom p{};
    for (auto& w : p) w = static_cast<std::uint16_t>((x = x * 1664525u + 1013904223u) >> 16);
    ASSERT_EQ(imu_io::ms5611_crc4(p), SimMs5611::crc4(p)) << "trial " << trial;
  }
}

// ---------------------------------------------------------------------------------------------
// BMP280 through the bus

TEST(Bmp280, ProbesResetsReadsTrimAndMeasuresInNormalMode) {
  SimI2cBus bus;
  SimBmp280 dev;
  bus.attach(0x76, dev);
  auto chip = make_baro_chip("bmp280");
  ASSERT_TRUE(chip->probe(bus, 0x76));
  ASSERT_TRUE(chip->configure(bus, BaroSettings{.address = 0x76, .rate_hz = 25.0}));
  EXPECT_EQ(dev.resets, 1);
  // 25 Hz = 40 ms: x8 pressure / x1 temperature takes at most 22.5 ms, x16 / x2 43.2 ms.
  EXPECT_EQ(dev.regs[0xF4], (1 << 5) | (4 << 2) | 0x03);
  EXPECT_EQ(dev.regs[0xF5] >> 5, 0) << "only the 0.5 ms standby fits 40 ms";
  EXPECT_DOUBLE_EQ(chip->applied().rate_hz, 25.0);

  BaroReading r;
  bool fresh = true;
  ASSERT_EQ(chip->poll(bus, 0, r, fresh), I2cError::kOk);
  EXPECT_FALSE(fresh) << "0x80000 after reset: nothing measured yet";
  dev.publish(519888, 415148);
  ASSERT_EQ(chip->poll(bus, 10 * kMs, r, fresh), I2cError::kOk);
  EXPECT_FALSE(fresh) << "next read is due 40 ms after the last";
  ASSERT_EQ(chip->poll(bus, 40 * kMs, r, fresh), I2cError::kOk);
  ASSERT_TRUE(fresh);
  EXPECT_NEAR(r.temperature_degc, 25.08, 1e-9);
  EXPECT_NEAR(r.pressure_pa, 100653.27, 0.02);
}

TEST(Bmp280, RefusesAnotherChipNamingWhatItRead) {
  SimI2cBus bus;
  SimBmp280 dev;
  dev.regs[0xD0] = 0x60;  // a BME280
  bus.attach(0x77, dev);
  const Status s = make_baro_chip("bmp280")->probe(bus, 0x77);
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("0x60"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("0x58"), std::string::npos) << s.message();
}

TEST(Bmp280, RefusesBlankTrimmingParameters) {
  SimI2cBus bus;
  SimBmp280 dev(std::array<std::int32_t, 12>{});
  bus.attach(0x76, dev);
  auto chip = make_baro_chip("bmp280");
  const Status s = chip->configure(bus, BaroSettings{.address = 0x76});
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("blank"), std::string::npos) << s.message();
}

// ---------------------------------------------------------------------------------------------
// BMP388 through the bus

TEST(Bmp388, ConfiguresTheFinestOversamplingTheRateAllowsAndWaitsForDataReady) {
  SimI2cBus bus;
  SimBmp388 dev;
  bus.attach(0x77, dev);
  auto chip = make_baro_chip("bmp388");
  ASSERT_TRUE(chip->probe(bus, 0x77));
  ASSERT_TRUE(chip->configure(bus, BaroSettings{.address = 0x77, .rate_hz = 50.0}));
  EXPECT_EQ(dev.resets, 1);
  EXPECT_EQ(dev.regs[0x1D], 2) << "200 / 2^2 = 50 Hz";
  EXPECT_EQ(dev.regs[0x1C], 0x03) << "x8 pressure / x1 temperature: 18.97 ms of a 20 ms period";
  EXPECT_EQ(dev.regs[0x1B], 0x33);
  EXPECT_EQ(dev.regs[0x02], 0) << "no conf_err";
  EXPECT_DOUBLE_EQ(chip->applied().rate_hz, 50.0);

  BaroReading r;
  bool fresh = true;
  ASSERT_EQ(chip->poll(bus, 0, r, fresh), I2cError::kOk);
  EXPECT_FALSE(fresh) << "drdy_press not set";
  dev.publish(0x85D873, 0x6D9F97);
  ASSERT_EQ(chip->poll(bus, 1 * kMs, r, fresh), I2cError::kOk);
  ASSERT_TRUE(fresh);
  EXPECT_NEAR(r.temperature_degc, 30.499314453874284, 1e-9);
  EXPECT_NEAR(r.pressure_pa, 100876.00634692199, 1e-6);
  EXPECT_EQ(dev.regs[0x03] & 0x60, 0) << "reading the data clears data-ready";
}

TEST(Bmp388, AtTheHighestRateOnlyTheLowestOversamplingFits) {
  SimI2cBus bus;
  SimBmp388 dev;
  bus.attach(0x76, dev);
  auto chip = make_baro_chip("bmp388");
  ASSERT_TRUE(chip->configure(bus, BaroSettings{.address = 0x76, .rate_hz = 200.0}));
  EXPECT_EQ(dev.regs[0x1D], 0);
  EXPECT_EQ(dev.regs[0x1C], 0x00) << "x1 / x1: 4.83 ms of 5 ms";
  EXPECT_EQ(dev.regs[0x02], 0);
}

TEST(Bmp388, RefusesAnotherChip) {
  SimI2cBus bus;
  SimBmp388 dev;
  dev.regs[0x00] = 0x60;  // a BMP390
  bus.attach(0x77, dev);
  EXPECT_FALSE(make_baro_chip("bmp388")->probe(bus, 0x77));
}

// ---------------------------------------------------------------------------------------------
// MS5611 through the bus

struct Ms5611Rig {
  SimI2cBus bus;
  SimMs5611 dev;
  std::int64_t now_ns = 0;
  std::unique_ptr<imu_io::BaroChip> chip = make_baro_chip("ms5611");
  Ms5611Rig() {
    dev.clock_ns = [this] { return now_ns; };
    bus.attach(0x77, dev);
  }
  bool poll_at(std::int64_t t_ns, BaroReading& r) {
    now_ns = t_ns;
    bool fresh = false;
    EXPECT_EQ(chip->poll(bus, t_ns, r, fresh), I2cError::kOk);
    return fresh;
  }
};

TEST(Ms5611, ProbesByResetAndPromCrcAndConvertsD1ThenD2) {
  Ms5611Rig m;
  ASSERT_TRUE(m.chip->probe(m.bus, 0x77));
  ASSERT_TRUE(m.chip->configure(m.bus, BaroSettings{.address = 0x77, .rate_hz = 50.0}));
  EXPECT_EQ(m.dev.resets, 1) << "configure() reuses the PROM its probe read";
  BaroReading r;
  EXPECT_FALSE(m.poll_at(0, r));
  ASSERT_EQ(m.dev.commands.back(), 0x48) << "D1 at OSR 4096: two 9.04 ms conversions fit 20 ms";
  EXPECT_FALSE(m.poll_at(5 * kMs, r)) << "still converting: no ADC read yet";
  EXPECT_EQ(m.dev.commands.back(), 0x48);
  EXPECT_FALSE(m.poll_at(10 * kMs, r));
  EXPECT_EQ(m.dev.commands.back(), 0x58) << "D1 read, D2 started";
  ASSERT_TRUE(m.poll_at(20 * kMs, r));
  EXPECT_DOUBLE_EQ(r.temperature_degc, 20.07);
  EXPECT_DOUBLE_EQ(r.pressure_pa, 100009.0);
  EXPECT_EQ(m.dev.conversions, 2);
  EXPECT_FALSE(m.poll_at(21 * kMs, r));
  EXPECT_EQ(m.dev.conversions, 3) << "cycles start every 20 ms: the next D1 is due from 20 ms on";
  EXPECT_FALSE(m.poll_at(25 * kMs, r));
  EXPECT_EQ(m.dev.conversions, 3) << "no new command while D1 converts";
}

TEST(Ms5611, AConversionReadTooEarlyReadsZeroAndTheCycleStartsAgain) {
  Ms5611Rig m;
  ASSERT_TRUE(m.chip->configure(m.bus, BaroSettings{.address = 0x77, .rate_hz = 50.0}));
  BaroReading r;
  EXPECT_FALSE(m.poll_at(0, r));
  m.dev.command(0x1E);  // the chip lost its conversion (brown-out reset)
  EXPECT_FALSE(m.poll_at(10 * kMs, r));
  EXPECT_NE(m.dev.commands.back(), 0x58) << "a zero D1 is not used";
  EXPECT_FALSE(m.poll_at(20 * kMs, r));
  EXPECT_EQ(m.dev.commands.back(), 0x48) << "a new D1 conversion";
  EXPECT_FALSE(m.poll_at(30 * kMs, r));
  EXPECT_TRUE(m.poll_at(40 * kMs, r));
  EXPECT_DOUBLE_EQ(r.pressure_pa, 100009.0);
}

TEST(Ms5611, RefusesAPromWhoseCrcDoesNotCheck) {
  Ms5611Rig m;
  m.dev.prom[3] ^= 0x0100;  // one flipped bit in C3
  const Status s = m.chip->probe(m.bus, 0x77);
  ASSERT_FALSE(s);
  EXPECT_NE(s.message().find("CRC"), std::string::npos) << s.message();
}

TEST(Ms5611, RefusesAnEmptyBusAddress) {
  SimI2cBus bus;
  EXPECT_FALSE(make_baro_chip("ms5611")->probe(bus, 0x77));
}

}  // namespace
}  // namespace insd::test
