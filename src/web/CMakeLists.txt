# web: the browser viewer served by `sslrl serve`: live simulation, replays, training
# dashboard. The static page (web/ at the top of the tree) is compiled into the library, so
# the binary serves it from any directory and nothing is fetched at run time.
set(SSLRL_WEB_ASSETS index.html style.css viewer.js)
set(SSLRL_WEB_ASSET_ENTRIES "")
foreach(name IN LISTS SSLRL_WEB_ASSETS)
  set(file ${PROJECT_SOURCE_DIR}/web/${name})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
  file(READ ${file} text)
  string(FIND "${text}" ")sslrl_asset\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "web/${name} contains the raw-string delimiter )sslrl_asset\"")
  endif()
  string(APPEND SSLRL_WEB_ASSET_ENTRIES "{\"/${name}\", R\"sslrl_asset(${text})sslrl_asset\"},\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/web/assets.inc
  CONTENT "@SSLRL_WEB_ASSET_ENTRIES@" @ONLY)

add_library(sslrl_web assets.cpp frame_hub.cpp guarded_server.cpp live_session.cpp policy.cpp server.cpp)
add_library(sslrl::web ALIAS sslrl_web)
target_include_directories(sslrl_web PUBLIC ${PROJECT_SOURCE_DIR}/src
  PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(sslrl_web
  PUBLIC sslrl::tasks sslrl::io sslrl::rl nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE sslrl::options PkgConfig::HTTPLIB fmt::fmt)
# The embedded files are longer than the 4095 characters ISO C++ guarantees in a literal;
# GCC and Clang take any length.
set_source_files_properties(assets.cpp PROPERTIES COMPILE_OPTIONS -Wno-overlength-strings)
# httplib.h brings <resolv.h>, whose _res macro breaks Eigen's headers included after it: the
# files that include it are never merged into a unity build's translation units.
set_source_files_properties(guarded_server.cpp server.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
