// The GNSS measurement updates of the INS/GNSS filter: the antenna's position and its velocity
// over ground, each compensated for the fix's age (`lag_s`: the fix describes the antenna at its
// epoch, that long before the newest IMU sample) and gated by the filter's chi-square test.
// One function per measurement model, so another aiding source is a file beside this one.
//
// The position model: fix = antenna + e + white noise, where e is the receiver's wandering error
// (error_state.hpp kGnssError, a Gauss-Markov process) when the GNSS source gives its tau and
// sigma; otherwise e is absent (white, as NaveGo's receiver) and the update is exactly the
// 15-state one.
#pragma once

#include <Eigen/Core>

#include "insd/ins/error_state_filter.hpp"
#include "insd/ins/ins_params.hpp"
#include "insd/navmath/wgs84.hpp"

namespace insd::ins {

struct GnssPositionMeasurement {
  navmath::wgs84::Geodetic antenna{};
  bool has_alt = false;    // without one, only north and east are updated
  double var_h_m2 = 0.0;   // per horizontal axis
  double var_v_m2 = 0.0;   // the geoid term of a sea-level altitude included
};

struct GnssVelocityMeasurement {
  Eigen::Vector2d v_ne_m_s = Eigen::Vector2d::Zero();
  bool has_down = false;   // a receiver that reports a vertical velocity (PUBX,00)
  double v_down_m_s = 0.0;
};

// The receiver class a multirotor carries, for when its GNSS source says nothing of its own: a
// consumer single-frequency receiver (u-blox M8 class), whose error wanders over about a minute by
// about 1.5 m per horizontal axis (gps_nmea's error_tau_s / error_sigma_m defaults), with a white
// part of a few decimetres on top (DOP x kConsumerGnssWhiteUere_m).
inline constexpr double kConsumerGnssErrorTau_s = 60.0;
inline constexpr double kConsumerGnssErrorSigma_m = 1.5;
inline constexpr double kConsumerGnssWhiteUere_m = 0.5;

// Whether the receiver's wander is modelled: a positive correlation time and size (resolved from
// the options and the site in InsFilter::configure).
bool gnss_error_modelled(const InsParams& params);

// The UERE a fix's 1-sigma is DOP x: with the wander modelled, only the white part is the
// measurement's (gnss_white_uere_m; the wander is a state); without, all of it (gnss_uere_m).
double gnss_fix_uere_m(const InsParams& params);

// The initial covariance of the wander states (sigma^2 per axis, vertical sigma x VDOP/HDOP), or
// nothing when it is not modelled. `pos_equals_fix`: the position was just set to a fix, so its
// error is minus the wander (and the white part, already in P): P(pos, e) = -sigma^2.
void initialise_gnss_error(ErrorStateFilter& kf, const InsParams& params, bool pos_equals_fix);

// held: a state the update must not move (ErrorStateFilter::update), -1 for none.
UpdateResult update_gnss_position(ErrorStateFilter& kf, const InsParams& params,
                                  const GnssPositionMeasurement& z, double lag_s, int held = -1);

// gyro_rad_s: the latest raw gyro (the lever arm's rotation); accel_ned_m_s2: the estimated
// acceleration over ground, which moves the fix's velocity on by the lag (a rotorcraft's without
// its vibration: InsFilter::lag_bridging_accel_n).
UpdateResult update_gnss_velocity(ErrorStateFilter& kf, const InsParams& params,
                                  const GnssVelocityMeasurement& z,
                                  const Eigen::Vector3d& gyro_rad_s,
                                  const Eigen::Vector3d& accel_ned_m_s2, double lag_s, int held = -1);

}  // namespace insd::ins
