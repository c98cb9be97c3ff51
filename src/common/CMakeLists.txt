# common: header-only pieces shared by sim and rl, which never include each other.
add_library(sslrl_common INTERFACE)
add_library(sslrl::common ALIAS sslrl_common)
target_include_directories(sslrl_common INTERFACE ${PROJECT_SOURCE_DIR}/src)
