// The error model of the INS/GNSS filter: what the errors are, how they grow, and how the
// filter's corrections are folded back into the nominal solution.
//
// Error state dx = [dtheta (3), dv (3), dp (3), dbg (3), dba (3), dbaro (1), dwind (2), dk (1),
//                   dgnss (3), dmotor (3), dscale_a (3), dwash (2), dscale_gz (1)]:
//   - dtheta: attitude error as a small rotation in NED, R_true = Exp(dtheta) * R_est;
//   - dv: velocity error in NED (m/s), v_true = v_est + dv;
//   - dp: position error as a NED offset (m) from the estimated point;
//   - dbg, dba: gyro and accelerometer bias errors, b_true = b_est + db;
//   - dbaro: the barometric height's offset from the ellipsoidal height (m, baro_updates.hpp), a
//     random walk (the weather). Until a barometer is seen its row and column of P stay zero, so
//     the 15 states above compute exactly what they would alone;
//   - dwind: error of the wind (air mass velocity over ground) north and east (m/s);
//   - dk: error of the rotor drag coefficient (1/s), k_true = k_est + dk;
//   - dgnss: the GNSS receiver's slowly wandering position error, NED (m), a first-order
//     Gauss-Markov process per axis (tau and sigma: the GNSS source's, gnss_updates.hpp): a fix
//     reads antenna + this + white noise. With no tau/sigma (a white receiver, NaveGo's) its
//     covariance stays zero and its dynamics unset, so it never moves and changes nothing else.
//   - dmotor: error of the motor currents' field at the magnetometer per unit thrust ratio, body
//     FRD (uT), a random walk (motor_field_compensation.hpp); its covariance stays zero unless the
//     motor field is modelled (a multirotor), so elsewhere it never moves.
//   - dscale_a: error of the accelerometer's scale factors, body FRD (fraction), constants: a
//     scale error s reads s g as bias along whichever axis gravity is on, so a bias learnt in one
//     attitude is wrong by s (f_new - f_old) in another (the seed's pitch holds: 1.3 % on z moved
//     0.12 m/s^2 from a level rest to a nose-up one, which the filter, its bias sure, put into the
//     tilt). Its covariance stays zero unless the chip's tolerance is known (accel_scale_sigma), so
//     elsewhere it never moves.
//   - dwash: error of the rotor wash's static-pressure coefficients along body x and y (the
//     static-pressure error per unit dynamic pressure of the airspeed along that axis, PX4
//     EKF2's PCOEF), constant for an airframe (no process noise); its covariance stays zero until
//     a barometer is seen (baro_updates.hpp), so without one it never moves.
//   - dscale_gz: error of the gyro's body-z scale factor (fraction), a constant: a multirotor's yaw
//     spins and turns of hundreds of degrees make a 1 % error a bias of s times the rate, degrees
//     of heading per turn that the magnetometer must pull back; as a state, the turns' heading
//     drift against the magnetometer and GNSS teaches it. Its covariance stays zero unless it is
//     modelled (gyro_scale_state: a multirotor), so elsewhere it never moves.
// The wind and drag states serve the multirotor's rotor-drag model (drag_fusion.hpp); on any other
// vehicle their covariance stays zero, so they never move and change nothing else.
// States beyond the first 15 are appended, each with its named index; kStates is their count.
// The sensors read w_m = (I + diag(0, 0, s_gz)) w + bg + noise and f_m = (I + diag(s_a)) f + ba + noise
// (body frame).
#pragma once

#include <Eigen/Core>

#include "insd/ins/strapdown.hpp"

namespace insd::ins {

inline constexpr int kAtt = 0;
inline constexpr int kVel = 3;
inline constexpr int kPos = 6;
// The navigation errors: the only states whose rows of F are dense (the rest are constants, random
// walks, or a first-order decay on their diagonal).
inline constexpr int kNavStates = 9;
inline constexpr int kGyroBias = 9;
inline constexpr int kAccelBias = 12;
inline constexpr int kBaroOffset = 15;
inline constexpr int kWind = 16;       // north, east
inline constexpr int kDragCoeff = 18;
inline constexpr int kGnssError = 19;  // north, east, down
inline constexpr int kMotorField = 22;  // body FRD x, y, z
inline constexpr int kAccelScale = 25;  // body FRD x, y, z
inline constexpr int kBaroWash = 28;    // body FRD x, y
inline constexpr int kGyroScaleZ = 30;  // the gyro's body-z scale-factor error (fraction)
// Every index above is named: a state appended later goes after the last one and moves kStates.
inline constexpr int kStates = 31;

using StateVec = Eigen::Matrix<double, kStates, 1>;
using StateMat = Eigen::Matrix<double, kStates, kStates>;

struct FullState {
  NavSolution nav;
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_m_s2 = Eigen::Vector3d::Zero();
  double baro_offset_m = 0.0;  // barometric height - ellipsoidal height
  Eigen::Vector2d wind_ne_m_s = Eigen::Vector2d::Zero();  // air mass over ground, NED north/east
  double drag_coeff_1_s = 0.0;  // rotor drag: body-horizontal specific force per m/s of airspeed
  Eigen::Vector3d gnss_error_ned_m = Eigen::Vector3d::Zero();  // the receiver's wander, NED
  Eigen::Vector3d motor_field_uT = Eigen::Vector3d::Zero();  // per unit thrust ratio, body FRD
  Eigen::Vector3d accel_scale = Eigen::Vector3d::Zero();  // f_m = (1 + s) f + b per body axis
  Eigen::Vector2d baro_wash_coef = Eigen::Vector2d::Zero();  // static-pressure error / dynamic pressure, body x, y
  double gyro_scale_z = 0.0;  // the z gyro reads (1 + s) times the true rate (plus bias)
};

// The specific force (body FRD) the accelerometer's reading stands for: bias and scale removed.
Eigen::Vector3d corrected_specific_force(const FullState& x, const Eigen::Vector3d& accel_meas_m_s2);

// Propagates the nominal state over dt with raw sensor readings (biases and scale removed inside).
void propagate_nominal(FullState& x, const Eigen::Vector3d& gyro_meas_rad_s,
                       const Eigen::Vector3d& accel_meas_m_s2, double dt_s);

// Continuous-time error dynamics d(dx)/dt = F dx at the nominal state, for the given raw readings.
StateMat error_dynamics(const FullState& x, const Eigen::Vector3d& gyro_meas_rad_s,
                        const Eigen::Vector3d& accel_meas_m_s2);

// Folds an estimated error into the nominal state: x <- x (+) dx.
void inject(FullState& x, const StateVec& dx);

// The error that takes `est` to `truth`: truth = est (+) dx, to first order.
StateVec error_between(const FullState& est, const FullState& truth);

}  // namespace insd::ins
