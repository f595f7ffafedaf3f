// The INS/GNSS filter (ins_filter.hpp) behind the runtime's Estimator interface: of the filter's
// files, the only one that knows the plugin interface and the records (the declared options,
// ins_options.hpp, use the plugin API's Status too). It reads the options of a PluginConfig into
// InsParams, turns each record into the filter's plain inputs (counting the samples that cannot
// be used), keeps the UTC mapping (not filter state: it survives a failover), and writes the
// filter's state into a NavState.
#pragma once

#include <cstdint>
#include <limits>

#include <Eigen/Core>

#include "insd/ins/ins_filter.hpp"
#include "insd/ins/ins_options.hpp"
#include "insd/plugin.hpp"

namespace insd::ins {

class InsEstimator final : public insd::Estimator {
 public:
  insd::Status configure(const insd::PluginConfig& config) override;
  // The same, from code: parameters and site given directly.
  void configure(const InsParams& params, const insd::SiteInfo& site);

  void on_imu(const insd::ImuSample& sample) override;
  void on_mag(const insd::MagSample& sample) override;
  void on_gnss(const insd::GnssFix& fix) override;
  void on_baro(const insd::BaroSample& sample) override;
  void output(insd::NavState& out) const override;
  void reinitialise(const insd::NavState& from) override;

  // Start from biases learnt in an earlier run (state persistence), before the first sample.
  void warm_start_biases(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& accel_m_s2) {
    filter_.warm_start_biases(gyro_rad_s, accel_m_s2);
  }

  // Introspection for tests and tools.
  bool aligned() const { return filter_.state().aligned; }
  bool heading_known() const { return filter_.state().heading_known; }
  bool position_known() const { return filter_.state().position_known; }
  bool at_rest() const { return filter_.state().at_rest; }
  const ErrorStateFilter& filter() const { return filter_.state().kf; }
  const InsFilter& core() const { return filter_; }
  const InsParams& params() const { return filter_.params(); }
  std::uint64_t dropped_samples() const { return dropped_; }

 private:
  InsFilter filter_{};
  std::uint64_t dropped_ = 0;
  double geoid_separation_m_ = std::numeric_limits<double>::quiet_NaN();  // latest fix's HAE - MSL
};

// The records' terms in the filter's (exposed for tests).
InsSite site_of(const insd::SiteInfo& site);
GnssInput gnss_input_of(const insd::GnssFix& fix);
InsHandover handover_of(const insd::NavState& from);

}  // namespace insd::ins
