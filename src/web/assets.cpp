#include "web/assets.hpp"

#include <array>

namespace sslrl::web {

namespace {

struct Embedded {
  std::string_view path;
  std::string_view body;
};
constexpr Embedded kEmbedded[] = {
#include "web/assets.inc"
};

constexpr std::string_view content_type(std::string_view path) {
  if (path.ends_with(".html")) return "text/html; charset=utf-8";
  if (path.ends_with(".css")) return "text/css; charset=utf-8";
  if (path.ends_with(".js")) return "text/javascript; charset=utf-8";
  return "application/octet-stream";
}

constexpr auto make_assets() {
  std::array<Asset, std::size(kEmbedded)> a{};
  for (std::size_t i = 0; i < a.size(); ++i) {
    a[i] = {kEmbedded[i].path, content_type(kEmbedded[i].path), kEmbedded[i].body};
  }
  return a;
}
constexpr auto kAssets = make_assets();

}  // namespace

std::span<const Asset> assets() { return kAssets; }

const Asset* find_asset(std::string_view path) {
  for (const Asset& a : kAssets) {
    if (a.path == path) return &a;
  }
  return nullptr;
}

}  // namespace sslrl::web
