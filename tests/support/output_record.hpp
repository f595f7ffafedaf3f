// Records as a sink receives them, for the sink tests: an OutputRecord carrying one payload, its
// kind from the payload's type; and a plugin configured from options written as TOML text.
#pragma once

#include <string>

#include <toml++/toml.h>

#include "insd/plugin.hpp"
#include "insd/records.hpp"

namespace insd::test {

inline OutputRecord output_of(const ImuSample& s) { OutputRecord r; r.kind = RecordKind::kImu; r.imu = s; return r; }
inline OutputRecord output_of(const MagSample& s) { OutputRecord r; r.kind = RecordKind::kMag; r.mag = s; return r; }
inline OutputRecord output_of(const GnssFix& s) { OutputRecord r; r.kind = RecordKind::kGnss; r.gnss = s; return r; }
inline OutputRecord output_of(const Truth& s) { OutputRecord r; r.kind = RecordKind::kTruth; r.truth = s; return r; }
inline OutputRecord output_of(const NavState& s) { OutputRecord r; r.kind = RecordKind::kNav; r.nav = s; return r; }
inline OutputRecord output_of(const Diagnostics& s) { OutputRecord r; r.kind = RecordKind::kDiagnostics; r.diag = s; return r; }

// `plugin` (a sink, source or estimator) configured with options parsed from `text`.
template <class Plugin>
Status configure_from_text(Plugin& plugin, const std::string& text, const char* instance_name) {
  const toml::table options = toml::parse(text);
  return plugin.configure(PluginConfig{options, instance_name, "", SiteInfo{}});
}

}  // namespace insd::test
