// The ICAO standard atmosphere (troposphere): one set of constants for the barometer's simulation
// (plugins/sim) and its fusion (libs/ins), so the two cannot drift apart by a typo. What each side
// does with them differs (the simulator adds weather, rotor wash and ground effect the estimator
// must cope with); only the physics' constants are shared.
#pragma once

namespace insd::navmath::isa {

inline constexpr double kSeaLevelPressure_pa = 101325.0;
inline constexpr double kSeaLevelTemperature_k = 288.15;
inline constexpr double kLapseRate_k_m = 0.0065;             // temperature fall with height
inline constexpr double kStandardGravity_m_s2 = 9.80665;
inline constexpr double kGasConstant_j_mol_k = 8.3144598;    // R
inline constexpr double kMolarMassAir_kg_mol = 0.0289644;    // M
inline constexpr double kCelsiusToKelvin = 273.15;

}  // namespace insd::navmath::isa
