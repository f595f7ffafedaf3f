#include "insd/loader/plugin_loader.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <system_error>

#include "insd/loader/closest_name.hpp"
#include "insd/loader/file_safety.hpp"

namespace insd::loader {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kPrefix = "libinsd_";
constexpr std::string_view kSuffix = ".so";

std::vector<std::string> split_colons(const char* text) {
  std::vector<std::string> out;
  if (text == nullptr) return out;
  std::string_view rest{text};
  while (!rest.empty()) {
    const std::size_t colon = rest.find(':');
    const std::string_view part = rest.substr(0, colon);
    if (!part.empty()) out.emplace_back(part);  // "a::b" and a trailing ':' add nothing
    if (colon == std::string_view::npos) break;
    rest.remove_prefix(colon + 1);
  }
  return out;
}

std::string exe_relative_plugin_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  return (exe.parent_path() / ".." / "lib" / "insd" / "plugins").lexically_normal().string();
}

std::string file_name_of(std::string_view name) {
  return std::string{kPrefix} + std::string{name} + std::string{kSuffix};
}

// Plugin names become file names, so anything that could walk out of a directory is refused.
bool is_valid_name(std::string_view name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

// Names of the libinsd_*.so files in `dir`, sorted; nothing when it is not a readable directory.
std::vector<std::string> plugins_in(const std::string& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it{dir, ec}, end; !ec && it != end; it.increment(ec)) {
    const std::string file = it->path().filename().string();
    if (file.size() > kPrefix.size() + kSuffix.size() && file.starts_with(kPrefix) &&
        file.ends_with(kSuffix)) {
      names.push_back(file.substr(kPrefix.size(), file.size() - kPrefix.size() - kSuffix.size()));
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string dl_error() {
  const char* e = dlerror();
  return e != nullptr ? e : "unknown dlopen error";
}

}  // namespace

std::string_view kind_name(insd::PluginKind kind) {
  switch (kind) {
    case insd::PluginKind::kSource: return "source";
    case insd::PluginKind::kEstimator: return "estimator";
    case insd::PluginKind::kSink: return "sink";
  }
  return "unknown kind";
}

PluginLoader::PluginLoader()
    : env_path_(split_colons(std::getenv("INSD_PLUGIN_PATH"))),
      default_dir_(exe_relative_plugin_dir()) {}

PluginLoader::PluginLoader(std::vector<std::string> base_dirs) : env_path_(std::move(base_dirs)) {}

PluginLoader::~PluginLoader() {
  for (auto& [name, opened] : opened_) {
    if (opened.handle != nullptr) dlclose(opened.handle);
  }
}

void PluginLoader::set_config_path(std::vector<std::string> dirs) { config_path_ = std::move(dirs); }

std::vector<std::string> PluginLoader::search_path() const {
  std::vector<std::string> path;
  auto add = [&path](const std::string& dir) {
    if (!dir.empty() && std::find(path.begin(), path.end(), dir) == path.end()) path.push_back(dir);
  };
  for (const auto& d : env_path_) add(d);
  for (const auto& d : config_path_) add(d);
  add(default_dir_);
  return path;
}

const insd::PluginDescriptor* PluginLoader::load(std::string_view name,
                                                 std::optional<insd::PluginKind> kind,
                                                 std::string& error) {
  error.clear();
  const insd::PluginDescriptor* d = nullptr;
  if (auto it = opened_.find(name); it != opened_.end()) {
    d = it->second.descriptor;
  } else {
    d = open(std::string{name}, error);
    if (d == nullptr) return nullptr;
  }
  if (kind && d->kind != *kind) {
    error = "plugin '" + std::string{name} + "' (" + opened_.find(name)->second.path + ") is a " +
            std::string{kind_name(d->kind)} + " plugin, not a " + std::string{kind_name(*kind)} +
            " plugin";
    return nullptr;
  }
  return d;
}

const insd::PluginDescriptor* PluginLoader::open(const std::string& name, std::string& error) {
  if (!is_valid_name(name)) {
    error = "invalid plugin name '" + name + "': use letters, digits, '_' and '-' only";
    return nullptr;
  }
  std::string path;
  for (const std::string& dir : search_path()) {
    const std::string candidate = (fs::path{dir} / file_name_of(name)).string();
    std::error_code ec;
    if (fs::exists(candidate, ec)) {
      path = candidate;
      break;
    }
  }
  if (path.empty()) {
    error = describe_missing(name);
    return nullptr;
  }
  if (std::string unsafe = check_file_safety(path); !unsafe.empty()) {
    error = "plugin '" + name + "': " + unsafe;
    return nullptr;
  }

  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    error = "plugin '" + name + "': cannot load " + path + ": " + dl_error();
    return nullptr;
  }
  auto refuse = [&](std::string why) -> const insd::PluginDescriptor* {
    dlclose(handle);
    error = "plugin '" + name + "' (" + path + "): " + std::move(why);
    return nullptr;
  };

  // Plain data, read before any plugin function runs: a mismatched plugin never executes.
  const auto* abi = static_cast<const std::uint32_t*>(dlsym(handle, INSD_PLUGIN_ABI_SYMBOL));
  if (abi == nullptr) {
    return refuse("not an insd plugin: it does not export " INSD_PLUGIN_ABI_SYMBOL
                  " (was it registered with INSD_REGISTER_PLUGIN?)");
  }
  if (*abi != insd::kPluginAbiVersion) {
    return refuse("built for plugin ABI version " + std::to_string(*abi) +
                  ", but this insd uses plugin ABI version " +
                  std::to_string(insd::kPluginAbiVersion) +
                  "; rebuild the plugin against this insd's interfaces");
  }
  using DescriptorFn = const insd::PluginDescriptor* (*)();
  void* symbol = dlsym(handle, INSD_PLUGIN_DESCRIPTOR_SYMBOL);
  if (symbol == nullptr) {
    return refuse("not an insd plugin: it does not export " INSD_PLUGIN_DESCRIPTOR_SYMBOL "()");
  }
  const insd::PluginDescriptor* d = reinterpret_cast<DescriptorFn>(symbol)();
  if (d == nullptr) return refuse(INSD_PLUGIN_DESCRIPTOR_SYMBOL "() returned no descriptor");
  if (d->abi_version != insd::kPluginAbiVersion) {
    return refuse("its descriptor says plugin ABI version " + std::to_string(d->abi_version) +
                  ", this insd uses " + std::to_string(insd::kPluginAbiVersion));
  }
  if (d->name == nullptr || name != d->name) {
    return refuse("the file is named for '" + name + "' but the plugin calls itself '" +
                  (d->name != nullptr ? d->name : "") + "'");
  }
  if (d->create == nullptr || d->destroy == nullptr) return refuse("descriptor has no factory");
  if (d->kind != insd::PluginKind::kSource && d->kind != insd::PluginKind::kEstimator &&
      d->kind != insd::PluginKind::kSink) {
    return refuse("unknown plugin kind " + std::to_string(static_cast<std::uint32_t>(d->kind)));
  }
  opened_.emplace(name, Opened{handle, path, d});
  return d;
}

std::string PluginLoader::describe_missing(const std::string& name) const {
  std::string msg = "plugin '" + name + "' not found (no " + file_name_of(name) + "); searched:";
  std::vector<std::string> all;
  const std::vector<std::string> dirs = search_path();
  if (dirs.empty()) msg += " nothing (set INSD_PLUGIN_PATH or [runtime] plugin_path)";
  for (const std::string& dir : dirs) {
    msg += "\n  " + dir + ": ";
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
      msg += "no such directory";
      continue;
    }
    const std::vector<std::string> found = plugins_in(dir);
    if (found.empty()) msg += "no plugins";
    for (std::size_t i = 0; i < found.size(); ++i) msg += (i == 0 ? "" : ", ") + found[i];
    all.insert(all.end(), found.begin(), found.end());
  }
  if (auto guess = closest_name(name, all)) msg += "\n  did you mean '" + *guess + "'?";
  return msg;
}

std::vector<FoundPlugin> PluginLoader::discover() {
  std::vector<FoundPlugin> out;
  std::set<std::string> seen;
  for (const std::string& dir : search_path()) {
    for (const std::string& name : plugins_in(dir)) {
      if (!seen.insert(name).second) continue;  // shadowed by an earlier directory, as in load()
      FoundPlugin f;
      f.name = name;
      f.path = (fs::path{dir} / file_name_of(name)).string();
      if (const insd::PluginDescriptor* d = load(name, std::nullopt, f.error)) {
        f.path = opened_.find(name)->second.path;
        f.version = d->version != nullptr ? d->version : "";
        f.description = d->description != nullptr ? d->description : "";
        f.kind = d->kind;
      }
      out.push_back(std::move(f));
    }
  }
  return out;
}

}  // namespace insd::loader
