#pragma once
// Build identity, from CMake's project() version and build type.

#include <string_view>

namespace sslrl::app {

std::string_view version();     // "0.1.0"
std::string_view build_type();  // "Release", "Debug", ...

}  // namespace sslrl::app
