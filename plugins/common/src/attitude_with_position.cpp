#include "insd/estimator_kit/attitude_with_position.hpp"

#include <string>
#include <utility>

namespace insd::estimator_kit {

Status AttitudeWithPosition::setup(std::unique_ptr<AttitudePart> attitude, PositionModel position,
                                   const toml::table& position_options, const PluginConfig& cfg,
                                   std::string_view name) {
  attitude_ = std::move(attitude);
  position_ = position;
  name_ = name;
  imported_ = false;
  Estimator* core = position_core();
  if (core == nullptr) return Status::ok();
  const Status st = core->configure(PluginConfig{position_options, cfg.instance_name, cfg.config_path, cfg.site});
  if (st) return st;
  const char* model = position == PositionModel::kIns ? "ins" : "seed";
  return Status::error("[estimator." + std::string{name} + "." + model + "]: " + st.message());
}

Estimator* AttitudeWithPosition::position_core() {
  switch (position_) {
    case PositionModel::kIns: return &ins_;
    case PositionModel::kSeed: return &seed_;
    case PositionModel::kNone: break;
  }
  return nullptr;
}

void AttitudeWithPosition::on_imu(const ImuSample& s) {
  if (Estimator* p = position_core()) p->on_imu(s);
  attitude_->on_imu(s);
}

void AttitudeWithPosition::on_mag(const MagSample& s) {
  if (Estimator* p = position_core()) p->on_mag(s);
  if (position_ != PositionModel::kIns) {
    attitude_->on_mag(s);
    return;
  }
  // The attitude part reads the field the INS has just learnt the motors' part of, without it.
  MagSample compensated = s;
  compensated.mag_uT = navmath::to_array(ins_.core().without_motor_field(navmath::to_eigen(s.mag_uT)));
  attitude_->on_mag(compensated);
}

void AttitudeWithPosition::on_gnss(const GnssFix& fix) {
  if (Estimator* p = position_core()) p->on_gnss(fix);
}

// The attitude cores fuse no pressure; a position core may.
void AttitudeWithPosition::on_baro(const BaroSample& s) {
  if (Estimator* p = position_core()) p->on_baro(s);
}

void AttitudeWithPosition::output(NavState& out) const {
  attitude_->output_attitude(out, position_ == PositionModel::kIns && ins_.aligned());
  if (position_ == PositionModel::kIns) {
    ins_.output(position_scratch_);
    if (position_scratch_.validity & kNavPositionValid) {
      out = position_scratch_;  // GNSS-aided: the INS's whole state
      attitude::set_estimator_name(out, name_);
    }
    // A position estimator says how it aligned, or why it has no position yet.
    out.alignment = position_scratch_.alignment;
    out.alignment_wait = position_scratch_.alignment_wait;
  } else if (position_ == PositionModel::kSeed) {
    seed_.output(position_scratch_);
    const NavState& p = position_scratch_;
    out.v_ned_m_s = p.v_ned_m_s;
    out.p_ned_m = p.p_ned_m;
    out.lat_deg = p.lat_deg;
    out.lon_deg = p.lon_deg;
    out.alt_m = p.alt_m;
    out.origin_lat_deg = p.origin_lat_deg;
    out.origin_lon_deg = p.origin_lon_deg;
    out.origin_alt_m = p.origin_alt_m;
    out.vel_var_m2_s2 = p.vel_var_m2_s2;
    out.pos_var_m2 = p.pos_var_m2;
    out.validity |= p.validity & (kNavVelocityValid | kNavPositionValid);
    out.alignment = p.alignment;
    out.alignment_wait = p.alignment_wait;
  }
}

void AttitudeWithPosition::reinitialise(const NavState& from) {
  attitude_->reinitialise(from);
  if (Estimator* p = position_core()) p->reinitialise(from);
}

bool AttitudeWithPosition::export_state(EstimatorState& out) const {
  if (!attitude_->export_state(out)) return false;
  if (position_ == PositionModel::kIns && ins_.aligned()) {
    out.gyro_bias_rad_s = navmath::to_array(ins_.filter().x.gyro_bias_rad_s);
    out.accel_bias_m_s2 = navmath::to_array(ins_.filter().x.accel_bias_m_s2);
    out.valid |= kStateAccelBias;
  } else if (imported_ && (saved_.valid & kStateAccelBias)) {
    out.accel_bias_m_s2 = saved_.accel_bias_m_s2;  // not re-learnt yet: keep what was saved
    out.valid |= kStateAccelBias;
  }
  return true;
}

bool AttitudeWithPosition::import_state(const EstimatorState& saved) {
  if (!attitude_->import_state(saved)) return false;
  if (position_ == PositionModel::kIns) {
    const Eigen::Vector3d accel_bias = (saved.valid & kStateAccelBias) ? navmath::to_eigen(saved.accel_bias_m_s2)
                                                                       : Eigen::Vector3d::Zero();
    ins_.warm_start_biases(navmath::to_eigen(saved.gyro_bias_rad_s), accel_bias);
  }
  saved_ = saved;
  imported_ = true;
  return true;
}

}  // namespace insd::estimator_kit
