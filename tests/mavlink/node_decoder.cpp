#include "node_decoder.hpp"

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

namespace insd::mavlink_test {
namespace {

Decoded parse_line(const std::string& line) {
  Decoded d;
  std::istringstream in(line);
  std::string token;
  while (in >> token) {
    const auto eq = token.find('=');
    if (eq != std::string::npos) d.fields[token.substr(0, eq)] = token.substr(eq + 1);
  }
  return d;
}

}  // namespace

double Decoded::number(const std::string& key) const {
  const auto it = fields.find(key);
  EXPECT_NE(it, fields.end()) << "the decoder gave no " << key;
  if (it == fields.end()) return std::numeric_limits<double>::quiet_NaN();
  if (it->second == "NaN") return std::numeric_limits<double>::quiet_NaN();
  return std::stod(it->second);
}

const std::string& Decoded::text(const std::string& key) const {
  static const std::string kNone;
  const auto it = fields.find(key);
  return it == fields.end() ? kNone : it->second;
}

std::vector<Decoded> DecodeResult::named(const std::string& name) const {
  std::vector<Decoded> out;
  for (const Decoded& p : packets)
    if (p.text("name") == name) out.push_back(p);
  return out;
}

DecodeResult decode_with_node(std::span<const std::uint8_t> bytes) {
  char path[] = "/tmp/insd_mavlink_XXXXXX";
  const int fd = mkstemp(path);
  EXPECT_GE(fd, 0);
  if (fd >= 0) {
    EXPECT_EQ(write(fd, bytes.data(), bytes.size()), static_cast<ssize_t>(bytes.size()));
    close(fd);
  }
  const std::string command = std::string("NODE_PATH='") + INSD_MAVLINK_NODE_MODULES + "' '" + INSD_NODE + "' '" +
                              INSD_MAVLINK_DECODER + "' '" + path + "'";
  DecodeResult result;
  FILE* pipe = popen(command.c_str(), "r");
  EXPECT_NE(pipe, nullptr);
  if (pipe != nullptr) {
    std::string line;
    std::array<char, 4096> chunk{};
    std::string all;
    while (std::fgets(chunk.data(), static_cast<int>(chunk.size()), pipe) != nullptr) all += chunk.data();
    EXPECT_EQ(pclose(pipe), 0) << "decode.js failed: " << all;
    std::istringstream lines(all);
    while (std::getline(lines, line)) {
      if (line.rfind("summary ", 0) == 0) result.summary = parse_line(line);
      else if (!line.empty()) result.packets.push_back(parse_line(line));
    }
  }
  unlink(path);
  return result;
}

}  // namespace insd::mavlink_test
