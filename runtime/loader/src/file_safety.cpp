#include "insd/loader/file_safety.hpp"

#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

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

}  // namespace

std::string check_file_safety(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) {
    return "cannot stat " + path + ": " + std::strerror(errno);
  }
  if (!S_ISREG(st.st_mode)) {
    return "refusing " + path + ": not a regular file";
  }
  if ((st.st_mode & S_IWOTH) != 0) {
    return "refusing " + path +
           ": it is world-writable, so any user could replace the code insd runs; fix: chmod o-w " +
           path;
  }
  const uid_t me = geteuid();
  if (st.st_uid != 0 && st.st_uid != me) {
    return "refusing " + path + ": it is owned by " + user_name(st.st_uid) +
           ", neither root nor the user running insd (" + user_name(me) +
           "); fix: chown root " + path + " (or install it as " + user_name(me) + ")";
  }
  return {};
}

}  // namespace insd::loader
