// Helpers shared by the NMEA tests: where the data sets are, and the peer vector file format
// (sentence<TAB>expect_ok<TAB>key=value;key=value..., C escapes in the sentence).
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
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

// gpsd's complete fix of each epoch in a capture's .chk: the TPV it printed right after the
// epoch's RMC.
inline std::vector<std::string> gpsd_rmc_tpvs(const std::string& capture) {
  std::vector<std::string> out;
  const auto chk = read_lines(capture + ".chk");
  for (std::size_t i = 0; i + 1 < chk.size(); ++i) {
    if (chk[i].rfind("$GPRMC", 0) == 0 && chk[i + 1].find("\"class\":\"TPV\"") != std::string::npos) {
      out.push_back(chk[i + 1]);
    }
  }
  return out;
}

// The raw text of a JSON member ("lat":51.484371667 -> "51.484371667"), "<absent>" without it.
inline std::string json_member(const std::string& j, const std::string& key) {
  const auto p = j.find("\"" + key + "\":");
  if (p == std::string::npos) return "<absent>";
  const auto start = p + key.size() + 3;
  return j.substr(start, j.find_first_of(",}", start) - start);
}

// A capture's sentences (comments and blank lines left out, CR kept off) with one space put before
// the '$' of its n-th RMC (0-based), the way a receiver seen in the field sends it. No capture in
// ../shared/data has that byte, so the tests make one from a real capture whose .chk says what
// gpsd decodes from the sentence.
inline std::vector<std::string> with_space_before_rmc(const std::string& capture, int n) {
  std::vector<std::string> out;
  int rmc = 0;
  for (std::string l : read_lines(capture)) {
    if (!l.empty() && l.back() == '\r') l.pop_back();
    if (l.empty() || l[0] == '#') continue;
    if (l.rfind("$GPRMC", 0) == 0 && rmc++ == n) l.insert(0, " ");
    out.push_back(l);
  }
  return out;
}

// Lines written to a file of their own under the temp folder, removed with the object.
class TempFile {
 public:
  explicit TempFile(const std::vector<std::string>& lines) {
    static int n = 0;
    path_ = (std::filesystem::temp_directory_path() /
             ("insd_nmea_" + std::to_string(::getpid()) + "_" + std::to_string(n++) + ".log"))
                .string();
    std::ofstream out(path_);
    for (const auto& l : lines) out << l << "\r\n";
  }
  ~TempFile() { std::remove(path_.c_str()); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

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
