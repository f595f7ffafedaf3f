// Finds, checks and opens plugin libraries (libinsd_<name>.so) on a search path.
//
// Why each check exists:
//   - A plugin runs inside a process that may hold SCHED_FIFO and locked memory, often as root, so
//     a file anyone could have replaced (world-writable, or owned by a third user) is refused
//     before dlopen ever maps it.
//   - A plugin built against other interface headers would corrupt memory silently, so the ABI
//     version is read from a plain data symbol *before* any plugin function runs: a mismatched
//     plugin is refused without executing its code (beyond its static initialisers, which dlopen
//     runs and nothing can prevent).
//   - When a plugin is missing, the message lists every directory searched and what was found
//     there, because "not found" alone sends people hunting through LD paths.
//
// Search order: INSD_PLUGIN_PATH (colon-separated, for development), then the config file's
// [runtime] plugin_path, then <dir of the executable>/../lib/insd/plugins (build and install trees
// share this layout). The first directory holding libinsd_<name>.so wins.
//
// Library handles stay open for the loader's lifetime: every instance created from a descriptor
// must be destroyed before the loader is.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "insd/plugin.hpp"

namespace insd::loader {

struct FoundPlugin {
  std::string name, path, version, description;
  insd::PluginKind kind = insd::PluginKind::kSource;
  std::string error;  // non-empty: the file is there but cannot be used (and why)
};

template <class T>
struct PluginDeleter {
  void (*destroy)(void*) = nullptr;
  void operator()(T* p) const {
    if (p) destroy(static_cast<void*>(p));
  }
};

template <class T>
using PluginPtr = std::unique_ptr<T, PluginDeleter<T>>;

// "source", "estimator", "sink" (for messages and --list-plugins).
std::string_view kind_name(insd::PluginKind kind);

class PluginLoader {
 public:
  PluginLoader();
  // Searches `base_dirs` instead of INSD_PLUGIN_PATH and the executable-relative default (the
  // config path still comes after them): for tools and hermetic tests.
  explicit PluginLoader(std::vector<std::string> base_dirs);
  ~PluginLoader();
  PluginLoader(const PluginLoader&) = delete;
  PluginLoader& operator=(const PluginLoader&) = delete;

  // [runtime] plugin_path, already resolved against the config file's folder.
  void set_config_path(std::vector<std::string> dirs);
  std::vector<std::string> search_path() const;

  // The descriptor of plugin `name`, checked (file safety, ABI, kind when given) and cached by
  // name; nullptr with `error` set when it cannot be used.
  const insd::PluginDescriptor* load(std::string_view name, std::optional<insd::PluginKind> kind,
                                     std::string& error);

  // Every libinsd_*.so on the search path (the first of each name, as load() would pick it).
  std::vector<FoundPlugin> discover();

  // A new instance of the descriptor's class. T must be the kind's interface (Source, Estimator,
  // Sink); a descriptor of another kind gives nullptr rather than a mistyped pointer.
  template <class T>
  static PluginPtr<T> instantiate(const insd::PluginDescriptor& d) {
    static_assert(std::is_same_v<T, insd::Source> || std::is_same_v<T, insd::Estimator> ||
                      std::is_same_v<T, insd::Sink>,
                  "instantiate<T>: T must be insd::Source, insd::Estimator or insd::Sink");
    if (d.kind != kind_of<T>() || d.create == nullptr || d.destroy == nullptr) return nullptr;
    return PluginPtr<T>{static_cast<T*>(d.create()), PluginDeleter<T>{d.destroy}};
  }

 private:
  template <class T>
  static constexpr insd::PluginKind kind_of() {
    if constexpr (std::is_same_v<T, insd::Source>) return insd::PluginKind::kSource;
    else if constexpr (std::is_same_v<T, insd::Estimator>) return insd::PluginKind::kEstimator;
    else return insd::PluginKind::kSink;
  }

  struct Opened {
    void* handle = nullptr;
    std::string path;
    const insd::PluginDescriptor* descriptor = nullptr;
  };

  const insd::PluginDescriptor* open(const std::string& name, std::string& error);
  std::string describe_missing(const std::string& name) const;

  std::vector<std::string> env_path_;  // or the explicit base directories
  std::vector<std::string> config_path_;
  std::string default_dir_;            // "" with explicit base directories
  std::map<std::string, Opened, std::less<>> opened_;
};

}  // namespace insd::loader
