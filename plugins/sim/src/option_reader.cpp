#include "option_reader.hpp"

#include <limits>

namespace insd::sim {

double as_number(const toml::node* n) {
  if (n == nullptr) return std::numeric_limits<double>::quiet_NaN();
  if (const auto* f = n->as_floating_point()) return f->get();
  if (const auto* i = n->as_integer()) return static_cast<double>(i->get());
  return std::numeric_limits<double>::quiet_NaN();
}

OptionReader::OptionReader(const toml::table& given, const OptionSpec* specs,
                           std::size_t n_specs)
    : table_(given) {
  for (std::size_t i = 0; i < n_specs; ++i) {
    const OptionSpec& s = specs[i];
    if (s.default_toml == nullptr || s.default_toml[0] == '\0' || table_.contains(s.key)) continue;
    try {
      toml::table parsed = toml::parse(std::string("v = ") + s.default_toml);
      if (toml::node* v = parsed.get("v")) table_.insert(s.key, *v);
    } catch (const toml::parse_error&) {
      // A malformed declared default is a programming error caught by the option tests;
      // leaving the key absent makes the caller report it as missing.
    }
  }
}

double OptionReader::number(std::string_view key) const { return as_number(table_.get(key)); }

std::int64_t OptionReader::integer(std::string_view key) const {
  return table_[key].value_or(std::int64_t{0});
}

bool OptionReader::boolean(std::string_view key) const { return table_[key].value_or(false); }

std::string OptionReader::string(std::string_view key) const {
  return table_[key].value_or(std::string{});
}

Eigen::Vector3d OptionReader::vec3(std::string_view key) const {
  Eigen::Vector3d v = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  if (const toml::array* a = table_[key].as_array()) {
    for (std::size_t i = 0; i < 3 && i < a->size(); ++i) v[static_cast<Eigen::Index>(i)] = as_number(a->get(i));
  }
  return v;
}

Eigen::Matrix3d OptionReader::mat3(std::string_view key) const {
  Eigen::Matrix3d m = Eigen::Matrix3d::Constant(std::numeric_limits<double>::quiet_NaN());
  if (const toml::array* rows = table_[key].as_array()) {
    for (std::size_t r = 0; r < 3 && r < rows->size(); ++r) {
      const toml::array* row = rows->get(r)->as_array();
      for (std::size_t c = 0; row != nullptr && c < 3 && c < row->size(); ++c) {
        m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = as_number(row->get(c));
      }
    }
  }
  return m;
}

}  // namespace insd::sim
