// The "ekf" estimator plugin: an attitude EKF core (libs/attitude) behind the shared attitude
// adapter, beside a position core from libs/ins (plugins/common: AttitudeWithPosition).
// attitude_model = "quaternion" (default, attitude::Mekf) or "euler" (the seed's method,
// attitude::EulerEkf), and position_model = "ins" (default, ins::InsEstimator: the records'
// adapter of ins::InsFilter, the 15-state INS/GNSS filter) or "seed" (ins::SeedPosition: the
// paper's double integration) or "none".
//
// The attitude filter always runs. With "ins", the published estimate is the INS's as soon as
// it has a position (GNSS-aided: its attitude, velocity and position are one consistent state);
// before the first fix, and without GNSS, it is the attitude filter's, which needs no GNSS.
// With "seed", attitude comes from the attitude filter and velocity/position from the seed's
// integration (as in the paper).
#include <memory>

#include "ekf_options.hpp"
#include "insd/estimator_kit/attitude_estimator.hpp"
#include "insd/estimator_kit/attitude_with_position.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/plugin.hpp"

namespace {

namespace kit = insd::estimator_kit;
namespace ekf = insd::ekf_plugin;

// One attitude part per EKF core; the attitude is declared valid once an accelerometer update has
// seen gravity alone (levelled from the first sample, the tilt is only as good as that sample was
// gravity alone), or once the INS has aligned.
template <class Core, class Params>
class EkfPart final : public kit::AttitudeEstimator<Core> {
 public:
  insd::Status configure(const insd::PluginConfig& cfg) override {
    const insd::Options o(cfg.options, ekf::kOptions);
    Params p;
    ekf::read_params(o, cfg.site, p);
    Core core(p);
    core.set_site_field(insd::navmath::to_eigen(cfg.site.field_ned_uT));
    this->setup(std::move(core), {.name = "ekf", .nominal_dt_s = kit::nominal_dt_s(o), .valid_after_gravity_alone = true});
    return insd::Status::ok();
  }

 protected:
  void fill_uncertainty(insd::NavState& out) const override;
};

using MekfPart = EkfPart<insd::attitude::Mekf, insd::attitude::MekfParams>;
using EulerPart = EkfPart<insd::attitude::EulerEkf, insd::attitude::EulerEkfParams>;

template <>
void MekfPart::fill_uncertainty(insd::NavState& out) const {
  const auto& P = core().state().P;
  out.att_var_rad2 = insd::navmath::to_array(Eigen::Vector3d(P.diagonal().head<3>()));
  out.gyro_bias_var = insd::navmath::to_array(Eigen::Vector3d(P.diagonal().tail<3>()));
}

// Variances of a small Euler-angle error expressed as rotations about N, E, D.
Eigen::Vector3d euler_var_to_ned(const Eigen::Vector3d& e, const Eigen::Matrix3d& P) {
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(e.z(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d ry = Eigen::AngleAxisd(e.y(), Eigen::Vector3d::UnitY()).toRotationMatrix();
  Eigen::Matrix3d J;
  J.col(0) = rz * ry * Eigen::Vector3d::UnitX();
  J.col(1) = rz * Eigen::Vector3d::UnitY();
  J.col(2) = Eigen::Vector3d::UnitZ();
  return (J * P * J.transpose()).diagonal();
}

template <>
void EulerPart::fill_uncertainty(insd::NavState& out) const {
  const auto& st = core().state();
  out.att_var_rad2 = insd::navmath::to_array(euler_var_to_ned(st.euler_rad, st.P));
  out.gyro_bias_var = insd::kNaN3;  // not estimated by the seed's model
}

class EkfEstimator final : public kit::AttitudeWithPosition {
 public:
  insd::Status configure(const insd::PluginConfig& cfg) override {
    const insd::Options o(cfg.options, ekf::kOptions);
    std::unique_ptr<kit::AttitudePart> attitude;
    if (ekf::euler_model(o)) attitude = std::make_unique<EulerPart>();
    else attitude = std::make_unique<MekfPart>();
    if (insd::Status st = attitude->configure(cfg); !st) return st;
    const kit::PositionModel position = ekf::position_model(o);
    const insd::Options position_options = o.table(position == kit::PositionModel::kSeed ? "seed" : "ins");
    return setup(std::move(attitude), position, position_options.raw(), cfg, "ekf");
  }
};

}  // namespace

INSD_REGISTER_PLUGIN(kEstimator, EkfEstimator, "ekf", "1.0",
                     "attitude EKF (quaternion error-state, or the seed's Euler model) with INS/GNSS or the seed's position",
                     insd::ekf_plugin::kOptions)
