#pragma once
// Typed, checked reading of TOML documents (scene files, experiment configs): every failure
// throws InputError naming the file, the line and the key path, with the allowed values.

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "app/scene.hpp"
#include "sim/vec2.hpp"

namespace sslrl::app {

// Compact numbers for messages: 4.71, not 4.7100000000000004.
std::string num(double v);
std::string vec(sim::Vec2 v);
std::string join(std::span<const std::string_view> names);
std::string_view type_name(const toml::node& node);

// Reads typed values out of a parsed TOML document. Every failure throws InputError naming
// the file, the line and the key path.
class TomlReader {
 public:
  explicit TomlReader(std::string source) : source_(std::move(source)) {}

  Origin origin(const toml::node& node, std::string path) const {
    return Origin{source_, static_cast<int>(node.source().begin.line), std::move(path)};
  }

  [[noreturn]] void fail(const toml::node& node, const std::string& path,
                         std::string_view problem) const {
    throw InputError(fmt::format("{}: {}", origin(node, path).name(), problem));
  }

  // Refuses every key of `table` not in `allowed`: a misspelt key must never pass silently.
  void check_keys(const toml::table& table, const std::string& path,
                  std::span<const std::string_view> allowed) const {
    for (auto&& [key, node] : table) {
      if (std::find(allowed.begin(), allowed.end(), key.str()) == allowed.end()) {
        fail(node, child(path, key.str()),
             fmt::format("unknown key; allowed keys: {}", join(allowed)));
      }
    }
  }

  static std::string child(const std::string& path, std::string_view key) {
    return path.empty() ? std::string(key) : fmt::format("{}.{}", path, key);
  }

  double number(const toml::node& node, const std::string& path, std::string_view unit) const {
    double v = 0.0;
    if (auto i = node.as_integer()) {
      v = static_cast<double>(i->get());
    } else if (auto f = node.as_floating_point()) {
      v = f->get();
    } else {
      fail(node, path,
           fmt::format("expected a number{}, got {}", unit_suffix(unit), type_name(node)));
    }
    if (!std::isfinite(v)) fail(node, path, fmt::format("must be a finite number, got {}", v));
    return v;
  }

  double number_in(const toml::node& node, const std::string& path, double min, double max,
                   std::string_view unit) const {
    const double v = number(node, path, unit);
    if (v < min || v > max) {
      fail(node, path,
           fmt::format("{} is out of range; allowed [{}, {}]{}", num(v), num(min), num(max),
                       unit_suffix(unit)));
    }
    return v;
  }

  std::int64_t integer_in(const toml::node& node, const std::string& path, std::int64_t min,
                          std::int64_t max, std::string_view unit = {}) const {
    auto i = node.as_integer();
    if (!i) fail(node, path, fmt::format("expected an integer, got {}", type_name(node)));
    const std::int64_t v = i->get();
    if (v < min || v > max) {
      fail(node, path,
           fmt::format("{} is out of range; allowed [{}, {}]{}", v, min, max, unit_suffix(unit)));
    }
    return v;
  }

  // [x, y] of two numbers.
  sim::Vec2 vec2(const toml::node& node, const std::string& path, std::string_view unit) const {
    auto a = node.as_array();
    if (!a || a->size() != 2) {
      fail(node, path,
           fmt::format("expected an array of 2 numbers [x, y]{}, got {}", unit_suffix(unit),
                       a ? fmt::format("{} elements", a->size()) : std::string(type_name(node))));
    }
    return {number((*a)[0], path + "[0]", unit), number((*a)[1], path + "[1]", unit)};
  }

  std::string_view string(const toml::node& node, const std::string& path) const {
    auto s = node.as_string();
    if (!s) fail(node, path, fmt::format("expected a string, got {}", type_name(node)));
    return s->get();
  }

  bool boolean(const toml::node& node, const std::string& path) const {
    auto b = node.as_boolean();
    if (!b) fail(node, path, fmt::format("expected true or false, got {}", type_name(node)));
    return b->get();
  }

  const toml::table& table(const toml::node& node, const std::string& path) const {
    auto t = node.as_table();
    if (!t) fail(node, path, fmt::format("expected a table, got {}", type_name(node)));
    return *t;
  }

  // An array of tables ([[robot]]); a single table ([robot]) is refused with a hint.
  const toml::array& table_array(const toml::node& node, const std::string& path) const {
    auto a = node.as_array();
    if (!a || !a->is_array_of_tables()) {
      fail(node, path,
           fmt::format("expected an array of tables ([[{}]] sections), got {}", path,
                       type_name(node)));
    }
    return *a;
  }

  const toml::node& required(const toml::table& table, const toml::node& where,
                             const std::string& path, std::string_view key) const {
    const toml::node* n = table.get(key);
    if (!n) fail(where, path, fmt::format("missing required key '{}'", key));
    return *n;
  }

 private:
  static std::string unit_suffix(std::string_view unit) {
    return unit.empty() ? std::string() : fmt::format(" {}", unit);
  }

  std::string source_;
};


// Parses a TOML document; a syntax error throws InputError "source:line:column: ...".
toml::table parse_toml(std::string_view text, std::string_view source);

// The [model.<section>] overrides of a document under `path` (key = sim::...Params member).
std::vector<ModelOverride> read_model_overrides(const TomlReader& r, const toml::table& model,
                                                const std::string& path);

}  // namespace sslrl::app
