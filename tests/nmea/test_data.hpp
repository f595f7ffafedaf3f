// Helpers shared by the NMEA tests: where the data sets are, and the peer vector file format
// (sentence<TAB>expect_ok<TAB>key=value;key=value..., C escapes in the sentence).
#pragma once

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace insd::nmea::testing {

inline std::string data_dir() {
  const char* d = std::getenv("INSD_DATA_DIR");
  if (d == nullptr || *d == '\0') throw std::runtime_error("INSD_DATA_DIR is not set (run through ctest)");
  return d;
}

inline std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

inline std::string unescape(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '\\' || i + 1 == s.size()) {
      out += s[i];
      continue;
    }
    const char c = s[++i];
    switch (c) {
      case 'r': out += '\r'; break;
      case 'n': out += '\n'; break;
      case 't': out += '\t'; break;
      case '\\': out += '\\'; break;
      case 'x': {
        out += static_cast<char>(std::stoi(std::string(s.substr(i + 1, 2)), nullptr, 16));
        i += 2;
        break;
      }
      default: out += '\\'; out += c; break;
    }
  }
  return out;
}

struct Vector {
  std::string text;
  bool expect_ok = false;
  std::map<std::string, std::string> kv;
  int line = 0;
  std::string get(const std::string& k) const {
    auto it = kv.find(k);
    return it == kv.end() ? std::string{} : it->second;
  }
  bool has(const std::string& k) const { return kv.count(k) != 0; }
};

inline std::vector<Vector> load_vectors(const std::string& path) {
  std::vector<Vector> out;
  int n = 0;
  for (const std::string& line : read_lines(path)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    const auto t1 = line.find('\t');
    const auto t2 = line.find('\t', t1 + 1);
    if (t1 == std::string::npos || t2 == std::string::npos) throw std::runtime_error("bad vector line " + std::to_string(n));
    Vector v;
    v.line = n;
    v.text = unescape(std::string_view(line).substr(0, t1));
    v.expect_ok = line.substr(t1 + 1, t2 - t1 - 1) == "1";
    std::stringstream kvs(line.substr(t2 + 1));
    // Values may contain ';' only inside parentheses (none do in these files).
    for (std::string item; std::getline(kvs, item, ';');) {
      const auto eq = item.find('=');
      if (eq == std::string::npos) continue;
      v.kv[item.substr(0, eq)] = item.substr(eq + 1);
    }
    out.push_back(std::move(v));
  }
  return out;
}

}  // namespace insd::nmea::testing
