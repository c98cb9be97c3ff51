#include "app/world.hpp"

#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/toml_reader.hpp"

namespace sslrl::app {
namespace {

constexpr ShippedWorld kShippedWorlds[] = {
#include "app/shipped_worlds.inc"
};

constexpr std::array<std::string_view, 3> kWorldKeys = {"name", "title", "model"};
constexpr std::array<std::string_view, 4> kSections = {"ball", "robot", "kicker", "vision"};

}  // namespace

void WorldPreset::apply(sim::ModelParams& params) const {
  for (const ModelOverride& o : overrides) set_param(params, *o.param, o.value);
}

std::span<const ShippedWorld> shipped_worlds() { return kShippedWorlds; }

std::string shipped_world_names() {
  std::string s;
  for (const ShippedWorld& w : kShippedWorlds) s += (s.empty() ? "" : ", ") + std::string(w.name);
  return s;
}

WorldPreset parse_world(std::string_view text, std::string_view source) {
  const toml::table doc = parse_toml(text, source);
  const TomlReader r{std::string(source)};
  r.check_keys(doc, "", kWorldKeys);
  WorldPreset w;
  w.source = std::string(source);
  w.text = std::string(text);
  if (auto n = doc.get("name")) w.name = std::string(r.string(*n, "name"));
  if (auto n = doc.get("title")) w.title = std::string(r.string(*n, "title"));
  if (w.name.empty()) w.name = "world";
  if (auto n = doc.get("model")) {
    const toml::table& model = r.table(*n, "model");
    // A world is everything but the field and the clock, which belong to the experiment.
    r.check_keys(model, "model", kSections);
    w.overrides = read_model_overrides(r, model, "model");
  }
  sim::ModelParams check;
  w.apply(check);
  if (const std::string e = sim::validate(check); !e.empty()) throw InputError(fmt::format("{}: {}", source, e));
  return w;
}

WorldPreset load_world(const std::string& name_or_path) {
  for (const ShippedWorld& w : kShippedWorlds) {
    if (w.name == name_or_path) return parse_world(w.text, fmt::format("<shipped world {}>", w.name));
  }
  std::error_code ec;
  if (name_or_path.find('/') == std::string::npos && name_or_path.find(".toml") == std::string::npos &&
      !std::filesystem::exists(name_or_path, ec)) {
    throw InputError(fmt::format("--world: '{}' is not a world; shipped: {} (or give a world file)", name_or_path,
                                 shipped_world_names()));
  }
  std::ifstream in(name_or_path, std::ios::binary);
  if (!in) throw InputError(fmt::format("--world: cannot read the world file {}", name_or_path));
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_world(ss.str(), name_or_path);
}

}  // namespace sslrl::app
