// The motor currents' field at a multirotor's magnetometer (issue 17, item 4): learnt against the
// INS's attitude with the body-z specific force as the thrust proxy, removed before the heading
// update (motor_field_compensation.hpp, InsFilter::on_mag).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include <toml++/toml.h>

#include "insd/ins/ins_estimator.hpp"
#include "insd/ins/ins_options.hpp"
#include "insd/ins/motor_field_compensation.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "uav_flight_runner.hpp"

namespace insd::ins {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
using navmath::deg_to_rad;
using navmath::rad_to_deg;

constexpr double kG = 9.80665;
const Vector3d kFieldNed(21.4, 1.2, 43.3);

// Hover-like flight: yaw sweeping, tilt of a few degrees, thrust between 0.8 and 1.3, every
// reading the reference through the true attitude plus c r plus white noise. The first
// MotorFieldParams::settle_s (30 s) of it teach nothing.
struct Synthetic {
  Vector3d c_uT;
  double noise_uT = 0.4;
};

MotorFieldCompensation learnt_on(const Synthetic& s, double seconds, double yaw_span_deg) {
  MotorFieldCompensation m;
  m.configure({});
  m.set_site_reference(kFieldNed);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, s.noise_uT);
  const double dt = 0.01;
  for (int i = 0; i < static_cast<int>(seconds / dt); ++i) {
    const double t = i * dt;
    const double r = 1.05 + 0.25 * std::sin(0.7 * t);
    const Quaterniond q = navmath::quat_from_euler(deg_to_rad(3.0 * std::sin(0.3 * t)), deg_to_rad(-4.0),
                                                   deg_to_rad(yaw_span_deg * std::sin(0.05 * t)));
    m.observe_thrust(dt, Vector3d(0.0, 0.0, -r * kG), false, kG);
    const Vector3d mag = q.conjugate() * kFieldNed + s.c_uT * m.thrust_ratio() + Vector3d(n(rng), n(rng), n(rng));
    m.learn(dt, q, mag, 1e-6);
  }
  return m;
}

TEST(MotorFieldCompensation, LearnsTheBodyVectorPerUnitThrust) {
  const Synthetic s{.c_uT = Vector3d(3.0, -2.0, 5.0)};
  const MotorFieldCompensation m = learnt_on(s, 300.0, 90.0);
  EXPECT_LT((m.coefficient_uT() - s.c_uT).cwiseAbs().maxCoeff(), 0.1) << m.coefficient_uT().transpose();
  // Learnt: what is left of the field moves the heading by about a degree (the learner assumes a
  // degree of tilt error correlated over 10 s, against the coefficients' random walk).
  EXPECT_LT(rad_to_deg(std::sqrt(m.heading_var_rad2(Quaterniond::Identity()))), 1.5);
}

// At one heading, the field's norm and dip cannot tell the part across the horizontal field (the
// one that turns the heading): it stays unknown and the magnetometer's heading stays de-weighted.
TEST(MotorFieldCompensation, WithoutYawTheHeadingPartStaysUnknown) {
  const Synthetic s{.c_uT = Vector3d(3.0, -2.0, 5.0)};
  const MotorFieldCompensation m = learnt_on(s, 90.0, 0.0);
  EXPECT_NEAR(m.coefficient_uT().z(), s.c_uT.z(), 0.2);  // down: seen at any heading
  EXPECT_NEAR(m.coefficient_uT().x(), s.c_uT.x(), 0.2);  // along the field (heading north)
  const MotorFieldCompensation yawing = learnt_on(s, 90.0, 90.0);
  EXPECT_GT(m.heading_var_rad2(Quaterniond::Identity()), 4.0 * yawing.heading_var_rad2(Quaterniond::Identity()));
}

TEST(MotorFieldCompensation, UnlearntItDeWeightsTheHeadingInTheAirOnly) {
  MotorFieldCompensation m;
  m.configure({});
  m.set_site_reference(kFieldNed);
  m.observe_thrust(0.01, Vector3d(0.0, 0.0, -kG), true, kG);  // at rest: motors stopped
  EXPECT_EQ(m.thrust_ratio(), 0.0);
  EXPECT_EQ(m.heading_var_rad2(Quaterniond::Identity()), 0.0);
  EXPECT_EQ(m.compensate(Vector3d(1.0, 2.0, 3.0)), Vector3d(1.0, 2.0, 3.0));
  m.observe_thrust(0.01, Vector3d(0.0, 0.0, -kG), false, kG);  // hovering
  EXPECT_NEAR(m.thrust_ratio(), 1.0, 1e-12);
  // 10 uT of prior across a 21 uT horizontal field: tens of degrees, the magnetometer all but off.
  EXPECT_GT(rad_to_deg(std::sqrt(m.heading_var_rad2(Quaterniond::Identity()))), 20.0);
}

TEST(MotorFieldCompensation, AFieldTheMotorsCannotMakeIsNotLearnt) {
  MotorFieldCompensation m = learnt_on({.c_uT = Vector3d(1.0, 1.0, 1.0)}, 60.0, 60.0);
  const Vector3d before = m.coefficient_uT();
  ASSERT_GT(before.norm(), 0.5);  // it has been learning
  // A 60 uT disturbance (a car beside the landing spot) while hovering level at north.
  m.observe_thrust(0.01, Vector3d(0.0, 0.0, -kG), false, kG);
  const Vector3d mag = kFieldNed + Vector3d(60.0, 0.0, 0.0) + before * m.thrust_ratio();
  EXPECT_FALSE(m.learn(0.01, Quaterniond::Identity(), mag, 1e-6));
  EXPECT_EQ(m.coefficient_uT(), before);
}

// Nothing is learnt until the motors have run for settle_s without a stop (the INS's tilt after
// take-off is degrees off while its covariance says less); a landing starts the clock again.
TEST(MotorFieldCompensation, NothingIsLearntUntilTheMotorsHaveRunForTheSettleTime) {
  MotorFieldCompensation m;
  const MotorFieldParams p{};
  m.configure(p);
  m.set_site_reference(kFieldNed);
  const Vector3d c(3.0, -2.0, 5.0);
  const double dt = 0.01;
  auto fly = [&](double seconds) {
    int learnt = 0;
    for (int i = 0; i < static_cast<int>(seconds / dt); ++i) {
      m.observe_thrust(dt, Vector3d(0.0, 0.0, -kG), false, kG);
      learnt += m.learn(dt, Quaterniond::Identity(), kFieldNed + c * m.thrust_ratio(), 1e-6) ? 1 : 0;
    }
    return learnt;
  };
  EXPECT_EQ(fly(p.settle_s - 1.0), 0);
  EXPECT_EQ(m.coefficient_uT(), Vector3d::Zero());
  EXPECT_GT(fly(2.0), 0);
  EXPECT_FALSE(m.coefficient_uT().isZero());
  m.observe_thrust(dt, Vector3d(0.0, 0.0, -kG), true, kG);  // landed: motors stopped
  EXPECT_FALSE(m.settled());
  EXPECT_EQ(fly(p.settle_s - 1.0), 0);
}

// However large the residual, one sample moves the coefficient by at most max_rate_uT_s x dt.
TEST(MotorFieldCompensation, OneSampleTeachesAtMostTheCappedRate) {
  MotorFieldCompensation m;
  const MotorFieldParams p{};
  m.configure(p);
  m.set_site_reference(kFieldNed);
  const double dt = 0.01;
  for (int i = 0; i < static_cast<int>((p.settle_s + 1.0) / dt); ++i) m.observe_thrust(dt, Vector3d(0.0, 0.0, -kG), false, kG);
  ASSERT_TRUE(m.settled());
  // 8 uT down at hover: well inside the unlearnt prior's gate, far beyond one sample's cap.
  ASSERT_TRUE(m.learn(dt, Quaterniond::Identity(), kFieldNed + Vector3d(0.0, 0.0, 8.0), 1e-6));
  EXPECT_LE(m.coefficient_uT().norm(), p.max_rate_uT_s * dt * (1.0 + 1e-9));
  EXPECT_GT(m.coefficient_uT().norm(), 0.5 * p.max_rate_uT_s * dt);
}

// The rest reference's norm and dip come from the magnetometer against the accelerometer, not
// from the INS's tilt: a 3 deg tilt error at rest (a still-settling alignment) leaves them alone.
TEST(MotorFieldCompensation, TheRestReferenceIsLevelledByTheAccelerometer) {
  MotorFieldCompensation m;
  m.configure({});
  const Quaterniond q_true = navmath::quat_from_euler(deg_to_rad(2.0), deg_to_rad(-1.5), deg_to_rad(70.0));
  const Quaterniond q_ins = q_true * navmath::quat_from_euler(deg_to_rad(3.0), deg_to_rad(-2.0), 0.0);
  const Vector3d accel_b = q_true.conjugate() * Vector3d(0.0, 0.0, -kG);  // at rest: up
  for (int i = 0; i < 100; ++i) m.observe_reference(q_ins, q_true.conjugate() * kFieldNed, accel_b);
  ASSERT_TRUE(m.reference_known());
  const Vector3d ref = m.reference_ned_uT();
  EXPECT_NEAR(ref.head<2>().norm(), kFieldNed.head<2>().norm(), 1e-9);
  EXPECT_NEAR(ref.z(), kFieldNed.z(), 1e-9);
  // Its horizontal direction is the INS's (what the heading gate needs), within the tilt's effect.
  EXPECT_LT(rad_to_deg(std::acos(ref.head<2>().normalized().dot(kFieldNed.head<2>().normalized()))), 6.0);
}

// Off unless asked for: with it on, the drag tests' outages end closer (7.2 -> 6.3 m, sideways
// 10.3 -> 3.9 m) but the INS without drag gains more (37.9 -> 5.6 m, 43.3 -> 8.6 m), and their
// drag-against-no-drag checks fail (motor_field_compensation.hpp). "auto" turns it on for a
// multirotor only, "on" for anything.
TEST(MotorFieldCompensation, AutoByDefaultSoOnForAMultirotorOnly) {
  InsParams p{};
  ASSERT_TRUE(load_ins_params(toml::table{}, VehicleKind::kMultirotor, p).is_ok());
  EXPECT_TRUE(p.motor_field);
  ASSERT_TRUE(load_ins_params(toml::table{}, VehicleKind::kGround, p).is_ok());
  EXPECT_FALSE(p.motor_field);
  ASSERT_TRUE(load_ins_params(toml::parse("motor_field = \"off\""), VehicleKind::kMultirotor, p).is_ok());
  EXPECT_FALSE(p.motor_field);
  const toml::table autos = toml::parse("motor_field = \"auto\"");
  ASSERT_TRUE(load_ins_params(autos, VehicleKind::kMultirotor, p).is_ok());
  EXPECT_TRUE(p.motor_field);
  ASSERT_TRUE(load_ins_params(autos, VehicleKind::kGround, p).is_ok());
  EXPECT_FALSE(p.motor_field);
  ASSERT_TRUE(load_ins_params(autos, VehicleKind::kGeneric, p).is_ok());
  EXPECT_FALSE(p.motor_field);
  ASSERT_TRUE(load_ins_params(toml::parse("motor_field = \"on\""), VehicleKind::kGround, p).is_ok());
  EXPECT_TRUE(p.motor_field);
}

// ------------------------------------------------------------------------------------------------
// Through the INS on the simulated multirotor (config/sim-uav.toml's flight: take-off, a yaw spin,
// legs forwards, sideways, backwards, a climb, landing).

struct HeadingRun {
  double rms_deg = 0.0, worst_deg = 0.0;  // airborne and GNSS-aided, after the first 20 s of flight
  Vector3d coeff_uT = Vector3d::Zero();
};

HeadingRun heading_errors(const testing::UavFlight& flight, const std::string& ins_options) {
  InsParams p{};
  EXPECT_TRUE(load_ins_params(toml::parse(ins_options), VehicleKind::kMultirotor, p).is_ok());
  SiteInfo site = flight.site;
  site.vehicle = VehicleKind::kMultirotor;
  InsEstimator ins;
  ins.configure(p, site);
  HeadingRun out;
  double sum = 0.0;
  int n = 0;
  NavState nav{};
  const std::int64_t t0 = flight.records.front().t_ns();
  for (const SensorRecord& r : flight.records) {
    switch (r.kind) {
      case RecordKind::kImu: ins.on_imu(r.imu); break;
      case RecordKind::kMag: ins.on_mag(r.mag); break;
      case RecordKind::kGnss: ins.on_gnss(r.gnss); break;
      case RecordKind::kTruth: {
        if (static_cast<double>(r.truth.t_ns - t0) * 1e-9 < 20.0) break;
        ins.output(nav);
        if ((nav.validity & kNavPositionValid) == 0) break;
        const double est = navmath::euler_from_quat(navmath::to_eigen(nav.q_nb)).z();
        const double tru = navmath::euler_from_quat(navmath::to_eigen(r.truth.q_nb)).z();
        const double e = rad_to_deg(navmath::wrap_pi(est - tru));
        sum += e * e;
        ++n;
        out.worst_deg = std::max(out.worst_deg, std::abs(e));
        break;
      }
      default: break;
    }
  }
  EXPECT_GT(n, 5000);
  out.rms_deg = std::sqrt(sum / std::max(n, 1));
  out.coeff_uT = ins.core().motor_field().coefficient_uT();
  return out;
}

constexpr const char* kStrongField = "duration_s = 120.0\nmotor_field_uT = [5.0, -4.0, 8.0]\n";
constexpr const char* kNoField = "duration_s = 120.0\nmotor_field_uT = [0.0, 0.0, 0.0]\n";

TEST(MotorFieldOnAFlight, TheLearntCoefficientIsNearTheSimulatedOneAndTheHeadingBounded) {
  const testing::UavFlight f = testing::fly_uav(kStrongField);
  const HeadingRun with = heading_errors(f, "motor_field = \"auto\"");
  const HeadingRun without = heading_errors(f, "motor_field = \"off\"");
  std::printf("motor field [5, -4, 8] uT: learnt [%.2f, %.2f, %.2f] uT; heading RMSE %.2f deg (worst %.2f), "
              "without the compensation %.2f deg (worst %.2f)\n",
              with.coeff_uT.x(), with.coeff_uT.y(), with.coeff_uT.z(), with.rms_deg, with.worst_deg,
              without.rms_deg, without.worst_deg);
  // Measured: within 1.0 uT ([5.55, -3.27, 7.61]), heading RMSE 2.7 deg (worst 6.7, in the take-off
  // transient before any learning). Without the compensation the dip gate rejects every reading
  // in flight: the INS flies on GNSS and gyro alone, 1.2 deg on this flight.
  EXPECT_LT((with.coeff_uT - Vector3d(5.0, -4.0, 8.0)).norm(), 1.5);
  EXPECT_LT(with.rms_deg, 3.2);
}

TEST(MotorFieldOnAFlight, WithNoMotorFieldLittleIsLearntAndTheHeadingStaysBounded) {
  const testing::UavFlight f = testing::fly_uav(kNoField);
  const HeadingRun with = heading_errors(f, "motor_field = \"auto\"");
  const HeadingRun without = heading_errors(f, "motor_field = \"off\"");
  std::printf("no motor field: learnt [%.2f, %.2f, %.2f] uT; heading RMSE %.2f deg, without %.2f deg\n",
              with.coeff_uT.x(), with.coeff_uT.y(), with.coeff_uT.z(), with.rms_deg, without.rms_deg);
  // Measured: 0.50 uT learnt from nothing, heading RMSE 1.11 deg against 0.83 deg without. (Before
  // the settle time and the accelerometer-levelled rest reference: 2.5 uT and 2.1 deg; the INS's
  // tilt is 1.8 deg off at rest before take-off and 3-5 deg off for 15 s after it.)
  EXPECT_LT(with.coeff_uT.norm(), 1.0);
  EXPECT_LT(with.rms_deg, 1.4);
}

}  // namespace
}  // namespace insd::ins
