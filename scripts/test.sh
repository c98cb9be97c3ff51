#!/usr/bin/env bash
# Runs every test: installs what the build needs, builds the release preset and runs its
# suite, then builds and runs the suite again under address + undefined-behaviour
# sanitizers. Set SSLRL_SKIP_ASAN=1 to skip the second pass.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh

jobs=$(nproc)
cmake --preset release
cmake --build --preset release -j "$jobs"
ctest --preset release

if [ "${SSLRL_SKIP_ASAN:-0}" != "1" ]; then
  cmake --preset asan
  cmake --build --preset asan -j "$jobs"
  ctest --preset asan
fi
