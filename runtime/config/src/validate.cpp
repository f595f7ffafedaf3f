#include "insd/config/validate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "insd/loader/closest_name.hpp"
#include "validate_detail.hpp"
#include "value_text.hpp"

namespace insd::config {
namespace {

using detail::has_range;
using detail::node_text;
using detail::node_type_name;
using detail::number_text;
using detail::quoted_list;
using detail::range_text;
using detail::split_choices;

// Where problems go, and the position to use when a node has none (values built in code).
struct Reporter {
  std::string_view file;
  std::vector<Issue>& issues;

  void add(const toml::source_region& at, const toml::source_region& fallback,
           std::string_view where, std::string key, std::string message) const {
    const toml::source_region& r = at.begin.line != 0 ? at : fallback;
    issues.push_back(Issue{std::string{file}, static_cast<int>(r.begin.line),
                           static_cast<int>(r.begin.column), std::move(key), std::move(message),
                           std::string{where}});
  }
};

std::string expected_text(const insd::OptionSpec& s) {
  const std::string n = std::to_string(s.length);
  switch (s.type) {
    case insd::OptionType::kBool: return "a boolean (true or false)";
    case insd::OptionType::kInteger: return "an integer";
    case insd::OptionType::kFloat: return "a number";
    case insd::OptionType::kString: return "a string";
    case insd::OptionType::kEnum: return "one of " + quoted_list(split_choices(s.choices));
    case insd::OptionType::kFloatArray: return "an array of numbers";
    case insd::OptionType::kIntegerArray: return "an array of integers";
    case insd::OptionType::kStringArray: return "an array of strings";
    case insd::OptionType::kPairArray: return "an array of [a, b] pairs of numbers";
    case insd::OptionType::kMatrix:
      return s.length > 0 ? "a " + n + " x " + n + " matrix (an array of " + n +
                                " arrays of " + n + " numbers)"
                          : "a matrix (an array of arrays of numbers)";
    case insd::OptionType::kTable: return "a table";
    case insd::OptionType::kTableArray: return "an array of tables";
    case insd::OptionType::kNumberOrKeyword:
      return "a number or one of " + quoted_list(split_choices(s.choices));
  }
  return "a value";
}

std::string got_text(const toml::node& v) {
  return std::string{node_type_name(v)} + " " + node_text(v);
}

// Checks one value against one declaration and, when it is valid, stores its converted form in
// `out` under `key` (arrays: appends to `out_array`). One instance per table being validated.
class Checker {
 public:
  Checker(const Reporter& r, std::string_view where, const toml::source_region& table_at)
      : r_(r), where_(where), table_at_(table_at) {}

  void put(const toml::node& v, const insd::OptionSpec& s, const std::string& key,
           toml::table& out) const {
    if (auto converted = convert(v, s, key)) {
      converted->get(0)->visit([&](auto&& n) { out.insert_or_assign(key, std::move(n)); });
    }
  }

 private:
  template <class Node>
  static std::optional<toml::array> wrap(Node&& n) {
    toml::array a;
    a.push_back(std::forward<Node>(n));
    return a;
  }

  void issue(const toml::node& at, const std::string& key, std::string message) const {
    r_.add(at.source(), table_at_, where_, key, std::move(message));
  }

  void wrong_type(const toml::node& v, const insd::OptionSpec& s, const std::string& key) const {
    issue(v, key, "expected " + expected_text(s) + ", got " + got_text(v));
  }

  // A number (integer or float) within the declared range, or nothing after an issue.
  std::optional<double> number(const toml::node& v, const insd::OptionSpec& s,
                               const std::string& key, bool integer_only) const {
    std::optional<double> value;
    if (const auto* i = v.as_integer()) value = static_cast<double>(i->get());
    else if (const auto* f = v.as_floating_point(); f != nullptr && !integer_only) value = f->get();
    if (!value) {
      issue(v, key,
            std::string{"expected "} + (integer_only ? "an integer" : "a number") + ", got " +
                got_text(v));
      return std::nullopt;
    }
    // NaN passes an unbounded option (e.g. "not known") but never a bounded one.
    if (*value < s.min || *value > s.max || (std::isnan(*value) && has_range(s))) {
      issue(v, key, "must be " + std::string{std::isfinite(s.min) && std::isfinite(s.max)
                                                  ? "in "
                                                  : ""} +
                        range_text(s) + ", got " + node_text(v));
      return std::nullopt;
    }
    return value;
  }

  bool length_ok(const toml::node& v, const toml::array& a, int length, const std::string& key,
                 std::string_view what) const {
    if (length > 0 && a.size() != static_cast<std::size_t>(length)) {
      issue(v, key,
            "must have " + std::to_string(length) + " " + std::string{what} + ", got " +
                std::to_string(a.size()));
      return false;
    }
    return true;
  }

  std::optional<toml::array> number_array(const toml::node& v, const insd::OptionSpec& s,
                                          const std::string& key, bool integer_only,
                                          int length, std::string_view what) const {
    const toml::array* a = v.as_array();
    if (a == nullptr) {
      wrong_type(v, s, key);
      return std::nullopt;
    }
    if (!length_ok(v, *a, length, key, what)) return std::nullopt;
    toml::array out;
    bool ok = true;
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::optional<double> x =
          number(*a->get(i), s, key + "[" + std::to_string(i) + "]", integer_only);
      if (!x) ok = false;
      // The integer as written: through the double above, values beyond 2^53 round, and the
      // largest ones round past INT64_MAX, which no cast back can hold (found by fuzz_config).
      else if (integer_only) out.push_back(a->get(i)->as_integer()->get());
      else out.push_back(*x);
    }
    return ok ? std::optional<toml::array>{std::move(out)} : std::nullopt;
  }

  std::optional<std::string> choice(const toml::node& v, const insd::OptionSpec& s,
                                    const std::string& key) const {
    const auto choices = split_choices(s.choices);
    const std::string& text = v.as_string()->get();
    if (std::find(choices.begin(), choices.end(), text) != choices.end()) return text;
    std::string msg = "must be " + expected_text(s) + ", got \"" + text + "\"";
    if (auto guess = loader::closest_name(text, choices)) msg += "; did you mean \"" + *guess + "\"?";
    issue(v, key, std::move(msg));
    return std::nullopt;
  }

  // The converted value wrapped in a one-element array (so every type travels the same way).
  std::optional<toml::array> convert(const toml::node& v, const insd::OptionSpec& s,
                                     const std::string& key) const {
    switch (s.type) {
      case insd::OptionType::kBool:
        if (const auto* b = v.as_boolean()) return wrap(*b);
        break;
      case insd::OptionType::kInteger:
        if (v.is_integer()) {
          if (number(v, s, key, true)) return wrap(*v.as_integer());
          return std::nullopt;
        }
        break;
      case insd::OptionType::kFloat:
        if (v.is_number()) {
          if (auto x = number(v, s, key, false)) return wrap(*x);
          return std::nullopt;
        }
        break;
      case insd::OptionType::kString:
        if (const auto* str = v.as_string()) return wrap(*str);
        break;
      case insd::OptionType::kEnum:
        if (v.is_string()) {
          if (auto c = choice(v, s, key)) return wrap(*c);
          return std::nullopt;
        }
        break;
      case insd::OptionType::kNumberOrKeyword:
        if (v.is_number()) {
          if (auto x = number(v, s, key, false)) return wrap(*x);
          return std::nullopt;
        }
        if (v.is_string()) {
          if (auto c = choice(v, s, key)) return wrap(*c);
          return std::nullopt;
        }
        break;
      case insd::OptionType::kFloatArray:
      case insd::OptionType::kIntegerArray:
        if (v.is_array()) {
          const bool integers = s.type == insd::OptionType::kIntegerArray;
          if (auto a = number_array(v, s, key, integers, s.length, "elements")) return wrap(*a);
          return std::nullopt;
        }
        break;
      case insd::OptionType::kStringArray:
        if (const auto* a = v.as_array()) {
          if (!length_ok(v, *a, s.length, key, "elements")) return std::nullopt;
          bool ok = true;
          for (std::size_t i = 0; i < a->size(); ++i) {
            if (!a->get(i)->is_string()) {
              issue(*a->get(i), key + "[" + std::to_string(i) + "]",
                    "expected a string, got " + got_text(*a->get(i)));
              ok = false;
            }
          }
          if (ok) return wrap(*a);
          return std::nullopt;
        }
        break;
      case insd::OptionType::kPairArray:
      case insd::OptionType::kMatrix:
        if (const auto* a = v.as_array()) return rows(v, *a, s, key);
        break;
      case insd::OptionType::kTable:
        if (const auto* t = v.as_table()) {
          return wrap(
              validate(*t, {s.children, s.n_children}, r_.file, nested_where(where_, key),
                       r_.issues));
        }
        break;
      case insd::OptionType::kTableArray:
        if (const auto* a = v.as_array(); a != nullptr && (a->empty() || a->is_array_of_tables())) {
          toml::array out;
          for (std::size_t i = 0; i < a->size(); ++i) {
            out.push_back(validate(*a->get(i)->as_table(), {s.children, s.n_children}, r_.file,
                                   nested_where(where_, key + "." + std::to_string(i)),
                                   r_.issues));
          }
          if (!length_ok(v, *a, s.length, key, "tables")) return std::nullopt;
          return wrap(std::move(out));
        }
        break;
    }
    wrong_type(v, s, key);
    return std::nullopt;
  }

  // kPairArray (rows of 2) and kMatrix (length x length): arrays of number arrays.
  std::optional<toml::array> rows(const toml::node& v, const toml::array& a,
                                  const insd::OptionSpec& s, const std::string& key) const {
    const bool matrix = s.type == insd::OptionType::kMatrix;
    if (!length_ok(v, a, s.length, key, matrix ? "rows" : "pairs")) return std::nullopt;
    const int row_length = matrix ? (s.length > 0 ? s.length : -1) : 2;
    toml::array out;
    bool ok = true;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const toml::node& row = *a.get(i);
      const std::string row_key = key + "[" + std::to_string(i) + "]";
      int expected = row_length;
      if (expected < 0 && a.get(0)->is_array()) {  // any square size: rows must match the count
        expected = static_cast<int>(a.size());
      }
      if (!row.is_array()) {
        issue(row, row_key, "expected " + std::string{matrix ? "a row" : "a pair"} +
                                " (an array of numbers), got " + got_text(row));
        ok = false;
        continue;
      }
      auto converted =
          number_array(row, s, row_key, false, expected, matrix ? "elements" : "numbers");
      if (!converted) ok = false;
      else out.push_back(std::move(*converted));
    }
    return ok ? wrap(std::move(out)) : std::nullopt;
  }

  const Reporter& r_;
  std::string_view where_;
  const toml::source_region& table_at_;
};

}  // namespace

namespace detail {

toml::table validate_impl(const toml::table& table, insd::OptionTable specs, std::string_view file,
                          std::string_view where, std::vector<Issue>& issues,
                          std::span<const std::string_view> ignore_keys, bool report_unknown,
                          const toml::source_region* position) {
  const toml::source_region& table_at = position != nullptr ? *position : table.source();
  const Reporter reporter{file, issues};
  const Checker check{reporter, where, table_at};
  const std::span<const insd::OptionSpec> declared{specs.specs, specs.size};
  toml::table out;

  for (auto&& [k, v] : table) {
    const std::string_view key = k.str();
    if (std::find(ignore_keys.begin(), ignore_keys.end(), key) != ignore_keys.end()) continue;
    const auto spec = std::find_if(declared.begin(), declared.end(),
                                   [&](const insd::OptionSpec& s) { return key == s.key; });
    if (spec != declared.end()) {
      check.put(v, *spec, std::string{key}, out);
      continue;
    }
    if (!report_unknown) continue;
    std::vector<std::string> valid;
    for (const auto& s : declared) valid.emplace_back(s.key);
    for (const auto ig : ignore_keys) valid.emplace_back(ig);
    std::string msg = "unknown key";
    if (auto guess = loader::closest_name(key, valid)) msg += ", did you mean \"" + *guess + "\"?";
    std::sort(valid.begin(), valid.end());
    msg += valid.empty() ? std::string{"; this table takes no keys"}
                         : "; valid keys: " + quoted_list(valid);
    reporter.add(k.source(), v.source(), where, std::string{key}, std::move(msg));
  }

  for (const auto& s : declared) {
    if (table.contains(s.key)) continue;
    if (s.default_toml == nullptr) {
      reporter.add(table_at, table_at, where, s.key,
                   "missing required key (" + expected_text(s) + ": " + s.meaning + ")");
      continue;
    }
    if (*s.default_toml == '\0') continue;  // optional, no default: stays absent
    if (s.type == insd::OptionType::kTable && std::string_view{s.default_toml} == "{}") {
      // An absent sub-table: its own defaults are filled in, its missing keys located here.
      out.insert_or_assign(s.key, validate_impl(toml::table{}, {s.children, s.n_children}, file,
                                                nested_where(where, s.key), issues, {},
                                                report_unknown, &table_at));
      continue;
    }
    // The default is a TOML literal, so it goes through the same checks and conversions as a
    // value from the file; a bad one is the plugin's bug, reported as such.
    std::vector<Issue> default_issues;
    try {
      const toml::table parsed = toml::parse(std::string{"value = "} + s.default_toml);
      const Reporter quiet{file, default_issues};
      const Checker default_check{quiet, where, table_at};
      default_check.put(*parsed.get("value"), s, s.key, out);
    } catch (const toml::parse_error& e) {
      default_issues.push_back(Issue{{}, 0, 0, s.key, std::string{e.description()}, {}});
    }
    if (!default_issues.empty()) {
      reporter.add(table_at, table_at, where, s.key,
                   std::string{"invalid declared default '"} + s.default_toml +
                       "' (a bug in the option table, not in this file): " +
                       default_issues.front().message);
    }
  }
  return out;
}

}  // namespace detail

std::string nested_where(std::string_view where, std::string_view key) {
  if (where.size() >= 2 && where.front() == '[' && where.back() == ']') {
    return std::string{where.substr(0, where.size() - 1)} + "." + std::string{key} + "]";
  }
  if (where.empty()) return "[" + std::string{key} + "]";
  return std::string{where} + "." + std::string{key};
}

std::string_view type_name(insd::OptionType type) {
  switch (type) {
    case insd::OptionType::kBool: return "bool";
    case insd::OptionType::kInteger: return "integer";
    case insd::OptionType::kFloat: return "float";
    case insd::OptionType::kString: return "string";
    case insd::OptionType::kEnum: return "enum";
    case insd::OptionType::kFloatArray: return "float array";
    case insd::OptionType::kIntegerArray: return "integer array";
    case insd::OptionType::kStringArray: return "string array";
    case insd::OptionType::kPairArray: return "pair array";
    case insd::OptionType::kMatrix: return "matrix";
    case insd::OptionType::kTable: return "table";
    case insd::OptionType::kTableArray: return "table array";
    case insd::OptionType::kNumberOrKeyword: return "number or keyword";
  }
  return "value";
}

toml::table validate(const toml::table& table, insd::OptionTable specs, std::string_view file,
                     std::string_view where, std::vector<Issue>& issues,
                     std::span<const std::string_view> ignore_keys) {
  return detail::validate_impl(table, specs, file, where, issues, ignore_keys, true, nullptr);
}

toml::table validate_known(const toml::table& table, insd::OptionTable specs,
                           std::string_view file, std::string_view where,
                           std::vector<Issue>& issues) {
  return detail::validate_impl(table, specs, file, where, issues, {}, false, nullptr);
}

}  // namespace insd::config
