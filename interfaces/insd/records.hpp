// insd records: the fixed-size, trivially copyable data that flows between stages.
//
// Every record crosses a lock-free ring by memcpy, so each one is trivially copyable and has a
// fixed size. Conventions (see README "Frames and units"):
//   - time: `t_ns` is CLOCK_MONOTONIC nanoseconds at acquisition (or the data set's own clock in a
//     replay); UTC, where known, is `utc_ns` (ns since the Unix epoch, 0 = unknown).
//   - navigation frame NED; body frame as the source delivers it after its mounting rotation
//     (FRD on a vehicle; a data set may declare the sensor's own axes).
//   - quaternions are Hamilton, scalar first (w, x, y, z); `q_nb` rotates body vectors into NED.
//   - angles in radians; degrees only at the edges (config files, console, eval tool).
//   - NaN marks a value that is not known.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace insd {

using Vec3 = std::array<double, 3>;
using Quat = std::array<double, 4>;  // w, x, y, z

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr Vec3 kNaN3{kNaN, kNaN, kNaN};

// kBaro came last (ABI 4) so the numbers, and so the kind_bit masks, of the older kinds stay.
enum class RecordKind : std::uint8_t { kImu = 0, kMag, kGnss, kTruth, kNav, kDiagnostics, kBaro, kCount };

constexpr std::uint32_t kind_bit(RecordKind k) { return 1u << static_cast<unsigned>(k); }
inline constexpr std::uint32_t kAllKinds = (1u << static_cast<unsigned>(RecordKind::kCount)) - 1u;

// ---------------------------------------------------------------------------------------------
// Sensor records (source -> estimator stage -> sinks)

enum ImuFlags : std::uint16_t {
  kImuGyroValid = 1u << 0,
  kImuAccelValid = 1u << 1,
  kImuGyroSaturated = 1u << 2,
  kImuAccelSaturated = 1u << 3,
};

struct ImuSample {
  std::int64_t t_ns = 0;        // acquisition time
  Vec3 gyro_rad_s{};            // angular rate of body w.r.t. inertial space, body frame
  Vec3 accel_m_s2{};            // specific force (reads -g on the down axis at rest), body frame
  std::uint32_t counter = 0;    // the sensor's sample counter (gaps = lost samples)
  std::uint16_t source_id = 0;  // index of the [[source]] table that produced it
  std::uint16_t flags = kImuGyroValid | kImuAccelValid;
};

enum MagFlags : std::uint16_t { kMagValid = 1u << 0, kMagSaturated = 1u << 1 };

struct MagSample {
  std::int64_t t_ns = 0;
  Vec3 mag_uT{};  // magnetic flux density, body frame
  std::uint32_t counter = 0;
  std::uint16_t source_id = 0;
  std::uint16_t flags = kMagValid;
};

enum BaroFlags : std::uint16_t { kBaroValid = 1u << 0 };

// A barometer's compensated reading (the chip's own calibration applied, as its datasheet says).
// Added in ABI 4.
struct BaroSample {
  std::int64_t t_ns = 0;            // acquisition time, CLOCK_MONOTONIC
  double pressure_pa = kNaN;        // static pressure
  double temperature_degc = kNaN;   // the sensor's die temperature (not the air's)
  std::uint32_t counter = 0;        // the source's sample counter (the mbed: of the IMU sample it came with)
  std::uint16_t source_id = 0;
  std::uint16_t flags = kBaroValid;
};

enum class FixType : std::uint8_t { kNone = 0, k2D = 2, k3D = 3 };

enum GnssFlags : std::uint8_t {
  kGnssHasVelocity = 1u << 0,   // speed and course are known
  kGnssHasUtcDate = 1u << 1,    // utc_ns includes a date (RMC/ZDA), not only time of day
  kGnssDifferential = 1u << 2,  // DGPS/SBAS/RTK
  kGnssHasVerticalVelocity = 1u << 3,  // vel_down_m_s is known (u-blox PUBX,00; no standard sentence has it)
};

struct GnssFix {
  std::int64_t t_ns = 0;    // monotonic time at which the epoch's first byte arrived
  std::int64_t utc_ns = 0;  // UTC time of the fix, ns since the Unix epoch (0 = unknown)
  double lat_deg = kNaN;    // WGS-84
  double lon_deg = kNaN;
  double alt_hae_m = kNaN;  // height above the WGS-84 ellipsoid
  double alt_msl_m = kNaN;  // height above mean sea level (GGA altitude)
  double speed_m_s = kNaN;  // speed over ground
  double course_deg = kNaN; // course over ground, from true north, clockwise
  double vel_down_m_s = kNaN;  // vertical velocity, positive down (NED); added in ABI 3
  float hdop = std::numeric_limits<float>::quiet_NaN();
  float vdop = std::numeric_limits<float>::quiet_NaN();
  float pdop = std::numeric_limits<float>::quiet_NaN();
  FixType fix_type = FixType::kNone;
  std::uint8_t gga_quality = 0;  // GGA fix quality field (0 invalid, 1 GPS, 2 DGPS, 4/5 RTK, 6 DR)
  std::uint8_t satellites = 0;   // satellites used
  std::uint8_t flags = 0;        // GnssFlags
  std::uint16_t source_id = 0;
  // Added in ABI 6. The fix's latency as its source knows it: t_ns minus the monotonic time of the
  // epoch the fix is valid at (a receiver computes an epoch, then sends it; gps_nmea stamps the
  // first byte, so its latency is real; the simulator stamps the epoch itself, 0). -1 = the source
  // does not know: the estimator uses its configured default.
  std::int64_t latency_ns = -1;
};

enum TruthFlags : std::uint16_t {
  kTruthHasAttitude = 1u << 0,
  kTruthHasPosition = 1u << 1,
  kTruthHasVelocity = 1u << 2,
  kTruthMoving = 1u << 3,  // BROAD's `moving` column: only these samples are scored
};

// The true state, from sources that know it (the simulator, a data set with ground truth).
// Always expressed like NavState: q_nb body -> NED, p_ned_m from the source's origin.
struct Truth {
  std::int64_t t_ns = 0;
  Quat q_nb{1.0, 0.0, 0.0, 0.0};
  Vec3 p_ned_m = kNaN3;
  Vec3 v_ned_m_s = kNaN3;
  std::uint16_t flags = 0;
  std::uint16_t source_id = 0;
};

// ---------------------------------------------------------------------------------------------
// Estimator output

// Health and control bits, PX4-style: a person debugging a flight reads these, not prose.
enum HealthFlags : std::uint32_t {
  kHealthInitialising = 1u << 0,      // not yet aligned
  kHealthAccelRejected = 1u << 1,     // last accelerometer update skipped (dynamic acceleration)
  kHealthAccelDownWeighted = 1u << 2, // accelerometer update de-weighted
  kHealthMagRejected = 1u << 3,       // magnetometer update skipped (disturbance)
  kHealthMagDisturbed = 1u << 4,      // field norm or dip away from the reference
  kHealthAtRest = 1u << 5,            // rest detected (fast gyro-bias learning, ZUPT)
  kHealthGnssRejected = 1u << 6,      // last GNSS update failed its innovation test
  kHealthDeadReckoning = 1u << 7,     // GNSS lost: position from the IMU alone
  kHealthNumericalFault = 1u << 8,    // non-finite state or covariance caught and reset
  kHealthCovarianceBound = 1u << 9,   // covariance hit its bound
  kHealthNoMag = 1u << 10,            // heading not observed by a magnetometer
};

enum NavValidity : std::uint32_t {
  kNavAttitudeValid = 1u << 0,
  kNavHeadingValid = 1u << 1,  // yaw is referenced (magnetometer or GNSS), not free-running
  kNavVelocityValid = 1u << 2,
  kNavPositionValid = 1u << 3,
  kNavUtcFromGnss = 1u << 4,   // utc_ns comes from GNSS time (else CLOCK_REALTIME)
};

// How the estimate was aligned (NavState::alignment); added in ABI 6.
enum class AlignmentKind : std::uint8_t {
  kNone = 0,         // not aligned yet (AlignmentWait says why)
  kStatic,           // at rest: gravity for tilt, the magnetometer (if any) for heading
  kGravityAveraged,  // gravity averaged through vibration (not a clean rest), magnetometer heading
  kGnssVelocity,     // in motion: GNSS velocity and course against the INS (fast enough)
  kGnssCourse,       // a ground vehicle: its GNSS course at low speed, with the sigma the speed allows
  kHandover,         // started from another estimator's state (failover, warm start)
  kAttitudeOnly,     // attitude estimators: gravity and magnetometer, no position to align
};

// Why an estimator has not aligned yet (NavState::alignment_wait bits); added in ABI 6.
enum AlignmentWait : std::uint8_t {
  kAlignWaitGnss = 1u << 0,     // no usable GNSS fix yet
  kAlignWaitHeading = 1u << 1,  // no heading source: no magnetometer and too slow for a course
  kAlignWaitGravity = 1u << 2,  // the specific force is not yet a steady enough gravity estimate
  kAlignWaitSpeed = 1u << 3,    // waits for motion (in-motion alignment needs GNSS speed)
};

inline constexpr int kEstimatorNameLen = 24;

struct NavState {
  std::int64_t t_ns = 0;    // validity time: the newest IMU sample the estimate includes
  std::int64_t utc_ns = 0;  // UTC of t_ns (kNavUtcFromGnss says where it came from)
  Quat q_nb{1.0, 0.0, 0.0, 0.0};  // attitude, body -> NED
  Vec3 euler_rad{};               // roll, pitch, yaw (ZYX); yaw from true north
  Vec3 rate_rad_s{};              // bias-corrected angular rate, body frame
  Vec3 v_ned_m_s = kNaN3;
  Vec3 p_ned_m = kNaN3;           // from the origin
  double lat_deg = kNaN, lon_deg = kNaN, alt_m = kNaN;  // WGS-84, ellipsoidal height
  double origin_lat_deg = kNaN, origin_lon_deg = kNaN, origin_alt_m = kNaN;
  // Added in ABI 5 (the UAV navigation and autopilot issues). Each NaN until its estimator knows it.
  double alt_msl_m = kNaN;  // height above mean sea level: alt_m minus the receiver's geoid separation
  // Height above the take-off point, positive up, in the barometer/INS's own relative frame (it does
  // not jump with a GNSS altitude; not the GNSS-tied altitude minus its take-off value).
  double height_above_takeoff_m = kNaN;
  double height_above_takeoff_var_m2 = kNaN;
  Vec3 wind_ned_m_s = kNaN3;  // estimated wind (air mass velocity over ground), NED; D is 0
  // Added in ABI 6 (the seed robot issue): the local position, as ROS's `odom` beside p_ned_m's
  // `map`. NED axes from the start point; continuous (it never jumps, also not at a GNSS
  // correction or a failover), tied to GNSS only through slow corrections: a vehicle at rest stays
  // put while its receiver wanders. NaN until the estimator keeps one.
  Vec3 odom_ned_m = kNaN3;
  Vec3 odom_var_m2 = kNaN3;  // its variance (relative to the start point), N, E, D
  Vec3 gyro_bias_rad_s{};
  Vec3 accel_bias_m_s2{};
  // Variances (1-sigma squared) of the estimate. Attitude: error angles about NED N, E, D axes.
  Vec3 att_var_rad2 = kNaN3;
  Vec3 vel_var_m2_s2 = kNaN3;
  Vec3 pos_var_m2 = kNaN3;      // N, E, D
  Vec3 gyro_bias_var = kNaN3;   // (rad/s)^2
  Vec3 accel_bias_var = kNaN3;  // (m/s^2)^2
  // Innovation test ratios of the last updates (> 1 means rejected), NaN when not used.
  float accel_test_ratio = std::numeric_limits<float>::quiet_NaN();
  float mag_test_ratio = std::numeric_limits<float>::quiet_NaN();
  float gnss_pos_test_ratio = std::numeric_limits<float>::quiet_NaN();
  float gnss_vel_test_ratio = std::numeric_limits<float>::quiet_NaN();
  std::uint32_t health = kHealthInitialising;  // HealthFlags
  std::uint32_t validity = 0;                  // NavValidity
  std::uint8_t active = 0;                     // 0 = primary estimator, 1 = fallback
  std::uint8_t failover_reason = 0;            // FailoverReason of the last switch
  std::uint16_t failovers = 0;                 // switches since start
  // Discontinuities of the published estimate since start (ABI 5): a failover or switch back, a
  // reinitialisation, a position reset. A consumer (PX4's EKF2: VehicleOdometry.reset_counter)
  // treats a change as "do not difference across this sample". Wraps at 256 as PX4's does.
  std::uint8_t reset_counter = 0;
  // Added in ABI 6: how the estimator aligned (AlignmentKind), or while it has not, why not yet
  // (AlignmentWait bits). A position estimator that publishes no position says so here.
  std::uint8_t alignment = 0;
  std::uint8_t alignment_wait = 0;
  char estimator[kEstimatorNameLen] = {};      // plugin name of the estimator that produced it
};

// ---------------------------------------------------------------------------------------------
// Diagnostics (once a second)

enum class FailoverReason : std::uint8_t {
  kNone = 0,
  kNonFinite,          // NaN/Inf in the state or covariance
  kQuaternionNorm,     // attitude quaternion not unit
  kCovariance,         // covariance not positive or not bounded
  kInnovations,        // innovation test ratios too high over the window
  kDisagreement,       // primary and fallback disagree beyond the configured angle
  kUpdateTime,         // the estimator's update took too long
  kForced,             // test hook or operator request
  kRecovered,          // switch back to the primary
};

inline constexpr int kLatencyBins = 24;  // log2 bins of nanoseconds: bin i holds [2^(i+7), 2^(i+8))

struct DeadlineStats {
  std::int64_t period_ns = 0;
  std::uint64_t cycles = 0;
  std::uint64_t misses = 0;            // cycles that ended after their deadline
  std::uint64_t skipped_periods = 0;   // periods skipped after an overrun (never bursted)
  std::uint64_t longest_miss_run = 0;
  std::int64_t wake_min_ns = 0, wake_mean_ns = 0, wake_max_ns = 0;  // actual - scheduled wake-up
  std::int64_t exec_min_ns = 0, exec_mean_ns = 0, exec_max_ns = 0;  // cycle execution time
  std::uint32_t wake_hist[kLatencyBins] = {};
  std::uint32_t exec_hist[kLatencyBins] = {};
};

enum StreamFlags : std::uint16_t {
  kStreamStale = 1u << 0,     // no record within its expected interval
  kStreamFinished = 1u << 1,  // source ended (replay exhausted) or sink stopped
  kStreamFailed = 1u << 2,    // plugin reported an error
  kStreamDegraded = 1u << 3,  // rate outside its expected band, timestamps jumping
  kStreamUnbalanced = 1u << 4,  // accounting broken: records_in != consumed + dropped + rejected
};

inline constexpr int kStreamNameLen = 24;

struct StreamStats {
  char name[kStreamNameLen] = {};
  std::uint64_t records_in = 0;   // pushed into the ring
  std::uint64_t consumed = 0;     // popped from the ring
  std::uint64_t dropped = 0;      // refused because the ring was full
  std::uint64_t malformed = 0;    // bad data: refused by the plugin (never pushed), or by the
                                  // runtime's value check (then also counted in `rejected`)
  float rate_hz = 0.0f;           // over the last report interval
  std::int64_t age_ns = -1;       // time since the newest record (-1 = none yet)
  std::uint16_t flags = 0;        // StreamFlags
  // Added in ABI 2. Accounting of a ring: records_in = consumed + dropped + rejected (+ still
  // queued while running; nothing is queued in the final Diagnostics of a run).
  std::uint64_t rejected = 0;       // refused by the runtime before its ring (bad values or time)
  std::uint64_t time_rejected = 0;  // of `rejected`: timestamp behind the stream's, or far ahead
  std::uint32_t stalls = 0;         // times the stream went stale
  std::uint32_t rate_faults = 0;    // times its rate left the band around the learned rate
  float learned_rate_hz = 0.0f;     // the stream's own rate, learned from its timestamps (0 = not yet)
};

inline constexpr int kMaxStreams = 8;

enum RealtimeFlags : std::uint8_t {
  kRtFifo = 1u << 0,         // estimator thread really runs under SCHED_FIFO
  kRtMemoryLocked = 1u << 1, // mlockall succeeded
  kRtAffinity = 1u << 2,     // CPU affinity applied
  kRtLockstep = 1u << 3,     // cycle follows the data's clock (deterministic replay/sim)
};

struct Diagnostics {
  std::int64_t t_ns = 0;
  DeadlineStats deadline{};
  StreamStats sources[kMaxStreams]{};
  StreamStats sinks[kMaxStreams]{};
  std::uint8_t n_sources = 0;
  std::uint8_t n_sinks = 0;
  std::uint8_t realtime = 0;        // RealtimeFlags
  std::uint8_t priority = 0;        // SCHED_FIFO priority obtained (0 = normal scheduling)
  std::uint8_t active = 0;          // 0 primary, 1 fallback
  std::uint8_t failover_reason = 0; // FailoverReason of the last switch
  std::uint16_t failovers = 0;
  std::uint32_t primary_health = 0;   // HealthFlags of the primary
  std::uint32_t fallback_health = 0;
  char primary[kEstimatorNameLen] = {};
  char fallback[kEstimatorNameLen] = {};
  // Added in ABI 2: exceptions caught from the estimators (each one makes it unhealthy).
  std::uint32_t primary_faults = 0;
  std::uint32_t fallback_faults = 0;
};

// ---------------------------------------------------------------------------------------------
// Ring envelopes

// What a source pushes: one sensor record, tagged.
struct SensorRecord {
  RecordKind kind = RecordKind::kImu;
  union {
    ImuSample imu;
    MagSample mag;
    GnssFix gnss;
    Truth truth;
    BaroSample baro;
  };
  SensorRecord() : imu{} {}
  static SensorRecord of(const ImuSample& s) { SensorRecord r; r.kind = RecordKind::kImu; r.imu = s; return r; }
  static SensorRecord of(const MagSample& s) { SensorRecord r; r.kind = RecordKind::kMag; r.mag = s; return r; }
  static SensorRecord of(const GnssFix& s) { SensorRecord r; r.kind = RecordKind::kGnss; r.gnss = s; return r; }
  static SensorRecord of(const Truth& s) { SensorRecord r; r.kind = RecordKind::kTruth; r.truth = s; return r; }
  static SensorRecord of(const BaroSample& s) { SensorRecord r; r.kind = RecordKind::kBaro; r.baro = s; return r; }
  std::int64_t t_ns() const {
    switch (kind) {
      case RecordKind::kImu: return imu.t_ns;
      case RecordKind::kMag: return mag.t_ns;
      case RecordKind::kGnss: return gnss.t_ns;
      case RecordKind::kBaro: return baro.t_ns;
      default: return truth.t_ns;
    }
  }
};

// What a sink receives: any record, tagged.
struct OutputRecord {
  RecordKind kind = RecordKind::kNav;
  union {
    ImuSample imu;
    MagSample mag;
    GnssFix gnss;
    Truth truth;
    NavState nav;
    Diagnostics diag;
    BaroSample baro;
  };
  OutputRecord() : nav{} {}
};

static_assert(std::is_trivially_copyable_v<ImuSample>);
static_assert(std::is_trivially_copyable_v<MagSample>);
static_assert(std::is_trivially_copyable_v<GnssFix>);
static_assert(std::is_trivially_copyable_v<Truth>);
static_assert(std::is_trivially_copyable_v<BaroSample>);
static_assert(std::is_trivially_copyable_v<NavState>);
static_assert(std::is_trivially_copyable_v<Diagnostics>);
static_assert(std::is_trivially_copyable_v<SensorRecord>);
static_assert(std::is_trivially_copyable_v<OutputRecord>);

}  // namespace insd
