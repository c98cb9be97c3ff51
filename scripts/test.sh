#!/usr/bin/env bash
# Runs every test: installs what the build needs, builds the release preset and runs its
# suite (GoogleTest and, through ctest, the pytest suite of the Python module), then builds
# and runs the C++ suite again under address + undefined-behaviour
# sanitizers, then a short fuzz pass (clang, libFuzzer): every decoder's fuzz target runs a
# bounded number of inputs from a fixed seed on its corpus, so a decoder regression fails.
# Set SSLRL_SKIP_ASAN=1 or SSLRL_SKIP_FUZZ=1 to skip a pass.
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
  cmake --preset asan "$unity"
  cmake --build --preset asan -j "$jobs"
  ctest --preset asan
fi

if [ "${SSLRL_SKIP_FUZZ:-0}" != "1" ]; then
  cmake --preset fuzz "$unity"
  cmake --build --preset fuzz -j "$jobs" --target sslrl_fuzz
  ctest --preset fuzz
fi
