// The typed view a plugin reads its options through: the validated config table plus the
// plugin's declared OptionSpec table (options.hpp), so every default comes from the declaration.
//
//   insd::Status configure(const insd::PluginConfig& cfg) override {
//     const insd::Options opts(cfg.options, kOptions);
//     rate_hz_ = opts.number("rate_hz");                 // the given value, else the declared default
//     if (auto d = opts.maybe_number("declination_deg"))  // declared with default_toml = ""
//       declination_rad_ = deg_to_rad(*d);               // else: what the site or a preset says
//     ...
//
// The runtime has validated the table (types, ranges, lengths, choices) and filled in the
// defaults before configure(); the view fills them in again for tables built by hand (a test),
// so both paths read the same values. It re-checks nothing of the user's: what it checks is the
// plugin's own code, and a mistake there is a programming error, thrown as OptionError (configure
// is not real-time; the runtime reports the exception as the plugin's configure failure):
//   - a key the declaration does not have (a typo would otherwise read a silent default);
//   - a getter that does not fit the declared type (flag() of a float option);
//   - number()/text()/... of a key declared with no default (default_toml = ""): it may be absent,
//     so maybe_number()/maybe_text() must be used, and the plugin says what absence means;
//   - maybe_*() of a key that has a declared default (that would write the default twice).
//
// Where a default depends on something else (a sensor preset, the vehicle kind, the attitude
// model), the option is declared with default_toml = "" and a `meaning` that says so ("default:
// from the vehicle"), and the plugin resolves, in one place: explicit option > preset > the
// default its core documents.
//
// Configure-time only: it copies the table and allocates. Nothing here is for the real-time path.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "insd/options.hpp"

namespace insd {

// A plugin read its options in a way its declaration does not allow (see above).
class OptionError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

class Options {
 public:
  Options(const toml::table& given, OptionTable specs);
  template <class Specs>  // a declared array: OptionSpec[N] or std::array (options.hpp's options_of)
    requires requires(const Specs& s) { options_of(s); }
  Options(const toml::table& given, const Specs& specs) : Options(given, options_of(specs)) {}

  // Scalars with a value (given or declared default).
  double number(std::string_view key) const;        // kFloat, kInteger, or kNumberOrKeyword holding a number
  std::int64_t integer(std::string_view key) const; // kInteger
  bool flag(std::string_view key) const;            // kBool
  std::string text(std::string_view key) const;     // kString, kEnum
  // Scalars declared with no default: nullopt when absent.
  std::optional<double> maybe_number(std::string_view key) const;
  std::optional<std::int64_t> maybe_integer(std::string_view key) const;
  std::optional<std::string> maybe_text(std::string_view key) const;
  // kNumberOrKeyword: the keyword when the value is one of `choices`, else nullopt (a number).
  std::optional<std::string> keyword(std::string_view key) const;

  // Arrays.
  std::vector<double> numbers(std::string_view key) const;  // kFloatArray, kIntegerArray (as doubles)
  std::vector<std::int64_t> integers(std::string_view key) const;     // kIntegerArray
  std::vector<std::string> texts(std::string_view key) const;         // kStringArray
  std::vector<std::array<double, 2>> pairs(std::string_view key) const;  // kPairArray
  std::vector<std::vector<double>> matrix(std::string_view key) const;   // kMatrix, row by row
  // Arrays declared with no default: nullopt when absent.
  std::optional<std::vector<double>> maybe_numbers(std::string_view key) const;
  std::optional<std::vector<std::vector<double>>> maybe_matrix(std::string_view key) const;

  // Nested tables, each a view over its declared children (their defaults filled in too).
  Options table(std::string_view key) const;                // kTable
  std::vector<Options> tables(std::string_view key) const;  // kTableArray

  // Whether the key has a value (given, or a declared default), and the value itself (nullptr
  // when absent) for a plugin that parses its own structures. Any declared key.
  bool has(std::string_view key) const;
  const toml::node* node(std::string_view key) const;
  // The table with the defaults filled in, for code that takes a toml::table (a core's loader).
  const toml::table& raw() const { return table_; }
  OptionTable specs() const { return specs_; }

 private:
  const OptionSpec& spec(std::string_view key, std::initializer_list<OptionType> allowed) const;
  const toml::node& value(std::string_view key, const OptionSpec& s) const;
  const toml::node* optional_value(std::string_view key, const OptionSpec& s) const;
  static std::vector<double> numbers_of(const toml::node& n, std::string_view key);
  static std::vector<std::vector<double>> matrix_of(const toml::node& n, std::string_view key);

  toml::table table_;
  OptionTable specs_;
};

}  // namespace insd

#include "insd/option_view_impl.hpp"
