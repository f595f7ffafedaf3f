// InvenSense MPU-9250 gyro + accelerometer, and the AK8963 magnetometer inside it, per the MPU-9250
// Product Specification rev 1.1 (PS), Register Map rev 1.6 (RM) and the AKM AK8963 data sheet.
// The AK8963 is reached directly at 0x0C once the MPU's I2C bypass is on, which configure() of the
// mpu9250 does; list the mpu9250 device before the ak8963.
#include "chip_driver.hpp"
#include "chips.hpp"

namespace insd::imu_io {
namespace {

using namespace detail;

constexpr std::uint8_t kSmplrtDiv = 0x19;    // rate = 1 kHz / (1 + div) while the DLPF is on (RM 4.4)
constexpr std::uint8_t kConfig = 0x1A;       // DLPF_CFG bits 2:0 (RM 4.5)
constexpr std::uint8_t kGyroConfig = 0x1B;   // GYRO_FS_SEL bits 4:3, FCHOICE_B bits 1:0 = 0
constexpr std::uint8_t kAccelConfig = 0x1C;  // ACCEL_FS_SEL bits 4:3
constexpr std::uint8_t kAccelConfig2 = 0x1D; // A_DLPF_CFG bits 2:0, ACCEL_FCHOICE_B bit 3 = 0
constexpr std::uint8_t kIntPinCfg = 0x37;    // bit 1 BYPASS_EN
constexpr std::uint8_t kIntEnable = 0x38;    // bit 0 RAW_RDY_EN
constexpr std::uint8_t kIntStatus = 0x3A;    // bit 0 RAW_DATA_RDY_INT
constexpr std::uint8_t kAccelXoutH = 0x3B;   // accel XYZ, temperature, gyro XYZ: 14 bytes big-endian
constexpr std::uint8_t kUserCtrl = 0x6A;     // bit 5 I2C_MST_EN must be 0 for the bypass
constexpr std::uint8_t kPwrMgmt1 = 0x6B;
constexpr std::uint8_t kPwrMgmt2 = 0x6C;
constexpr std::uint8_t kWhoAmI = 0x75;       // 0x71
constexpr double kGyroRange_dps[] = {250.0, 500.0, 1000.0, 2000.0};
constexpr double kGyroLsbPerDps[] = {131.0, 65.5, 32.8, 16.4};        // PS 3.1 "Sensitivity scale factor"
constexpr double kAccelRange_g[] = {2.0, 4.0, 8.0, 16.0};
constexpr double kAccelLsbPerG[] = {16384.0, 8192.0, 4096.0, 2048.0}; // PS 3.2 "Sensitivity scale factor"
constexpr double kGyroBandwidth_hz[] = {184.0, 92.0, 41.0, 20.0, 10.0, 5.0};     // DLPF_CFG 1..6 (RM 4.5)
constexpr double kAccelBandwidth_hz[] = {218.1, 99.0, 44.8, 21.2, 10.2, 5.05};   // A_DLPF_CFG 1..6 (RM 4.8)

class Mpu9250 final : public ChipDriver {
 public:
  Mpu9250()
      : ChipDriver({.name = "mpu9250", .roles = kRoleGyro | kRoleAccel, .default_address = 0x68, .id_reg = kWhoAmI,
                    .id_read = "WHO_AM_I read", .id = 0x71, .status_reg = kIntStatus, .ready_mask = 0x01}) {}

  Status configure_chip(I2cTransport& bus, const ChipSettings& s) override {
    const int gyro_fs = pick_at_least(s.gyro_range_dps, kGyroRange_dps, 3);
    if (gyro_fs < 0) return Status::error(fmt::format("{}: mpu9250 gyro range {} deg/s exceeds its +-2000 deg/s", where(bus, address_), s.gyro_range_dps));
    const int accel_fs = pick_at_least(s.accel_range_g, kAccelRange_g, 3);
    if (accel_fs < 0) return Status::error(fmt::format("{}: mpu9250 accel range {} g exceeds its +-16 g", where(bus, address_), s.accel_range_g));
    const double rate = s.rate_hz > 0.0 ? s.rate_hz : 100.0;
    const long div = std::lround(1000.0 / rate) - 1;
    const auto divider = static_cast<std::uint8_t>(div < 0 ? 0 : (div > 255 ? 255 : div));
    const int dlpf = s.lpf_hz > 0.0 ? pick_nearest(s.lpf_hz, kGyroBandwidth_hz)
                                    : pick_bandwidth_below(1000.0 / (divider + 1) / 2.0, kGyroBandwidth_hz);
    const int adlpf = pick_nearest(kGyroBandwidth_hz[dlpf], kAccelBandwidth_hz);
    applied_.gyro_range_dps = kGyroRange_dps[gyro_fs];
    applied_.accel_range_g = kAccelRange_g[accel_fs];
    applied_.rate_hz = 1000.0 / (divider + 1);
    applied_.lpf_hz = kGyroBandwidth_hz[dlpf];
    rad_s_per_lsb_ = kDegToRad / kGyroLsbPerDps[gyro_fs];
    m_s2_per_lsb_ = kStandardGravity_m_s2 / kAccelLsbPerG[accel_fs];
    const RegisterWrite writes[] = {
        {kPwrMgmt1, 0x01},  // wake, clock from the gyro PLL when ready (RM 4.28)
        {kPwrMgmt2, 0x00},  // all axes on
        {kConfig, static_cast<std::uint8_t>(dlpf + 1)},
        {kSmplrtDiv, divider},
        {kGyroConfig, static_cast<std::uint8_t>(gyro_fs << 3)},
        {kAccelConfig, static_cast<std::uint8_t>(accel_fs << 3)},
        {kAccelConfig2, static_cast<std::uint8_t>(adlpf + 1)},
        {kUserCtrl, 0x00},
        {kIntPinCfg, 0x02},  // BYPASS_EN: the AK8963 appears on the host bus at 0x0C
        {kIntEnable, 0x01},
    };
    return write_sequence(bus, address_, name(), writes);
  }

  I2cError read(I2cTransport& bus, ChipReading& out) override {
    std::uint8_t raw[14];
    if (I2cError e = bus.read_block(address_, kAccelXoutH, raw); e != I2cError::kOk) return e;
    // ACCEL_XOUT_H..ACCEL_ZOUT_L, TEMP_OUT_H/L, GYRO_XOUT_H..GYRO_ZOUT_L (RM 4.17-4.19)
    out.accel_saturated = axes_to_si(&raw[0], be16, 32767, m_s2_per_lsb_, out.accel_m_s2);
    out.gyro_saturated = axes_to_si(&raw[8], be16, 32767, rad_s_per_lsb_, out.gyro_rad_s);
    return I2cError::kOk;
  }

 private:
  double rad_s_per_lsb_ = 0.0;
  double m_s2_per_lsb_ = 0.0;
};

// ---- AK8963 (AK8963 data sheet sec. 8 "Registers") ----
constexpr std::uint8_t kWia = 0x00;    // 0x48
constexpr std::uint8_t kSt1 = 0x02;    // bit 0 DRDY
constexpr std::uint8_t kHxl = 0x03;    // HXL HXH HYL HYH HZL HZH ST2: reading ST2 ends the cycle
constexpr std::uint8_t kCntl1 = 0x0A;  // bit 4 BIT (16-bit output), MODE bits 3:0
constexpr std::uint8_t kAsax = 0x10;   // fuse ROM sensitivity adjustment X, Y, Z
constexpr std::uint8_t kModePowerDown = 0x00, kModeFuseRom = 0x0F;
constexpr std::uint8_t kModeContinuous8Hz = 0x02, kModeContinuous100Hz = 0x06;
constexpr double kUtPerLsb16 = 0.15;  // 16-bit output sensitivity (sec. 8.3.5 / Table 5.3)

class Ak8963 final : public ChipDriver {
 public:
  Ak8963()
      : ChipDriver({.name = "ak8963", .roles = kRoleMag, .default_address = 0x0C, .id_reg = kWia,
                    .id_read = "WIA read (is the mpu9250 bypass on?)", .id = 0x48, .status_reg = kSt1,
                    .ready_mask = 0x01}) {}

  Status configure_chip(I2cTransport& bus, const ChipSettings& s) override {
    if (s.mag_range_uT > 4912.0) return Status::error(fmt::format("{}: ak8963 range {} uT exceeds its +-4912 uT", where(bus, address_), s.mag_range_uT));
    applied_.mag_range_uT = 4912.0;
    const bool fast = !(s.rate_hz > 0.0 && s.rate_hz <= 8.0);
    applied_.rate_hz = fast ? 100.0 : 8.0;
    applied_.lpf_hz = 0.0;
    // Mode changes pass through power-down with a 100 us pause (sec. 6.4.1).
    const auto pause = [] { std::this_thread::sleep_for(std::chrono::microseconds(100)); };
    if (I2cError e = write_reg(bus, address_, kCntl1, kModePowerDown); e != I2cError::kOk) return bus_failure(bus, address_, name(), "power-down", e);
    pause();
    if (I2cError e = write_reg(bus, address_, kCntl1, kModeFuseRom); e != I2cError::kOk) return bus_failure(bus, address_, name(), "fuse ROM mode", e);
    pause();
    std::uint8_t asa[3];
    if (I2cError e = bus.read_block(address_, kAsax, asa); e != I2cError::kOk) return bus_failure(bus, address_, name(), "ASA read", e);
    for (int i = 0; i < 3; ++i)  // sec. 8.3.11: Hadj = H * ((ASA - 128) * 0.5 / 128 + 1)
      ut_per_lsb_[i] = kUtPerLsb16 * ((asa[i] - 128) * 0.5 / 128.0 + 1.0);
    if (I2cError e = write_reg(bus, address_, kCntl1, kModePowerDown); e != I2cError::kOk) return bus_failure(bus, address_, name(), "power-down", e);
    pause();
    const std::uint8_t mode = static_cast<std::uint8_t>(0x10 | (fast ? kModeContinuous100Hz : kModeContinuous8Hz));
    if (I2cError e = write_reg(bus, address_, kCntl1, mode); e != I2cError::kOk) return bus_failure(bus, address_, name(), "continuous mode", e);
    return Status::ok();
  }

  I2cError read(I2cTransport& bus, ChipReading& out) override {
    std::uint8_t raw[7];
    if (I2cError e = bus.read_block(address_, kHxl, raw); e != I2cError::kOk) return e;
    Vec3 m{};
    for (int i = 0; i < 3; ++i) m[i] = le16(&raw[2 * i]) * ut_per_lsb_[i];
    // PS sec. 9.1: the magnetometer's X is the accelerometer's Y, its Y their X, its Z opposite.
    // Deliver the MPU's accel/gyro frame so the source has one chip frame.
    out.mag_uT = {m[1], m[0], -m[2]};
    out.mag_saturated = (raw[6] & 0x08) != 0;  // ST2 HOFL: magnetic sensor overflow
    return I2cError::kOk;
  }

 private:
  double ut_per_lsb_[3] = {kUtPerLsb16, kUtPerLsb16, kUtPerLsb16};
};

}  // namespace

std::unique_ptr<ImuChip> make_mpu9250() { return std::make_unique<Mpu9250>(); }
std::unique_ptr<ImuChip> make_ak8963() { return std::make_unique<Ak8963>(); }

}  // namespace insd::imu_io
