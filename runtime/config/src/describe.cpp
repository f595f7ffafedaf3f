#include "insd/config/describe.hpp"

#include "insd/config/validate.hpp"
#include "insd/loader/plugin_loader.hpp"
#include "value_text.hpp"

namespace insd::config {
namespace {

void describe_specs(std::string& out, insd::OptionTable specs, int indent) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  if (specs.size == 0) out += pad + "(no options)\n";
  for (std::size_t i = 0; i < specs.size; ++i) {
    const insd::OptionSpec& s = specs.specs[i];
    out += pad + s.key + "  (" + std::string{type_name(s.type)};
    if (s.length > 0) {
      out += s.type == insd::OptionType::kMatrix
                 ? ", " + std::to_string(s.length) + " x " + std::to_string(s.length)
                 : ", length " + std::to_string(s.length);
    }
    out += ")";
    if (const std::string range = detail::range_text(s); !range.empty()) out += "  range " + range;
    if (s.choices != nullptr) out += "  one of " + detail::quoted_list(detail::split_choices(s.choices));
    if (s.default_toml == nullptr) out += "  required";
    else if (*s.default_toml == '\0') out += "  optional, no default";
    else out += std::string{"  default "} + s.default_toml;
    out += "\n" + pad + "    " + s.meaning + "\n";
    if (s.type == insd::OptionType::kTable || s.type == insd::OptionType::kTableArray) {
      describe_specs(out, {s.children, s.n_children}, indent + 4);
    }
  }
}

}  // namespace

std::string describe_options(std::string_view title, insd::OptionTable specs) {
  std::string out = std::string{title} + "\n";
  describe_specs(out, specs, 2);
  return out;
}

std::string describe(const insd::PluginDescriptor& d) {
  auto text = [](const char* s) { return std::string{s != nullptr ? s : ""}; };
  std::string out = "Plugin " + text(d.name) + "\n";
  out += "  kind         " + std::string{loader::kind_name(d.kind)} + "\n";
  out += "  version      " + text(d.version) + "\n";
  out += "  description  " + text(d.description) + "\n\n";
  out += describe_options("Options:", d.options);
  return out;
}

}  // namespace insd::config
