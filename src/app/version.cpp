#include "app/version.hpp"

namespace sslrl::app {

std::string_view version() {
  return SSLRL_VERSION;
}
std::string_view build_type() {
  return SSLRL_BUILD_TYPE;
}

}  // namespace sslrl::app
