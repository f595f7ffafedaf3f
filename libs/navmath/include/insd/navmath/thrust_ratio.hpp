// A multirotor's thrust ratio r = T / (m g) from its accelerometer, the proxy for throttle that
// both motor-field models use (the INS's, libs/ins motor_field_compensation.hpp, and the
// fallback's handover, libs/attitude handover_motor_field.hpp): thrust pushes along body -z (FRD),
// so the specific force's z is -T/m and r ~ -f_z / g, exact in hover and level flight, where
// thrust is the only body-z force.
//
// Low-passed over tau (the caller's, 0.1 s for both) against the rotors' vibration (a first-order lag, gain dt / (tau + dt):
// stable for any step), primed on the first sample (no climb from zero at start-up), and held at
// 0 or above (rotors push, never pull: a negative reading is vibration or a fall, not thrust).
// A non-finite reading, gravity or a step that is not positive changes nothing.
//
// A plain value (it lives in snapshotted estimator states), no allocation: it runs on the
// estimator thread.
#pragma once

namespace insd::navmath {

class ThrustRatio {
 public:
  // One accelerometer sample: body-z specific force (FRD, m/s^2), gravity (m/s^2), its step (s),
  // the low-pass's time constant (s).
  void update(double specific_force_z_m_s2, double gravity_m_s2, double dt_s, double tau_s);
  // Forgets the history: the next sample primes it.
  void reset() { ratio_ = 0.0, primed_ = false; }
  // A ratio handed over from another model (the primary's, at a failover).
  void set(double ratio) { ratio_ = ratio > 0.0 ? ratio : 0.0, primed_ = true; }

  double value() const { return ratio_; }
  bool primed() const { return primed_; }

 private:
  double ratio_ = 0.0;
  bool primed_ = false;
};

}  // namespace insd::navmath
