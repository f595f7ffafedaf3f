#include "insd/ins/baro_updates.hpp"

#include <cmath>

#include "insd/navmath/atmosphere.hpp"

namespace insd::ins {

namespace {

using namespace navmath::isa;
// R L / (g0 M), written as before the constants moved to navmath (the same operations in the same
// order: the same double).
constexpr double kInverseExponent =
    kGasConstant_j_mol_k * kLapseRate_k_m / (kStandardGravity_m_s2 * kMolarMassAir_kg_mol);

}  // namespace

double pressure_altitude_m(double pressure_pa, double temperature_offset_k) {
  return (kSeaLevelTemperature_k + temperature_offset_k) / kLapseRate_k_m *
         (1.0 - std::pow(pressure_pa / kSeaLevelPressure_pa, kInverseExponent));
}

double temperature_offset_k(double pressure_pa, double air_temperature_c) {
  if (!std::isfinite(air_temperature_c) || std::abs(air_temperature_c) > 60.0) return 0.0;
  // In the day's atmosphere the air at pressure p is T(p) = (T0 + offset) (p / p0)^(R L / g M).
  return (air_temperature_c + kCelsiusToKelvin) * std::pow(kSeaLevelPressure_pa / pressure_pa, kInverseExponent) -
         kSeaLevelTemperature_k;
}

void BaroBlock::add(std::int64_t t_ns, double h_m) {
  if (n == 0) t0_ns = t_ns;
  sum_h_m += h_m;
  sum_t_s += static_cast<double>(t_ns - t0_ns) * 1e-9;
  ++n;
}

std::int64_t BaroBlock::mean_t_ns() const {
  return t0_ns + std::llround(sum_t_s / n * 1e9);
}

double baro_sigma_m(double noise_m, double wash_coef, double horizontal_speed_m_s) {
  const double wash_m =
      wash_coef * horizontal_speed_m_s * horizontal_speed_m_s / (2.0 * kStandardGravity_m_s2);
  return std::sqrt(noise_m * noise_m + wash_m * wash_m);
}

// Error of the barometric height alt + offset: d(alt) = -dp_D, so d(h) = -dp_D + d(offset).
void initialise_baro_offset(ErrorStateFilter& kf, double h_m, double var_m2) {
  kf.x.baro_offset_m = h_m - kf.x.nav.alt_m;
  // offset_true - offset_est = (h_true - h) - (alt_true - alt) = -noise + dp_D: the offset's
  // error is the down error's (minus the measurement noise, independent of everything).
  kf.p.row(kBaroOffset) = kf.p.row(kPos + 2);
  kf.p.col(kBaroOffset) = kf.p.col(kPos + 2);
  kf.p(kBaroOffset, kBaroOffset) = kf.p(kPos + 2, kPos + 2) + var_m2;
}

double baro_height_m(const FullState& x) { return x.nav.alt_m + x.baro_offset_m; }

Eigen::Vector2d baro_wash_per_coef_m(const FullState& x) {
  // The air's velocity in the body frame, FRD: the INS velocity less the wind (zero on a vehicle
  // without drag fusion, whose wind states stay put: its ground speed is the best guess then).
  const Eigen::Vector3d v_air_n(x.nav.v_ned_m_s.x() - x.wind_ne_m_s.x(), x.nav.v_ned_m_s.y() - x.wind_ne_m_s.y(),
                                x.nav.v_ned_m_s.z());
  const Eigen::Vector3d v_air_b = x.nav.q_nb.conjugate() * v_air_n;
  // dp = c q = c rho v^2 / 2 raises the static pressure; the height reads dp / (rho g) lower:
  // rho cancels, so the height error per unit coefficient is -v^2 / (2 g).
  return -v_air_b.head<2>().cwiseAbs2() / (2.0 * kStandardGravity_m_s2);
}

double baro_wash_height_m(const FullState& x) { return baro_wash_per_coef_m(x).dot(x.baro_wash_coef); }

void initialise_baro_wash(ErrorStateFilter& kf, double sigma) {
  if (kf.p(kBaroWash, kBaroWash) > 0.0 || !(sigma > 0.0)) return;  // learnt already, or not learnt
  kf.p(kBaroWash, kBaroWash) = kf.p(kBaroWash + 1, kBaroWash + 1) = sigma * sigma;
}

double baro_height_var_m2(const StateMat& p) {
  return p(kPos + 2, kPos + 2) + p(kBaroOffset, kBaroOffset) - 2.0 * p(kPos + 2, kBaroOffset);
}

UpdateResult update_baro_height(ErrorStateFilter& kf, double h_m, double var_m2, double lag_s) {
  Eigen::Matrix<double, 1, kStates> h = Eigen::Matrix<double, 1, kStates>::Zero();
  h(0, kPos + 2) = -1.0;
  h(0, kBaroOffset) = 1.0;
  // The wash's height error is linear in its coefficients (their rows stay zero when not learnt);
  // its slope in the velocity, 2 c v / (2 g) ~ 0.1 m per m/s at most, is left out.
  h.block<1, 2>(0, kBaroWash) = baro_wash_per_coef_m(kf.x).transpose();
  // The samples' height lag_s ago: alt then = alt now + v_down lag.
  const double predicted = baro_height_m(kf.x) + baro_wash_height_m(kf.x) + kf.x.nav.v_ned_m_s.z() * lag_s;
  Eigen::Matrix<double, 1, 1> innov, r;
  innov(0) = h_m - predicted;
  r(0) = var_m2;
  return kf.update<1>(innov, h, r, 1.0);
}

}  // namespace insd::ins
