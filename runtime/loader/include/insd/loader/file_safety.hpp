// Whether a plugin file is safe to map into the insd process.
//
// insd often runs as root with real-time privileges, so code that someone else could have written
// must not be loaded: the file must not be world-writable, and must be owned by root or by the
// user running insd. (Group-writable files are allowed: installing by a deploy group is normal.)
#pragma once

#include <string>

namespace insd::loader {

// "" when safe; otherwise the reason and how to fix it, naming the file.
std::string check_file_safety(const std::string& path);

// The same for a configuration file, which decides which code insd loads (plugin_path) and
// where it writes: stricter, refused when writable by its group as well as by others.
// A file that does not exist is not judged here ("": reading it reports that). Development
// may bypass it: `insd --allow-unsafe-config` or INSD_ALLOW_UNSAFE_CONFIG=1.
std::string check_config_file_safety(const std::string& path);
// True when INSD_ALLOW_UNSAFE_CONFIG is set to 1 in the environment.
bool unsafe_config_allowed_by_env();

}  // namespace insd::loader
