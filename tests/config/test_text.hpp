// Helpers for config tests: where a piece of text sits in a TOML document, so a test asserts
// the line the validator reports against the document itself.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "insd/config/issue.hpp"

namespace insd::config::test {

// 1-based line of the first occurrence of `needle` in `text`, 0 if absent.
inline int line_of(std::string_view text, std::string_view needle) {
  const std::size_t at = text.find(needle);
  if (at == std::string_view::npos) return 0;
  int line = 1;
  for (std::size_t i = 0; i < at; ++i) line += text[i] == '\n' ? 1 : 0;
  return line;
}

inline std::string all(const std::vector<Issue>& issues) {
  std::string out;
  for (const Issue& i : issues) out += i.format() + "\n";
  return out;
}

}  // namespace insd::config::test
