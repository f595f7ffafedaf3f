// nav0/data.csv: the navigation output the recorder writes and insd-eval reads, in the ASL style
// (position NED from the estimator's origin, q body -> NED, velocity NED, then WGS-84 and the rest).
// One list of columns serves the writer and the reader so the two cannot drift apart.
#pragma once

#include <array>
#include <string_view>

namespace insd::asl {

struct NavColumn {
  std::string_view name;  // as looked up by the CSV reader
  std::string_view unit;  // written in brackets after the name
};

// After "#timestamp [ns]". The first 13 are fixed by the ASL/EuRoC convention plus WGS-84. New
// columns go at the end (the ABI 5 ones after failover_reason), so a file written before them
// keeps its columns in place; readers look columns up by name and take a missing one as empty.
inline constexpr std::array<NavColumn, 49> kNavColumns{{
    {"p_RS_R_x", "m"},        {"p_RS_R_y", "m"},        {"p_RS_R_z", "m"},
    {"q_RS_w", ""},           {"q_RS_x", ""},           {"q_RS_y", ""},           {"q_RS_z", ""},
    {"v_RS_R_x", "m s^-1"},   {"v_RS_R_y", "m s^-1"},   {"v_RS_R_z", "m s^-1"},
    {"lat", "deg"},           {"lon", "deg"},           {"alt", "m"},
    {"roll", "deg"},          {"pitch", "deg"},         {"yaw", "deg"},
    {"b_w_x", "rad s^-1"},    {"b_w_y", "rad s^-1"},    {"b_w_z", "rad s^-1"},
    {"b_a_x", "m s^-2"},      {"b_a_y", "m s^-2"},      {"b_a_z", "m s^-2"},
    {"var_att_n", "rad^2"},   {"var_att_e", "rad^2"},   {"var_att_d", "rad^2"},
    {"var_v_n", "m^2 s^-2"},  {"var_v_e", "m^2 s^-2"},  {"var_v_d", "m^2 s^-2"},
    {"var_p_n", "m^2"},       {"var_p_e", "m^2"},       {"var_p_d", "m^2"},
    {"utc", "ns"},            {"estimator", ""},        {"active", ""},
    {"failovers", ""},        {"health", "hex"},        {"validity", "hex"},
    {"failover_reason", ""},
    // ABI 5: MSL height, height above take-off (positive up) and its variance, wind (NED), resets.
    {"alt_msl", "m"},         {"height_above_takeoff", "m"}, {"var_height_above_takeoff", "m^2"},
    {"wind_n", "m s^-1"},     {"wind_e", "m s^-1"},      {"reset_counter", ""},
    // ABI 6: how the estimator aligned (AlignmentKind), or why not yet (AlignmentWait bits).
    {"alignment", ""},        {"alignment_wait", "hex"},
    // ABI 6: the local position (NavState::odom_ned_m), NED axes from its start point.
    {"odom_x", "m"},          {"odom_y", "m"},           {"odom_z", "m"},
}};

// Indices into kNavColumns of the groups the reader needs.
inline constexpr std::size_t kNavP = 0, kNavQ = 3, kNavV = 7, kNavLla = 10, kNavEuler = 13,
                             kNavGyroBias = 16, kNavAccelBias = 19, kNavVarAtt = 22, kNavVarV = 25,
                             kNavVarP = 28, kNavUtc = 31, kNavEstimator = 32,
                             kNavValidity = 36, kNavAltMsl = 38, kNavHeightAboveTakeoff = 39,
                             kNavHeightAboveTakeoffVar = 40, kNavWind = 41, kNavResetCounter = 43;
inline constexpr std::size_t kNavAlignment = 44, kNavAlignmentWait = 45;
inline constexpr std::size_t kNavOdom = 46;

}  // namespace insd::asl
