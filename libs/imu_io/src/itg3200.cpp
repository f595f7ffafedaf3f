// InvenSense ITG-3200 three-axis gyroscope (SparkFun 6DOF Digital board), per the ITG-3200 Product
// Specification rev 1.4 (PS-ITG-3200A). Register numbers from section 8 "Register map".
#include "chip_driver.hpp"
#include "chips.hpp"

namespace insd::imu_io {
namespace {

using namespace detail;

constexpr std::uint8_t kWhoAmI = 0x00;      // bits 6:1 hold the I2C address 0x68 >> 1 (sec. 8.1)
constexpr std::uint8_t kSmplrtDiv = 0x15;   // Fsample = Finternal / (div + 1)  (sec. 8.2)
constexpr std::uint8_t kDlpfFs = 0x16;      // FS_SEL bits 4:3, DLPF_CFG bits 2:0 (sec. 8.3)
constexpr std::uint8_t kIntCfg = 0x17;
constexpr std::uint8_t kIntStatus = 0x1A;   // bit 0 RAW_DATA_RDY (sec. 8.5)
constexpr std::uint8_t kGyroXoutH = 0x1D;   // X, Y, Z, big-endian (sec. 8.6)
constexpr std::uint8_t kPwrMgm = 0x3E;
constexpr std::uint8_t kFsSel2000 = 3u << 3;  // the only documented full scale: +-2000 deg/s
constexpr double kLsbPerDegS = 14.375;        // sec. 3.1 "Sensitivity scale factor"
// DLPF_CFG 0..6 bandwidths (sec. 8.3, table): 0 runs the internal clock at 8 kHz, the others 1 kHz.
constexpr double kBandwidth_hz[] = {256.0, 188.0, 98.0, 42.0, 20.0, 10.0, 5.0};

class Itg3200 final : public ChipDriver {
 public:
  // WHO_AM_I: bit 0 is undefined and bit 7 reserved, so only bits 6:1 are compared.
  Itg3200()
      : ChipDriver({.name = "itg3200", .roles = kRoleGyro, .default_address = 0x68, .id_reg = kWhoAmI,
                    .id_read = "WHO_AM_I read", .id = 0x68, .id_mask = 0x7E, .status_reg = kIntStatus,
                    .ready_mask = 0x01}) {}

  Status configure_chip(I2cTransport& bus, const ChipSettings& s) override {
    if (s.gyro_range_dps > 2000.0) return Status::error(fmt::format("{}: itg3200 range {} deg/s exceeds its +-2000 deg/s", where(bus, address_), s.gyro_range_dps));
    applied_.gyro_range_dps = 2000.0;
    const double rate = s.rate_hz > 0.0 ? s.rate_hz : 100.0;
    const int dlpf = s.lpf_hz > 0.0 ? pick_nearest(s.lpf_hz, kBandwidth_hz) : pick_bandwidth_below(rate / 2.0, kBandwidth_hz);
    const double internal_hz = dlpf == 0 ? 8000.0 : 1000.0;
    const long div = std::lround(internal_hz / rate) - 1;
    const auto divider = static_cast<std::uint8_t>(div < 0 ? 0 : (div > 255 ? 255 : div));
    applied_.rate_hz = internal_hz / (divider + 1);
    applied_.lpf_hz = kBandwidth_hz[dlpf];
    const RegisterWrite writes[] = {
        {kPwrMgm, 0x01},  // clock from the X gyro PLL: more stable than the internal oscillator (sec. 8.9)
        {kSmplrtDiv, divider},
        {kDlpfFs, static_cast<std::uint8_t>(kFsSel2000 | dlpf)},
        {kIntCfg, 0x01},  // RAW_RDY_EN: keep the data-ready status bit updated
    };
    return write_sequence(bus, address_, name(), writes);
  }

  I2cError read(I2cTransport& bus, ChipReading& out) override {
    std::uint8_t raw[6];
    if (I2cError e = bus.read_block(address_, kGyroXoutH, raw); e != I2cError::kOk) return e;
    out.gyro_saturated = axes_to_si(raw, be16, 32767, kDegToRad / kLsbPerDegS, out.gyro_rad_s);
    return I2cError::kOk;
  }
};

}  // namespace

std::unique_ptr<ImuChip> make_itg3200() { return std::make_unique<Itg3200>(); }

}  // namespace insd::imu_io
