// An estimator plugin made of an attitude part (attitude_estimator.hpp) and, beside it, a
// position core from libs/ins: the INS/GNSS filter (ins::InsEstimator, already the adapter of
// ins::InsFilter to the records) or the seed paper's double integration (ins::SeedPosition).
//
// The attitude part always runs. The published estimate is
//   - kIns: the INS's whole state once it has a position (GNSS-aided: attitude, velocity and
//     position are one consistent state); before that, and without GNSS, the attitude part's
//     (which the INS vouches for once aligned);
//   - kSeed: the attitude part's attitude with the seed's velocity and position;
//   - kNone: the attitude part's.
// State persistence adds the INS's biases once it is aligned (GNSS-aided, it separates the
// accelerometer bias from tilt).
//
// A plugin derives from it and, in configure(), builds its attitude part and calls setup().
#pragma once

#include <memory>
#include <string_view>

#include <toml++/toml.h>

#include "insd/estimator_kit/attitude_estimator.hpp"
#include "insd/ins/ins_estimator.hpp"
#include "insd/ins/seed_position.hpp"
#include "insd/plugin.hpp"

namespace insd::estimator_kit {

enum class PositionModel : std::uint8_t { kNone, kSeed, kIns };

class AttitudeWithPosition : public Estimator {
 public:
  void on_imu(const ImuSample& s) override;
  void on_mag(const MagSample& s) override;
  void on_gnss(const GnssFix& fix) override;
  void on_baro(const BaroSample& s) override;
  void output(NavState& out) const override;
  void reinitialise(const NavState& from) override;
  bool export_state(EstimatorState& out) const override;
  bool import_state(const EstimatorState& saved) override;

 protected:
  // `attitude` is configured already; `position_options` is the position core's own table
  // ([estimator.<name>.ins] or .seed), `name` the plugin's (NavState::estimator and messages).
  Status setup(std::unique_ptr<AttitudePart> attitude, PositionModel position,
               const toml::table& position_options, const PluginConfig& cfg, std::string_view name);

 private:
  Estimator* position_core();

  std::unique_ptr<AttitudePart> attitude_;
  PositionModel position_ = PositionModel::kNone;
  std::string_view name_;
  ins::InsEstimator ins_;
  ins::SeedPosition seed_;
  mutable NavState position_scratch_{};  // output() is const; kept off the stack (1 KB)
  EstimatorState saved_{};  // what import_state() started from
  bool imported_ = false;
};

}  // namespace insd::estimator_kit
