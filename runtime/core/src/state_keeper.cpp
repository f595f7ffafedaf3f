#include "insd/core/state_keeper.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

#include <spdlog/spdlog.h>

#include "insd/fixed_name.hpp"
#include "insd/time.hpp"

namespace insd::core {
namespace {

// Option keys that say which physical device a source reads.
constexpr const char* kDeviceKeys[] = {"bus", "address", "device", "interface", "chip", "can_id", "dataset", "path"};

}  // namespace

std::string imu_identity(std::string_view plugin, std::string_view name, const toml::table& options) {
  std::string id = std::string(plugin) + "/" + std::string(name);
  for (const char* key : kDeviceKeys) {
    const toml::node* n = options.get(key);
    if (n == nullptr) continue;
    id += " ";
    id += key;
    id += "=";
    if (auto s = n->value<std::string>())
      id += *s;
    else if (auto i = n->value<std::int64_t>())
      id += std::to_string(*i);
  }
  return id;
}

std::unique_ptr<StateKeeper> make_state_keeper(const config::ServiceConfig& config,
                                               loader::PluginLoader& loader) {
  StateKeeperParams p;
  p.path = config.runtime.state_file;
  p.save_period_s = config.runtime.state_save_period_s;
  if (!config.sources.empty()) {
    const config::SourceConfig& imu = config.sources.front();
    p.source_identity = imu_identity(imu.plugin, imu.name, imu.options);
  }
  p.version_of = [&loader](const std::string& plugin) {
    std::string err;
    const PluginDescriptor* d = loader.load(plugin, PluginKind::kEstimator, err);
    return d != nullptr && d->version != nullptr ? std::string(d->version) : std::string{};
  };
  return std::make_unique<StateKeeper>(std::move(p));
}

int StateKeeper::restore(const EstimatorSet& estimators) {
  if (!enabled()) return 0;
  if (::access(p_.path.c_str(), F_OK) != 0 && errno == ENOENT) {
    spdlog::info("state file {}: none yet, the estimators start cold", p_.path);
    return 0;
  }
  StateFile file;
  if (std::string why = read_state_file(p_.path, file); !why.empty()) {
    spdlog::warn("{}; the estimators start cold", why);
    return 0;
  }
  if (file.source != p_.source_identity.substr(0, 127)) {
    spdlog::warn("state file {} refused: saved for IMU source '{}', this configuration's is '{}'; "
                 "the estimators start cold", p_.path, file.source, p_.source_identity);
    return 0;
  }
  const double age_s = static_cast<double>(realtime_ns() - file.saved_utc_ns) * 1e-9;
  int taken = 0;
  auto give = [&](const EstimatorRole& role) {
    Estimator* e = role.plugin;
    const std::string name = role.name;
    if (e == nullptr || name.empty()) return;
    const std::string version = p_.version_of ? p_.version_of(name) : std::string{};
    std::string why;
    const SavedEstimator* saved = find_saved(file, name, version, why);
    if (saved == nullptr) {
      spdlog::warn("state file {}: {}; estimator {} starts cold", p_.path, why, name);
      return;
    }
    if (std::string bad = implausible_state(saved->state); !bad.empty()) {
      spdlog::warn("state file {} refused for estimator {}: {}; it starts cold", p_.path, name, bad);
      return;
    }
    bool took = false;
    try {
      took = e->import_state(saved->state);
    } catch (const std::exception& ex) {
      spdlog::warn("state file {}: estimator {} threw taking its saved state: {}", p_.path, name, ex.what());
    }
    if (!took) {
      spdlog::warn("state file {}: estimator {} did not take its saved state; it starts cold", p_.path, name);
      return;
    }
    const auto& b = saved->state.gyro_bias_rad_s;
    spdlog::info("state file {}: estimator {} starts from its state of {:.0f} s ago (gyro bias "
                 "[{:.5f}, {:.5f}, {:.5f}] rad/s)", p_.path, name, age_s, b[0], b[1], b[2]);
    ++taken;
  };
  give(estimators.primary);
  give(estimators.fallback);
  return taken;
}

void StateKeeper::capture(const EstimatorSet& estimators) noexcept {
  if (!enabled()) return;
  Captured c;
  const Estimator* est[kSavedEstimators] = {estimators.primary.plugin, estimators.fallback.plugin};
  const char* names[kSavedEstimators] = {estimators.primary.name, estimators.fallback.name};
  for (std::size_t i = 0; i < kSavedEstimators; ++i) {
    if (est[i] == nullptr) continue;
    try {
      if (!est[i]->export_state(c.states[i])) continue;
    } catch (...) {
      continue;  // a plugin's fault must not end the estimator thread; the state is just not kept
    }
    // The runtime's name for it, not whatever the plugin wrote: that is what restore() matches.
    copy_name(c.states[i].estimator, names[i]);
    c.have |= 1u << i;
  }
  if (c.have != 0) latest_.store(c);
}

void StateKeeper::tick(std::int64_t now_ns) {
  if (!enabled()) return;
  if (last_save_ns_ == 0) last_save_ns_ = now_ns;  // the first save one period after the start
  if (static_cast<double>(now_ns - last_save_ns_) < p_.save_period_s * 1e9) return;
  last_save_ns_ = now_ns;
  Captured c;
  std::uint64_t version = 0;
  if (!latest_.load(c, version) || version == saved_version_) return;
  if (save(c)) saved_version_ = version;
}

void StateKeeper::save_final(const EstimatorSet& estimators) {
  if (!enabled()) return;
  capture(estimators);
  Captured c;
  std::uint64_t version = 0;
  if (latest_.load(c, version) && version != saved_version_ && save(c)) {
    saved_version_ = version;
    spdlog::info("state file {}: estimator state saved", p_.path);
  }
}

bool StateKeeper::save(const Captured& c) {
  StateFile file;
  file.source = p_.source_identity;
  file.saved_utc_ns = realtime_ns();
  for (std::size_t i = 0; i < kSavedEstimators; ++i) {
    if ((c.have & (1u << i)) == 0) continue;
    const std::string name(c.states[i].estimator, strnlen(c.states[i].estimator, kEstimatorNameLen));
    file.estimators.push_back(SavedEstimator{name, p_.version_of ? p_.version_of(name) : std::string{}, c.states[i]});
  }
  const std::string err = write_file_atomically(p_.path, encode_state_file(file));
  if (!err.empty()) {
    // Once per distinct failure: a read-only /var/lib must not fill the journal every minute.
    if (err != last_error_) spdlog::error("estimator state not saved: {} (the previous file, if any, stays)", err);
    last_error_ = err;
    ++save_failures_;
    return false;
  }
  if (!last_error_.empty()) spdlog::info("state file {}: saving again", p_.path);
  last_error_.clear();
  ++saves_;
  return true;
}

}  // namespace insd::core
