#include "insd/config/service_config.hpp"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "insd/config/validate.hpp"
#include "insd/loader/closest_name.hpp"
#include "validate_detail.hpp"
#include "value_text.hpp"

namespace insd::config {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kSections[] = {"runtime", "source", "estimator", "sink"};

// Everything one parse needs: the file name for messages and the issues found so far.
struct Context {
  std::string_view file;
  std::vector<Issue>& issues;
  loader::PluginLoader& loader;

  void add(const toml::source_region& at, std::string where, std::string key,
           std::string message) const {
    issues.push_back(Issue{std::string{file}, static_cast<int>(at.begin.line),
                           static_cast<int>(at.begin.column), std::move(key), std::move(message),
                           std::move(where)});
  }
};

std::vector<std::string_view> keys_of(insd::OptionTable specs) {
  std::vector<std::string_view> keys;
  for (std::size_t i = 0; i < specs.size; ++i) keys.emplace_back(specs.specs[i].key);
  return keys;
}

bool declares(insd::OptionTable specs, std::string_view key) {
  const auto keys = keys_of(specs);
  return std::find(keys.begin(), keys.end(), key) != keys.end();
}

// Reading validated tables: the validator has filled every defaulted key, so the fallbacks here
// only matter for keys that were invalid (and the config is then rejected anyway).
double get_double(const toml::table& t, std::string_view key, double fallback) {
  return t[key].value_or(fallback);
}
int get_int(const toml::table& t, std::string_view key, int fallback) {
  return static_cast<int>(t[key].value_or(std::int64_t{fallback}));
}
std::string get_string(const toml::table& t, std::string_view key, std::string fallback = {}) {
  return t[key].value_or(std::move(fallback));
}
insd::Vec3 get_vec3(const toml::table& t, std::string_view key, insd::Vec3 v) {
  if (const toml::array* a = t[key].as_array(); a != nullptr && a->size() == 3) {
    for (std::size_t i = 0; i < 3; ++i) v[i] = a->get(i)->value_or(v[i]);
  }
  return v;
}

std::vector<std::string> resolve_plugin_path(const toml::table& runtime, std::string_view file) {
  std::vector<std::string> dirs;
  const toml::array* entries = runtime["plugin_path"].as_array();
  if (entries == nullptr) return dirs;
  std::error_code ec;
  fs::path base = fs::path{file}.parent_path();
  base = fs::absolute(base.empty() ? fs::path{"."} : base, ec);
  for (const toml::node& e : *entries) {
    const fs::path dir{e.value_or(std::string{})};
    if (dir.empty()) continue;
    dirs.push_back((dir.is_absolute() ? dir : base / dir).lexically_normal().string());
  }
  return dirs;
}

RuntimeConfig parse_runtime(const toml::table& root, const Context& ctx) {
  toml::table empty;
  const toml::table* t = &empty;
  if (const toml::node* n = root.get("runtime")) {
    if (n->is_table()) {
      t = n->as_table();
    } else {
      ctx.add(n->source(), "", "runtime", "expected a table ([runtime]), got " +
                                              std::string{detail::node_type_name(*n)});
    }
  }
  const toml::table v = validate(*t, runtime_options(), ctx.file, "[runtime]", ctx.issues);
  RuntimeConfig r;
  r.rate_hz = get_double(v, "rate_hz", r.rate_hz);
  r.priority = get_int(v, "priority", r.priority);
  r.cpu = get_int(v, "cpu", r.cpu);
  r.lock_memory = v["lock_memory"].value_or(r.lock_memory);
  r.plugin_path = resolve_plugin_path(v, ctx.file);
  r.mode = get_string(v, "mode", r.mode);
  r.log_level = get_string(v, "log_level", r.log_level);
  r.diagnostics_period_s = get_double(v, "diagnostics_period_s", r.diagnostics_period_s);
  r.state_file = get_string(v, "state_file", r.state_file);
  r.state_save_period_s = get_double(v, "state_save_period_s", r.state_save_period_s);
  return r;
}

// The tables of [[section]], or nothing (with an issue when it is there but not an array of
// tables, which is the usual slip of writing [source] for [[source]]).
std::vector<const toml::table*> table_array(const toml::table& root, std::string_view section,
                                            const Context& ctx) {
  std::vector<const toml::table*> out;
  const toml::node* n = root.get(section);
  if (n == nullptr) return out;
  const std::string s{section};
  const toml::array* a = n->as_array();
  if (a == nullptr || !a->is_array_of_tables()) {
    ctx.add(n->source(), "", s,
            "expected an array of tables: write [[" + s + "]] (one per " + s + "), not [" + s +
                "] or " + s + " = ...");
    return out;
  }
  for (const toml::node& e : *a) out.push_back(e.as_table());
  return out;
}

void check_ring_capacity(const toml::table& raw, const toml::table& v, const std::string& where,
                         const Context& ctx) {
  const toml::node* n = raw.get("ring_capacity");
  const std::int64_t cap = v["ring_capacity"].value_or(std::int64_t{0});
  if (n == nullptr || cap <= 0) return;  // absent (default) or already reported
  const auto u = static_cast<std::uint64_t>(cap);
  if (std::has_single_bit(u)) return;
  ctx.add(n->source(), where, "ring_capacity",
          "must be a power of two (the ring indexes with a mask), got " + std::to_string(cap) +
              "; nearest: " + std::to_string(std::bit_floor(u)) + " or " +
              std::to_string(std::bit_ceil(u)));
}

// The generic keys of one [[source]] / [[sink]] table, then the rest against its plugin.
struct Stage {
  std::string plugin, name;
  toml::table generic, options;
};

Stage parse_stage(const toml::table& t, std::string_view section, std::size_t index,
                  insd::OptionTable generic_specs, insd::PluginKind kind, const Context& ctx) {
  const std::string where = "[" + std::string{section} + "." + std::to_string(index) + "]";
  Stage s;
  s.generic = validate_known(t, generic_specs, ctx.file, where, ctx.issues);
  s.plugin = get_string(s.generic, "plugin");
  check_ring_capacity(t, s.generic, where, ctx);
  if (s.plugin.empty()) {
    if (t.contains("plugin")) {
      ctx.add(t.get("plugin")->source(), where, "plugin", "must name a plugin, got \"\"");
    }
    return s;  // missing: reported by the validator; without a plugin its keys cannot be checked
  }
  std::string error;
  const insd::PluginDescriptor* d = ctx.loader.load(s.plugin, kind, error);
  if (d == nullptr) {
    ctx.add(t.get("plugin")->source(), where, "plugin", error);
    return s;
  }
  const std::vector<std::string_view> generic_keys = keys_of(generic_specs);
  s.options = validate(t, d->options, ctx.file, where, ctx.issues, generic_keys);
  s.name = get_string(s.generic, "name");
  return s;
}

// Names appear in diagnostics (fixed-size fields) and must tell streams apart.
std::string stage_name(const toml::table& t, const Stage& s, const std::string& where,
                       std::vector<std::string>& taken, const Context& ctx) {
  std::string name = s.name;
  if (name.empty()) {
    name = s.plugin;
    for (int i = 2; std::find(taken.begin(), taken.end(), name) != taken.end(); ++i) {
      name = s.plugin + "." + std::to_string(i);
    }
  } else if (std::find(taken.begin(), taken.end(), name) != taken.end()) {
    ctx.add(t.get("name")->source(), where, "name",
            "\"" + name + "\" is already the name of another one; names must be unique");
  }
  if (name.size() >= static_cast<std::size_t>(insd::kStreamNameLen) && t.contains("name")) {
    ctx.add(t.get("name")->source(), where, "name",
            "must be at most " + std::to_string(insd::kStreamNameLen - 1) + " characters, got " +
                std::to_string(name.size()));
  }
  taken.push_back(name);
  return name;
}

void check_count(const toml::table& root, std::string_view section, std::size_t count,
                 const Context& ctx) {
  if (count <= static_cast<std::size_t>(insd::kMaxStreams)) return;
  ctx.add(root.get(section)->source(), "", std::string{section},
          "at most " + std::to_string(insd::kMaxStreams) + " are supported, got " +
              std::to_string(count));
}

Calibration parse_calibration(const toml::table& c) {
  Calibration cal;
  cal.mag_offset_uT = get_vec3(c, "mag_offset_uT", cal.mag_offset_uT);
  if (const toml::array* m = c["mag_soft_iron"].as_array(); m != nullptr && m->size() == 3) {
    for (std::size_t r = 0; r < 3; ++r) {
      if (const toml::array* row = m->get(r)->as_array(); row != nullptr && row->size() == 3) {
        for (std::size_t k = 0; k < 3; ++k) {
          cal.mag_soft_iron[r][k] = row->get(k)->value_or(cal.mag_soft_iron[r][k]);
        }
      }
    }
  }
  cal.gyro_bias_rad_s = get_vec3(c, "gyro_bias_rad_s", cal.gyro_bias_rad_s);
  cal.accel_offset_m_s2 = get_vec3(c, "accel_offset_m_s2", cal.accel_offset_m_s2);
  cal.accel_scale = get_vec3(c, "accel_scale", cal.accel_scale);
  return cal;
}

std::vector<SourceConfig> parse_sources(const toml::table& root, const Context& ctx) {
  std::vector<SourceConfig> out;
  const auto tables = table_array(root, "source", ctx);
  if (tables.empty() && (root.get("source") == nullptr || root.get("source")->is_array())) {
    ctx.add(root.source(), "", "source",
            "at least one [[source]] is required (e.g. [[source]] plugin = \"sim\")");
  }
  check_count(root, "source", tables.size(), ctx);
  std::vector<std::string> names;
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const toml::table& t = *tables[i];
    const Stage s = parse_stage(t, "source", i, source_generic_options(),
                                insd::PluginKind::kSource, ctx);
    const std::string where = "[source." + std::to_string(i) + "]";
    SourceConfig c;
    c.plugin = s.plugin;
    c.name = stage_name(t, s, where, names, ctx);
    c.options = s.options;
    if (const toml::table* cal = s.generic["calibration"].as_table()) c.calibration = parse_calibration(*cal);
    c.mounting_deg = get_vec3(s.generic, "mounting", c.mounting_deg);
    c.ring_capacity = static_cast<std::size_t>(
        s.generic["ring_capacity"].value_or(static_cast<std::int64_t>(c.ring_capacity)));
    c.priority = get_int(s.generic, "priority", c.priority);
    c.cpu = get_int(s.generic, "cpu", c.cpu);
    c.required = s.generic["required"].value_or(c.required);
    out.push_back(std::move(c));
  }
  return out;
}

std::vector<SinkConfig> parse_sinks(const toml::table& root, const Context& ctx) {
  std::vector<SinkConfig> out;
  const auto tables = table_array(root, "sink", ctx);
  check_count(root, "sink", tables.size(), ctx);
  std::vector<std::string> names;
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const toml::table& t = *tables[i];
    const Stage s =
        parse_stage(t, "sink", i, sink_generic_options(), insd::PluginKind::kSink, ctx);
    const std::string where = "[sink." + std::to_string(i) + "]";
    SinkConfig c;
    c.plugin = s.plugin;
    c.name = stage_name(t, s, where, names, ctx);
    c.options = s.options;
    c.ring_capacity = static_cast<std::size_t>(
        s.generic["ring_capacity"].value_or(static_cast<std::int64_t>(c.ring_capacity)));
    c.priority = get_int(s.generic, "priority", c.priority);
    c.cpu = get_int(s.generic, "cpu", c.cpu);
    out.push_back(std::move(c));
  }
  return out;
}

// One estimator's options: its [estimator.<name>] sub-table, or its defaults when absent.
toml::table estimator_plugin_options(const toml::table& est, const std::string& name,
                                     const std::string& role_key, const Context& ctx) {
  std::string error;
  const insd::PluginDescriptor* d = ctx.loader.load(name, insd::PluginKind::kEstimator, error);
  if (d == nullptr) {
    ctx.add(est.get(role_key)->source(), "[estimator]", role_key, error);
    return {};
  }
  const std::string where = "[estimator." + name + "]";
  const toml::node* sub = est.get(name);
  if (sub == nullptr) {
    // Defaults only; a required option is reported at the line that chose this estimator.
    return detail::validate_impl(toml::table{}, d->options, ctx.file, where, ctx.issues, {}, true,
                                 &est.get(role_key)->source());
  }
  if (!sub->is_table()) {
    ctx.add(sub->source(), "[estimator]", name,
            "expected a table of the '" + name + "' estimator's options ([estimator." + name +
                "]), got " + std::string{detail::node_type_name(*sub)});
    return {};
  }
  return validate(*sub->as_table(), d->options, ctx.file, where, ctx.issues);
}

std::optional<EstimatorConfig> parse_estimator(const toml::table& root, const Context& ctx) {
  const toml::node* n = root.get("estimator");
  if (n == nullptr) return std::nullopt;  // recording-only configuration
  const toml::table* est = n->as_table();
  if (est == nullptr) {
    ctx.add(n->source(), "", "estimator", "expected a table ([estimator]), got " +
                                              std::string{detail::node_type_name(*n)});
    return std::nullopt;
  }
  const toml::table v = validate_known(*est, estimator_options(), ctx.file, "[estimator]",
                                       ctx.issues);
  EstimatorConfig e;
  e.primary = get_string(v, "primary");
  e.fallback = get_string(v, "fallback");
  e.declination_deg = get_double(v, "declination_deg", e.declination_deg);
  e.vehicle = vehicle_kind_of(get_string(v, "vehicle"));  // validated against the declared choices
  if (const toml::table* sup = v["supervisor"].as_table()) {
    SupervisorConfig& s = e.supervisor;
    s.disagreement_deg = get_double(*sup, "disagreement_deg", s.disagreement_deg);
    s.disagreement_s = get_double(*sup, "disagreement_s", s.disagreement_s);
    s.recovery_s = get_double(*sup, "recovery_s", s.recovery_s);
    s.max_update_us = get_double(*sup, "max_update_us", s.max_update_us);
    s.innovation_window_s = get_double(*sup, "innovation_window_s", s.innovation_window_s);
    s.innovation_limit = get_double(*sup, "innovation_limit", s.innovation_limit);
  }
  if (const toml::node* primary = est->get("primary");
      primary != nullptr && primary->is_string() && e.primary.empty()) {
    ctx.add(primary->source(), "[estimator]", "primary",
            "must name an estimator plugin, got \"\" (leave out [estimator] to run without one)");
  }
  if (!e.primary.empty()) {
    e.primary_options = estimator_plugin_options(*est, e.primary, "primary", ctx);
  }
  if (!e.fallback.empty()) {
    if (e.fallback == e.primary) {
      ctx.add(est->get("fallback")->source(), "[estimator]", "fallback",
              "must differ from primary (\"" + e.primary +
                  "\"): a fallback that fails like the primary protects nothing");
    } else {
      e.fallback_options = estimator_plugin_options(*est, e.fallback, "fallback", ctx);
    }
  }

  // The keys left over must be sub-tables of the chosen estimators.
  for (auto&& [k, node] : *est) {
    const std::string key{k.str()};
    if (declares(estimator_options(), key) || key == e.primary || key == e.fallback) continue;
    std::vector<std::string> valid;
    for (const auto sk : keys_of(estimator_options())) valid.emplace_back(sk);
    for (const std::string& name : {e.primary, e.fallback}) {
      if (!name.empty()) valid.push_back(name);
    }
    std::string msg = node.is_table() ? "options for an estimator that is neither primary nor "
                                        "fallback"
                                      : "unknown key";
    if (auto guess = loader::closest_name(key, valid)) msg += ", did you mean \"" + *guess + "\"?";
    std::sort(valid.begin(), valid.end());
    msg += "; valid keys: " + detail::quoted_list(valid) +
           " (a sub-table [estimator.<name>] holds the options of the primary or fallback)";
    ctx.add(k.source().begin.line != 0 ? k.source() : node.source(), "[estimator]", key,
            std::move(msg));
  }
  return e;
}

void check_sections(const toml::table& root, const Context& ctx) {
  const std::vector<std::string> sections{std::begin(kSections), std::end(kSections)};
  for (auto&& [k, node] : root) {
    const std::string key{k.str()};
    if (std::find(sections.begin(), sections.end(), key) != sections.end()) continue;
    std::string msg = "unknown section";
    if (declares(runtime_options(), key)) {
      msg += "; \"" + key + "\" belongs in [runtime]";
    } else if (auto guess = loader::closest_name(key, sections)) {
      msg += ", did you mean \"" + *guess + "\"?";
    }
    msg += "; valid sections: [runtime], [[source]], [estimator], [[sink]]";
    ctx.add(k.source().begin.line != 0 ? k.source() : node.source(), "", key, std::move(msg));
  }
}

}  // namespace

LoadResult parse_service_config(std::string_view toml_text, std::string_view path_for_messages,
                                loader::PluginLoader& loader) {
  LoadResult result;
  const Context ctx{path_for_messages, result.issues, loader};
  toml::table root;
  try {
    root = toml::parse(toml_text, path_for_messages);
  } catch (const toml::parse_error& e) {
    ctx.add(e.source(), "", "", "TOML syntax error: " + std::string{e.description()});
    return result;
  }

  ServiceConfig cfg;
  cfg.path = std::string{path_for_messages};
  check_sections(root, ctx);
  cfg.runtime = parse_runtime(root, ctx);
  // Before any plugin is looked up, so the file's own plugin_path is searched.
  loader.set_config_path(cfg.runtime.plugin_path);
  cfg.sources = parse_sources(root, ctx);
  if (auto e = parse_estimator(root, ctx)) cfg.estimator = std::move(*e);
  cfg.sinks = parse_sinks(root, ctx);

  std::stable_sort(result.issues.begin(), result.issues.end(), [](const Issue& a, const Issue& b) {
    return a.line != b.line ? a.line < b.line : a.column < b.column;
  });
  if (result.issues.empty()) result.config = std::move(cfg);
  return result;
}

LoadResult load_service_config(const std::string& path, loader::PluginLoader& loader) {
  std::ifstream in{path, std::ios::binary};
  if (!in) {
    LoadResult result;
    result.issues.push_back(
        Issue{path, 0, 0, "", "cannot read the configuration file: " + std::string{std::strerror(errno)}, ""});
    return result;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_service_config(text.str(), path, loader);
}

}  // namespace insd::config
