#include "app/toml_reader.hpp"

#include <fmt/format.h>

namespace sslrl::app {

// Compact numbers for messages: 4.71, not 4.7100000000000004.
std::string num(double v) {
  return fmt::format("{:.6g}", v);
}
std::string vec(sim::Vec2 v) {
  return fmt::format("({}, {})", num(v.x), num(v.y));
}

std::string join(std::span<const std::string_view> names) {
  std::string out;
  for (auto n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

std::string_view type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

std::vector<ModelOverride> read_model_overrides(const TomlReader& r, const toml::table& model,
                                                const std::string& path) {
  std::vector<ModelOverride> out;
  const auto sections = model_param_sections();
  r.check_keys(model, path, sections);
  for (auto&& [section_key, section_node] : model) {
    const std::string section_path = TomlReader::child(path, section_key.str());
    const toml::table& section = r.table(section_node, section_path);
    std::vector<std::string_view> keys;
    for (const auto& p : model_params()) {
      if (p.section == section_key.str()) keys.push_back(p.key);
    }
    r.check_keys(section, section_path, keys);
    for (auto&& [key, node] : section) {
      const ModelParam* p = find_model_param(section_key.str(), key.str());
      const std::string key_path = TomlReader::child(section_path, key.str());
      const double value =
          p->is_integer()
              ? static_cast<double>(r.integer_in(node, key_path, static_cast<std::int64_t>(p->min),
                                                 static_cast<std::int64_t>(p->max), p->unit))
              : r.number_in(node, key_path, p->min, p->max, p->unit);
      out.push_back({p, value});
    }
  }
  return out;
}

toml::table parse_toml(std::string_view text, std::string_view source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}: TOML syntax error: {}", source, e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
}

}  // namespace sslrl::app
