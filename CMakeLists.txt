cmake_minimum_required(VERSION 3.25)
project(sslrl VERSION 0.1.0 DESCRIPTION "Reinforcement-learned soccer skills for the RoboCup SSL" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SSLRL_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(SSLRL_BUILD_BENCHMARKS "Build the standalone Google Benchmark executable" ${PROJECT_IS_TOP_LEVEL})
option(SSLRL_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" ON)
option(SSLRL_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(SSLRL_FUZZ "Build the libFuzzer targets of the net/ decoders (clang)" OFF)
# The Python module (python/, docs/python.md): ON by default when pybind11 and Python's
# development files are found and no sanitizer is on (the asan and fuzz presets also turn it off:
# an extension built with ASan cannot be loaded into a normal python).
# Debian's python3-numpy, python3-torch and pybind11-dev belong to /usr/bin/python3, which is
# preferred to whatever python3 comes first on PATH (a pyenv or conda shim); give
# -DPython3_EXECUTABLE=... to build for another interpreter (it needs numpy).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module NumPy QUIET)
set(PYBIND11_NOPYTHON ON)  # pybind11's headers only: the module is built with FindPython3
find_package(pybind11 CONFIG QUIET)
if(Python3_FOUND AND pybind11_FOUND AND NOT SSLRL_SANITIZE AND NOT SSLRL_FUZZ)
  set(SSLRL_PYTHON_DEFAULT ON)
else()
  set(SSLRL_PYTHON_DEFAULT OFF)
endif()
option(SSLRL_BUILD_PYTHON "Build the Python module sslrl (pybind11, numpy)" ${SSLRL_PYTHON_DEFAULT})
if(SSLRL_BUILD_PYTHON)
  if(NOT (Python3_FOUND AND pybind11_FOUND))
    message(FATAL_ERROR "SSLRL_BUILD_PYTHON is ON but pybind11 or Python3 (Development.Module, NumPy) "
                        "was not found: run scripts/install-deps.sh, or configure with -DSSLRL_BUILD_PYTHON=OFF")
  endif()
  # The libraries are linked into the extension module, so they are compiled position-independent.
  # Debian's g++ already builds PIE executables; -fno-semantic-interposition keeps -fPIC's code
  # as -fPIE's (calls within a library stay direct and inlinable).
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# ccache when the machine has it (scripts/install-deps.sh installs it): a rebuild, or a build
# of another clone of the same sources, compiles only what changed. Paths are hashed relative
# to the source tree, so clones in different folders share the cache.
option(SSLRL_CCACHE "Compile through ccache when it is installed" ON)
find_program(SSLRL_CCACHE_PROGRAM ccache)
if(SSLRL_CCACHE AND SSLRL_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER
      ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=1 ${SSLRL_CCACHE_PROGRAM})
endif()

# MPI for `mpirun sslrl train|report` (docs/scaling.md): ON when Debian's Open MPI is installed.
# Only its C interface is used (from C++: the deprecated C++ bindings are skipped).
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX QUIET)
option(SSLRL_MPI "Build with MPI (mpirun -np N sslrl train|report)" ${MPI_CXX_FOUND})
if(SSLRL_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "SSLRL_MPI is ON but MPI was not found: run scripts/install-deps.sh (libopenmpi-dev), "
                      "or configure with -DSSLRL_MPI=OFF")
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Flags every sslrl target gets. -ffp-contract=off keeps results bit-identical whether or
# not the compiler would fuse multiply-adds, which the determinism tests rely on.
add_library(sslrl_options INTERFACE)
add_library(sslrl::options ALIAS sslrl_options)
target_compile_options(sslrl_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -ffp-contract=off
  $<$<BOOL:${SSLRL_BUILD_PYTHON}>:-fno-semantic-interposition>
  $<$<BOOL:${SSLRL_WARNINGS_AS_ERRORS}>:-Werror>)
if(SSLRL_SANITIZE)
  target_compile_options(sslrl_options INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(sslrl_options INTERFACE -fsanitize=address,undefined)
  # GCC 12's -Wstringop-overflow and -Wmaybe-uninitialized see through ASan's instrumentation
  # and the deeper inlining of a unity build and report bounds no path can reach (a
  # std::vector<char>::resize in tests/rl/model_file_test.cpp, for one). They stay warnings here;
  # the release build, which compiles the same code, keeps them errors.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(sslrl_options INTERFACE -Wno-error=stringop-overflow -Wno-error=maybe-uninitialized)
  endif()
endif()

find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
# cpp-httplib as Debian ships it: a compiled library plus a header, found through pkg-config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# Layers, bottom up (docs/architecture.md): arrows point down only.
add_subdirectory(src/common)
add_subdirectory(src/sim)
add_subdirectory(src/rl)
add_subdirectory(src/perception)
add_subdirectory(src/skills)
add_subdirectory(src/tasks)
add_subdirectory(src/io)
add_subdirectory(src/web)
add_subdirectory(src/net)
add_subdirectory(src/dist)
add_subdirectory(bench)
add_subdirectory(src/app)

if(SSLRL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# After enable_testing(): python/ registers its pytest suite with ctest. Before tests/: Ninja
# starts ready steps in the order they are written, and the module's one large unit, written
# after the test files, was the last step of a clean build, alone on one core.
if(SSLRL_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(SSLRL_BUILD_TESTS)
  add_subdirectory(tests)
endif()
