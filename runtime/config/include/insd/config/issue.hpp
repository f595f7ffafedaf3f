// One problem found in a configuration file, located precisely enough to fix without searching.
#pragma once

#include <string>
#include <vector>

namespace insd::config {

struct Issue {
  std::string file;
  int line = 0, column = 0;  // 1-based; 0 = no position (e.g. the file could not be read)
  std::string key;           // the offending key ("" for file-level problems)
  std::string message;
  std::string where;         // the table, e.g. "[source.0]" ("" at the top level)

  // "config/x.toml:12:3: [source.0] rate_hz: must be in [1, 2000], got 5000"
  std::string format() const;
};

// Every issue on its own line, in file order.
std::string format_issues(const std::vector<Issue>& issues);

}  // namespace insd::config
