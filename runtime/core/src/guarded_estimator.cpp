#include "insd/core/guarded_estimator.hpp"

#include <cstdio>
#include <exception>

namespace insd::core {

template <class Call>
void GuardedEstimator::guarded(const char* where, Call&& call) const {
  try {
    call();
  } catch (const std::exception& e) {
    fault(where, e.what());
  } catch (...) {
    fault(where, "an exception that is not a std::exception");
  }
}

void GuardedEstimator::fault(const char* where, const char* what) const {
  faulted_ = true;
  if (faults_.fetch_add(1, std::memory_order_relaxed) == 0) {
    // snprintf into a fixed buffer: no allocation on the real-time thread.
    std::snprintf(first_message_, sizeof first_message_, "%s threw: %s", where, what);
    message_ready_.store(true, std::memory_order_release);
  }
}

Status GuardedEstimator::configure(const PluginConfig& config) {
  try {
    return inner_.configure(config);
  } catch (const std::exception& e) {
    return Status::error(std::string("configure threw: ") + e.what());
  }
}

void GuardedEstimator::on_imu(const ImuSample& sample) {
  last_t_ns_ = sample.t_ns;
  if (!faulted_) guarded("on_imu", [&] { inner_.on_imu(sample); });
}

void GuardedEstimator::on_mag(const MagSample& sample) {
  if (!faulted_) guarded("on_mag", [&] { inner_.on_mag(sample); });
}

void GuardedEstimator::on_gnss(const GnssFix& fix) {
  if (!faulted_) guarded("on_gnss", [&] { inner_.on_gnss(fix); });
}

void GuardedEstimator::on_baro(const BaroSample& sample) {
  if (!faulted_) guarded("on_baro", [&] { inner_.on_baro(sample); });
}

void GuardedEstimator::output(NavState& out) const {
  if (!faulted_) guarded("output", [&] { inner_.output(out); });
  if (!faulted_) return;
  out = NavState{};
  out.t_ns = last_t_ns_;
  out.q_nb = {kNaN, kNaN, kNaN, kNaN};
  out.euler_rad = kNaN3;
  out.rate_rad_s = kNaN3;
  out.health = kHealthNumericalFault;
  out.validity = 0;
}

void GuardedEstimator::reinitialise(const NavState& from) {
  // A fresh start is the estimator's chance to be healthy again.
  const std::uint32_t before = faults();
  guarded("reinitialise", [&] { inner_.reinitialise(from); });
  if (faults() == before) faulted_ = false;
}

std::string GuardedEstimator::take_first_report() {
  if (reported_ || !message_ready_.load(std::memory_order_acquire)) return {};
  reported_ = true;
  return first_message_;
}

}  // namespace insd::core
