// Magnetic disturbance test shared by the EKFs: is this field sample the Earth's field?
//
// The reference norm and dip come from the site (SiteInfo.field_ned_uT, fixed) or are learnt
// from the first samples and followed slowly while accepted. A sample whose norm or dip (the
// angle below the horizontal, seen through the current tilt estimate) departs from the
// reference is "disturbed" and must not correct heading. A learnt reference that stays
// disturbed for `reject_max_s` is replaced: the body has moved to a new field.
#pragma once

#include <Eigen/Core>

namespace insd::attitude {

struct MagGateParams {
  double norm_tol = 0.05;       // relative departure of |B| that rejects
  double dip_tol_rad = 0.05;    // departure of the dip (~3 deg) that rejects
  double ref_tau_s = 30.0;      // learnt reference follows accepted samples this slowly
  double reject_max_s = 30.0;   // disturbed this long: take the new field as the reference
};

struct MagGateState {
  double ref_norm_uT = 0.0;
  double ref_dip_rad = 0.0;
  bool valid = false;
  bool fixed = false;           // from the site: never re-learnt
  double disturbed_s = 0.0;
  double norm_ratio = 1.0;      // of the last sample
  bool disturbed = false;       // last sample
};

class MagGate {
 public:
  explicit MagGate(const MagGateParams& p = {}) : p_(p) {}
  // Fixes the reference from a known field in NED (NaN components: ignored).
  void set_site_field(const Eigen::Vector3d& field_ned_uT);
  // field_n: the sample rotated into NED with the current attitude. True when it may be used.
  bool accept(const Eigen::Vector3d& field_n_uT, double dt_s);
  void reset_learnt();
  const MagGateState& state() const { return s_; }
  void restore(const MagGateState& s) { s_ = s; }

 private:
  MagGateParams p_;
  MagGateState s_;
};

}  // namespace insd::attitude
