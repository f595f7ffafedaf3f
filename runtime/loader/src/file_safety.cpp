#include "insd/loader/file_safety.hpp"

#include <grp.h>
#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string_view>

namespace insd::loader {
namespace {

std::string user_name(uid_t uid) {
  // getpwuid is not thread-safe; getpwuid_r with a fixed buffer is, and names are short.
  passwd entry{};
  passwd* found = nullptr;
  char buffer[1024];
  if (getpwuid_r(uid, &entry, buffer, sizeof buffer, &found) == 0 && found != nullptr) {
    return found->pw_name;
  }
  return "uid " + std::to_string(uid);
}

// The checks both kinds of file share: present, regular, owned by root or by us.
std::string check_common(const std::string& path, const struct stat& st) {
  if (!S_ISREG(st.st_mode)) {
    return "refusing " + path + ": not a regular file";
  }
  const uid_t me = geteuid();
  if (st.st_uid != 0 && st.st_uid != me) {
    return "refusing " + path + ": it is owned by " + user_name(st.st_uid) +
           ", neither root nor the user running insd (" + user_name(me) +
           "); fix: chown root " + path + " (or install it as " + user_name(me) + ")";
  }
  return {};
}

// A group-writable file is only a risk when the group holds other users. Debian gives every
// user a private group of the same name (umask 002 then makes files group-writable), and root's
// group is root: a file whose group is its owner's own private group is as safe as 0644.
bool group_is_owners_private_group(const struct stat& st) {
  passwd pw{};
  passwd* owner = nullptr;
  char pw_buffer[1024];
  if (getpwuid_r(st.st_uid, &pw, pw_buffer, sizeof pw_buffer, &owner) != 0 || owner == nullptr) return false;
  if (owner->pw_gid != st.st_gid) return false;
  group gr{};
  group* found = nullptr;
  char gr_buffer[4096];
  if (getgrgid_r(st.st_gid, &gr, gr_buffer, sizeof gr_buffer, &found) != 0 || found == nullptr) return false;
  if (std::string_view(found->gr_name) != owner->pw_name) return false;
  for (char** member = found->gr_mem; member != nullptr && *member != nullptr; ++member)
    if (std::string_view(*member) != owner->pw_name) return false;
  return true;
}

std::string stat_error(const std::string& path) {
  return "cannot stat " + path + ": " + std::strerror(errno);
}

}  // namespace

std::string check_file_safety(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return stat_error(path);
  if ((st.st_mode & S_IWOTH) != 0 && S_ISREG(st.st_mode)) {
    return "refusing " + path +
           ": it is world-writable, so any user could replace the code insd runs; fix: chmod o-w " +
           path;
  }
  return check_common(path, st);
}

std::string check_config_file_safety(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return {};  // missing: the config reader says so in its words
  const bool group_may_write = (st.st_mode & S_IWGRP) != 0 && !group_is_owners_private_group(st);
  if (((st.st_mode & S_IWOTH) != 0 || group_may_write) && S_ISREG(st.st_mode)) {
    return "refusing the configuration " + path + ": it is writable by " +
           ((st.st_mode & S_IWOTH) != 0 ? "every user" : "its group") +
           ", who could make insd load other plugins or write elsewhere; fix: chmod go-w " + path +
           " (or, for development only, run with --allow-unsafe-config or INSD_ALLOW_UNSAFE_CONFIG=1)";
  }
  return check_common(path, st);
}

bool unsafe_config_allowed_by_env() {
  const char* v = std::getenv("INSD_ALLOW_UNSAFE_CONFIG");
  return v != nullptr && std::string_view(v) == "1";
}

}  // namespace insd::loader
