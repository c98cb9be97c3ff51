#pragma once
// The viewer's static files (web/*), compiled in at build time.

#include <span>
#include <string_view>

namespace sslrl::web {

struct Asset {
  std::string_view path;          // URL path, e.g. "/viewer.js"
  std::string_view content_type;
  std::string_view body;
};

std::span<const Asset> assets();
// The asset at `path`, or null.
const Asset* find_asset(std::string_view path);

}  // namespace sslrl::web
