#!/usr/bin/env bash
# The main job on its embedded default: installs what the build needs, builds sslrl and
# runs the default scene (a robot drives at the ball and shoots), printing what happened.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target sslrl
exec build/release/src/app/sslrl sim --json build/release/demo_trajectory.json "$@"
