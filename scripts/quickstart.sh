#!/usr/bin/env bash
# The main job on its embedded default: installs what the build needs, builds sslrl, trains
# Experiment 1 (shooting a stationary ball) with TD value iteration, and evaluates the
# learned skill and the hand-coded shooter on the same 500 test episodes.
# Extra arguments go to `sslrl train` (e.g. --threads 1, --episodes 2000).
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target sslrl
exec build/release/src/app/sslrl train --out runs/exp1_stationary_ball "$@"
