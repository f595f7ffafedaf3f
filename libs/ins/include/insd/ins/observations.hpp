// Measurement models of the INS/GNSS filter: for each aiding source, the value the nominal state
// predicts and its Jacobian H with respect to the error state (error_state.hpp), so that
// measured - predicted ~= H dx + noise.
#pragma once

#include <Eigen/Core>

#include "insd/ins/error_state.hpp"

namespace insd::ins {

template <int M>
struct Observation {
  Eigen::Matrix<double, M, 1> predicted = Eigen::Matrix<double, M, 1>::Zero();
  Eigen::Matrix<double, M, kStates> h = Eigen::Matrix<double, M, kStates>::Zero();
};

// GNSS antenna position as a NED offset (m) from `ref` (the point the fix is expressed against),
// the antenna sitting at lever_b (body FRD, m) from the IMU.
Observation<3> observe_antenna_position(const FullState& x, const NavSolution& ref,
                                        const Eigen::Vector3d& lever_b_m);

// GNSS antenna velocity over ground, north and east only (RMC speed + course carry no vertical).
Observation<2> observe_antenna_velocity_ne(const FullState& x,
                                           const Eigen::Vector3d& gyro_meas_rad_s,
                                           const Eigen::Vector3d& lever_b_m);
// The same with the down component, for receivers that report a vertical velocity (PUBX,00).
Observation<3> observe_antenna_velocity_ned(const FullState& x,
                                            const Eigen::Vector3d& gyro_meas_rad_s,
                                            const Eigen::Vector3d& lever_b_m);

// Velocity in NED (zero-velocity update).
Observation<3> observe_velocity_ned(const FullState& x);

// Lateral and vertical body velocity (FRD y, z): zero for a ground vehicle that neither slips
// sideways nor leaves the ground (non-holonomic constraint).
Observation<2> observe_body_lateral_vertical_velocity(const FullState& x);

// Heading (ZYX yaw from true north), as a tilt-compensated magnetometer measures it.
Observation<1> observe_yaw(const FullState& x);

// The state's yaw minus the heading of the measured field mag_b levelled with the state's own
// roll and pitch (eq. 7-9) and corrected by the declination: zero for the true state. Computed as
// the horizontal direction of the field rotated into NED, so it holds at any attitude (90 deg of
// pitch included). Levelling with the estimated tilt moves the measured heading too, by up to
// tan(dip) per radian of tilt error, so a tilt error must not be read as a heading error: H
// carries that dependence, which observe_yaw alone lacks.
Observation<1> observe_yaw_minus_mag_heading(const FullState& x, const Eigen::Vector3d& mag_b,
                                             double declination_rad);

// The magnetometer's three axes (body FRD, uT) on a vehicle whose motors add a field c r (c: the
// motor-field state, r: the thrust ratio): the reference field ref_ned seen at the state's
// attitude plus c r. One update carries heading, tilt and c together, so the filter knows that a
// heading read through a c still unknown is worth little, and learns c where the heading is known
// from elsewhere (GNSS through the manoeuvres) or the vehicle yaws (c turns with the body, the
// Earth's field does not).
Observation<3> observe_mag_field_with_motors(const FullState& x, const Eigen::Vector3d& ref_ned_uT,
                                             double thrust_ratio);

// Gyro reading at rest: the bias plus the Earth's rate seen in the body frame (zero angular-rate
// update).
Observation<3> observe_gyro_at_rest(const FullState& x);

}  // namespace insd::ins
