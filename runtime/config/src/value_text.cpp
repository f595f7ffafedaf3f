#include "value_text.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace insd::config::detail {

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string node_text(const toml::node& node) {
  std::ostringstream os;
  node.visit([&os](const auto& n) { os << n; });
  std::string text = os.str();
  constexpr std::size_t kMax = 60;
  if (text.size() > kMax) text = text.substr(0, kMax - 3) + "...";
  return text;
}

std::string_view node_type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string: return "string";
    case toml::node_type::integer: return "integer";
    case toml::node_type::floating_point: return "float";
    case toml::node_type::boolean: return "boolean";
    case toml::node_type::date: return "date";
    case toml::node_type::time: return "time";
    case toml::node_type::date_time: return "date-time";
    case toml::node_type::array: return "array";
    case toml::node_type::table: return "table";
    case toml::node_type::none: break;
  }
  return "nothing";
}

std::vector<std::string> split_choices(const char* choices) {
  std::vector<std::string> out;
  if (choices == nullptr) return out;
  std::string_view rest{choices};
  while (true) {
    const std::size_t bar = rest.find('|');
    out.emplace_back(rest.substr(0, bar));
    if (bar == std::string_view::npos) break;
    rest.remove_prefix(bar + 1);
  }
  return out;
}

std::string quoted_list(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i == 0 ? "\"" : ", \"") + items[i] + "\"";
  return out;
}

bool has_range(const insd::OptionSpec& spec) {
  return std::isfinite(spec.min) || std::isfinite(spec.max);
}

std::string range_text(const insd::OptionSpec& spec) {
  const bool lo = std::isfinite(spec.min), hi = std::isfinite(spec.max);
  if (lo && hi) return "[" + number_text(spec.min) + ", " + number_text(spec.max) + "]";
  if (lo) return ">= " + number_text(spec.min);
  if (hi) return "<= " + number_text(spec.max);
  return {};
}

}  // namespace insd::config::detail
