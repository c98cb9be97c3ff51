#!/usr/bin/env bash
# Runs every test: installs what the build needs, builds the release preset (GCC) and runs its
# suite (GoogleTest and, through ctest, the pytest suite of the Python module), then builds the
# asan preset (clang, address + undefined-behaviour sanitizers) and runs the C++ suite again
# under them, together with a short fuzz pass: the same build holds the net/ decoders' libFuzzer
# targets, and each runs a bounded number of inputs from a fixed seed on its corpus, so a
# decoder regression fails. Two compilers, each object built once per configuration.
# Set SSLRL_SKIP_ASAN=1 to skip the sanitizer pass, SSLRL_SKIP_FUZZ=1 to leave out its fuzz tests.
# Each configuration is a unity build (CMake's UNITY_BUILD: a target's sources compiled in
# batches of 8, so the heavy headers are parsed once per batch, not once per file): about a
# third less compile time from a clean clone (docs/performance.md). SSLRL_UNITY_BUILD=0 turns it
# off; the build directories keep whichever was configured last.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh

jobs=$(nproc)
unity=-DCMAKE_UNITY_BUILD=$([ "${SSLRL_UNITY_BUILD:-1}" = "0" ] && echo OFF || echo ON)
cmake --preset release "$unity"
cmake --build --preset release -j "$jobs"
ctest --preset release

if [ "${SSLRL_SKIP_ASAN:-0}" != "1" ]; then
  # build/asan from before the preset moved to clang holds GCC's objects: start it afresh.
  if [ -f build/asan/CMakeCache.txt ] && ! grep -q '^CMAKE_CXX_COMPILER:.*clang' build/asan/CMakeCache.txt; then
    echo "test.sh: build/asan was configured for another compiler; removing it"
    rm -rf build/asan
  fi
  cmake --preset asan "$unity"
  cmake --build --preset asan -j "$jobs"
  if [ "${SSLRL_SKIP_FUZZ:-0}" = "1" ]; then
    ctest --preset asan --label-exclude fuzz
  else
    ctest --preset asan
  fi
fi
