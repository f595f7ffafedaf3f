// The inline definitions of insd::Options (option_view.hpp): the contract is header-only, so a
// plugin needs no library of the runtime's to read its options.
#pragma once

#include <algorithm>
#include <cstring>
#include <initializer_list>

namespace insd {
namespace option_view_detail {

inline std::string quoted(std::string_view key) { return "option '" + std::string{key} + "'"; }

inline bool declared_without_default(const OptionSpec& s) {
  return s.default_toml != nullptr && s.default_toml[0] == '\0';
}

// An integer or a float as a double (a validated float option may still hold an integer when the
// table was built by hand).
inline std::optional<double> as_double(const toml::node& n) {
  if (const auto* f = n.as_floating_point()) return f->get();
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

inline const toml::array& as_array(const toml::node& n, std::string_view key) {
  const toml::array* a = n.as_array();
  if (a == nullptr) throw OptionError(quoted(key) + " holds no array: the table was not validated");
  return *a;
}

inline double element(const toml::node& n, std::string_view key) {
  const std::optional<double> x = as_double(n);
  if (!x) throw OptionError(quoted(key) + " holds a non-number: the table was not validated");
  return *x;
}

}  // namespace option_view_detail

inline Options::Options(const toml::table& given, OptionTable specs) : table_(given), specs_(specs) {
  for (std::size_t i = 0; i < specs_.size; ++i) {
    const OptionSpec& s = specs_.specs[i];
    if (s.default_toml == nullptr || s.default_toml[0] == '\0' || table_.contains(s.key)) continue;
    toml::table parsed;
    try {
      parsed = toml::parse(std::string{"v = "} + s.default_toml);
    } catch (const toml::parse_error& e) {
      throw OptionError(option_view_detail::quoted(s.key) + ": declared default '" + s.default_toml +
                        "' is not TOML: " + std::string{e.description()});
    }
    table_.insert(s.key, *parsed.get("v"));
  }
}

inline const OptionSpec& Options::spec(std::string_view key, std::initializer_list<OptionType> allowed) const {
  for (std::size_t i = 0; i < specs_.size; ++i) {
    const OptionSpec& s = specs_.specs[i];
    if (key != s.key) continue;
    if (allowed.size() != 0 && std::find(allowed.begin(), allowed.end(), s.type) == allowed.end()) {
      throw OptionError(option_view_detail::quoted(key) + " is read with a getter its declared type does not fit");
    }
    return s;
  }
  throw OptionError(option_view_detail::quoted(key) + " is not declared by the plugin");
}

inline const toml::node& Options::value(std::string_view key, const OptionSpec& s) const {
  if (option_view_detail::declared_without_default(s)) {
    throw OptionError(option_view_detail::quoted(key) + " is declared with no default: read it with maybe_*()");
  }
  const toml::node* n = table_.get(key);
  if (n == nullptr) throw OptionError(option_view_detail::quoted(key) + " is required and missing: the table was not validated");
  return *n;
}

inline const toml::node* Options::optional_value(std::string_view key, const OptionSpec& s) const {
  if (!option_view_detail::declared_without_default(s)) {
    throw OptionError(option_view_detail::quoted(key) + " has a declared default: read it without maybe_*()");
  }
  return table_.get(key);
}

inline double Options::number(std::string_view key) const {
  const OptionSpec& s = spec(key, {OptionType::kFloat, OptionType::kInteger, OptionType::kNumberOrKeyword});
  const std::optional<double> x = option_view_detail::as_double(value(key, s));
  if (!x) throw OptionError(option_view_detail::quoted(key) + " holds no number: ask keyword() first");
  return *x;
}

inline std::int64_t Options::integer(std::string_view key) const {
  const OptionSpec& s = spec(key, {OptionType::kInteger});
  const toml::node& n = value(key, s);
  if (const auto* i = n.as_integer()) return i->get();
  throw OptionError(option_view_detail::quoted(key) + " holds no integer: the table was not validated");
}

inline bool Options::flag(std::string_view key) const {
  const OptionSpec& s = spec(key, {OptionType::kBool});
  if (const auto* b = value(key, s).as_boolean()) return b->get();
  throw OptionError(option_view_detail::quoted(key) + " holds no boolean: the table was not validated");
}

inline std::string Options::text(std::string_view key) const {
  const OptionSpec& s = spec(key, {OptionType::kString, OptionType::kEnum});
  if (const auto* t = value(key, s).as_string()) return t->get();
  throw OptionError(option_view_detail::quoted(key) + " holds no string: the table was not validated");
}

inline std::optional<double> Options::maybe_number(std::string_view key) const {
  const OptionSpec& s = spec(key, {OptionType::kFloat, OptionType::kInteger});
  const toml::node* n = optional_value(key, s);
  return n != nullptr ? std::optional<double>{option_view_detail::element(*n, key)} : std::nullopt;
}

inline std::optional<std::int64_t> Options::maybe_integer(std::string_view key) const {
  const OptionSpec& s = spec(key, {OptionType::kInteger});
  const toml::node* n = optional_value(key, s);
  if (n == nullptr) return std::nullopt;
  if (const auto* i = n->as_integer()) return i->get();
  throw OptionError(option_view_detail::quoted(key) + " holds no integer: the table was not validated");
}

inline std::optional<std::string> Options::maybe_text(std::string_view key) const {
  const OptionSpec& s = spec(key, {OptionType::kString, OptionType::kEnum});
  const toml::node* n = optional_value(key, s);
  if (n == nullptr) return std::nullopt;
  if (const auto* t = n->as_string()) return t->get();
  throw OptionError(option_view_detail::quoted(key) + " holds no string: the table was not validated");
}

inline std::optional<std::string> Options::keyword(std::string_view key) const {
  const OptionSpec& s = spec(key, {OptionType::kNumberOrKeyword});
  if (const auto* t = value(key, s).as_string()) return t->get();
  return std::nullopt;
}

inline std::vector<double> Options::numbers_of(const toml::node& n, std::string_view key) {
  std::vector<double> out;
  for (const toml::node& x : option_view_detail::as_array(n, key)) out.push_back(option_view_detail::element(x, key));
  return out;
}

inline std::vector<double> Options::numbers(std::string_view key) const {
  return numbers_of(value(key, spec(key, {OptionType::kFloatArray, OptionType::kIntegerArray})), key);
}

inline std::optional<std::vector<double>> Options::maybe_numbers(std::string_view key) const {
  const toml::node* n = optional_value(key, spec(key, {OptionType::kFloatArray, OptionType::kIntegerArray}));
  return n != nullptr ? std::optional{numbers_of(*n, key)} : std::nullopt;
}

inline std::vector<std::int64_t> Options::integers(std::string_view key) const {
  const OptionSpec& s = spec(key, {OptionType::kIntegerArray});
  std::vector<std::int64_t> out;
  for (const toml::node& n : option_view_detail::as_array(value(key, s), key)) {
    const auto* i = n.as_integer();
    if (i == nullptr) throw OptionError(option_view_detail::quoted(key) + " holds a non-integer: the table was not validated");
    out.push_back(i->get());
  }
  return out;
}

inline std::vector<std::string> Options::texts(std::string_view key) const {
  const OptionSpec& s = spec(key, {OptionType::kStringArray});
  std::vector<std::string> out;
  for (const toml::node& n : option_view_detail::as_array(value(key, s), key)) {
    const auto* t = n.as_string();
    if (t == nullptr) throw OptionError(option_view_detail::quoted(key) + " holds a non-string: the table was not validated");
    out.push_back(t->get());
  }
  return out;
}

inline std::vector<std::array<double, 2>> Options::pairs(std::string_view key) const {
  const OptionSpec& s = spec(key, {OptionType::kPairArray});
  std::vector<std::array<double, 2>> out;
  for (const toml::node& n : option_view_detail::as_array(value(key, s), key)) {
    const toml::array& p = option_view_detail::as_array(n, key);
    if (p.size() != 2) throw OptionError(option_view_detail::quoted(key) + " holds a non-pair: the table was not validated");
    out.push_back({option_view_detail::element(*p.get(0), key), option_view_detail::element(*p.get(1), key)});
  }
  return out;
}

inline std::vector<std::vector<double>> Options::matrix_of(const toml::node& n, std::string_view key) {
  std::vector<std::vector<double>> out;
  for (const toml::node& row : option_view_detail::as_array(n, key)) out.push_back(numbers_of(row, key));
  return out;
}

inline std::vector<std::vector<double>> Options::matrix(std::string_view key) const {
  return matrix_of(value(key, spec(key, {OptionType::kMatrix})), key);
}

inline std::optional<std::vector<std::vector<double>>> Options::maybe_matrix(std::string_view key) const {
  const toml::node* n = optional_value(key, spec(key, {OptionType::kMatrix}));
  return n != nullptr ? std::optional{matrix_of(*n, key)} : std::nullopt;
}

inline Options Options::table(std::string_view key) const {
  const OptionSpec& s = spec(key, {OptionType::kTable});
  const toml::table* t = value(key, s).as_table();
  if (t == nullptr) throw OptionError(option_view_detail::quoted(key) + " holds no table: the table was not validated");
  return Options{*t, OptionTable{s.children, s.n_children}};
}

inline std::vector<Options> Options::tables(std::string_view key) const {
  const OptionSpec& s = spec(key, {OptionType::kTableArray});
  std::vector<Options> out;
  for (const toml::node& n : option_view_detail::as_array(value(key, s), key)) {
    const toml::table* t = n.as_table();
    if (t == nullptr) throw OptionError(option_view_detail::quoted(key) + " holds a non-table: the table was not validated");
    out.emplace_back(*t, OptionTable{s.children, s.n_children});
  }
  return out;
}

inline bool Options::has(std::string_view key) const { return node(key) != nullptr; }

inline const toml::node* Options::node(std::string_view key) const {
  spec(key, {});
  return table_.get(key);
}

}  // namespace insd
