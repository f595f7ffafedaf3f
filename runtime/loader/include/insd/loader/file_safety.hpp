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

}  // namespace insd::loader
