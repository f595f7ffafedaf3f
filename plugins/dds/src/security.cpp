#include "insd/dds/security.hpp"

#include <dlfcn.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <system_error>

namespace insd::dds {
namespace {

namespace fs = std::filesystem;

// Cyclone's builtin plugins and their entry points (the names its own XML defaults use).
struct PluginLibrary {
  const char* prefix;  // dds.sec.<prefix>.library.*
  const char* file;
  const char* init;
  const char* finalize;
};
constexpr std::array<PluginLibrary, 3> kPlugins = {{
    {"auth", "libdds_security_auth.so", "init_authentication", "finalize_authentication"},
    {"access", "libdds_security_ac.so", "init_access_control", "finalize_access_control"},
    {"crypto", "libdds_security_crypto.so", "init_crypto", "finalize_crypto"},
}};

bool has_all_plugins(const fs::path& dir) {
  std::error_code ec;
  for (const PluginLibrary& p : kPlugins) {
    if (!fs::is_regular_file(dir / p.file, ec)) return false;
  }
  return true;
}

Status check_file(std::string& path, const char* option, const fs::path& base) {
  if (path.empty()) return Status::error(std::string("dds security: ") + option + " is empty");
  fs::path p(path);
  if (p.is_relative()) p = base / p;
  std::error_code ec;
  p = fs::absolute(p, ec).lexically_normal();
  path = p.string();
  if (!fs::exists(p, ec)) return Status::error(std::string("dds security: ") + option + " " + path + " does not exist");
  if (!fs::is_regular_file(p, ec)) {
    return Status::error(std::string("dds security: ") + option + " " + path + " is not a regular file");
  }
  if (access(path.c_str(), R_OK) != 0) {
    return Status::error(std::string("dds security: ") + option + " " + path + " is not readable by this user");
  }
  return Status::ok();
}

std::string file_uri(const std::string& path) { return "file:" + path; }

}  // namespace

SecurityFiles security_files_in(const std::string& dir, std::string_view who) {
  const fs::path d(dir);
  const std::string w(who);
  SecurityFiles f;
  f.identity_ca = (d / "identity_ca.pem").string();
  f.permissions_ca = (d / "permissions_ca.pem").string();
  f.governance = (d / "governance.p7s").string();
  f.identity_certificate = (d / (w + "_cert.pem")).string();
  f.private_key = (d / (w + "_key.pem")).string();
  f.permissions = (d / (w + "_permissions.p7s")).string();
  return f;
}

std::optional<std::string> find_security_plugin_dir() {
  // Where the libddsc this process runs with lives; its plugins must be the same build.
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&dds_create_participant), &info) == 0 || info.dli_fname == nullptr) {
    return std::nullopt;
  }
  std::error_code ec;
  const fs::path libddsc = fs::canonical(info.dli_fname, ec);
  if (ec) return std::nullopt;
  const fs::path libdir = libddsc.parent_path();
  for (const fs::path& candidate : {libdir / "libddsc0debian", libdir}) {
    if (has_all_plugins(candidate)) return candidate.string();
  }
  return std::nullopt;
}

Status resolve_security_files(SecurityFiles& files, const std::string& base_dir) {
  const fs::path base = base_dir.empty() ? fs::current_path() : fs::path(base_dir);
  const std::pair<std::string*, const char*> checks[] = {
      {&files.identity_ca, "identity_ca"},   {&files.identity_certificate, "certificate"},
      {&files.private_key, "private_key"},   {&files.permissions_ca, "permissions_ca"},
      {&files.governance, "governance"},     {&files.permissions, "permissions"},
  };
  for (const auto& [path, option] : checks) {
    if (Status st = check_file(*path, option, base); !st) return st;
  }
  struct stat st{};
  if (stat(files.private_key.c_str(), &st) == 0 && (st.st_mode & S_IROTH) != 0) {
    return Status::error("dds security: private_key " + files.private_key +
                         " is readable by every user; chmod o-r it (only this node may hold its key)");
  }
  if (files.plugin_dir.empty()) {
    const auto found = find_security_plugin_dir();
    if (!found) {
      return Status::error(
          "dds security: Cyclone's security plugins (libdds_security_auth.so, libdds_security_ac.so, "
          "libdds_security_crypto.so) are not installed beside libddsc; install them or set plugin_dir");
    }
    files.plugin_dir = *found;
  } else {
    std::string dir = files.plugin_dir;
    std::error_code ec;
    const fs::path p = fs::absolute(fs::path(dir).is_relative() ? base / dir : fs::path(dir), ec);
    if (!has_all_plugins(p)) {
      return Status::error("dds security: plugin_dir " + p.string() +
                           " does not hold libdds_security_auth.so, libdds_security_ac.so and "
                           "libdds_security_crypto.so");
    }
    files.plugin_dir = p.lexically_normal().string();
  }
  return Status::ok();
}

void add_security_properties(dds_qos_t* qos, const SecurityFiles& files) {
  const fs::path dir(files.plugin_dir);
  for (const PluginLibrary& p : kPlugins) {
    const std::string key = std::string("dds.sec.") + p.prefix + ".library.";
    dds_qset_prop(qos, (key + "path").c_str(), (dir / p.file).c_str());
    dds_qset_prop(qos, (key + "init").c_str(), p.init);
    dds_qset_prop(qos, (key + "finalize").c_str(), p.finalize);
  }
  dds_qset_prop(qos, "dds.sec.auth.identity_ca", file_uri(files.identity_ca).c_str());
  dds_qset_prop(qos, "dds.sec.auth.identity_certificate", file_uri(files.identity_certificate).c_str());
  dds_qset_prop(qos, "dds.sec.auth.private_key", file_uri(files.private_key).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions_ca", file_uri(files.permissions_ca).c_str());
  dds_qset_prop(qos, "dds.sec.access.governance", file_uri(files.governance).c_str());
  dds_qset_prop(qos, "dds.sec.access.permissions", file_uri(files.permissions).c_str());
}

}  // namespace insd::dds
