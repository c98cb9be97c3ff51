#!/usr/bin/env bash
# The browser viewer in one command: installs what the build needs, builds sslrl and runs
# `sslrl serve`, which prints the URL to open (the hand-coded shooter plays live). If
# scripts/quickstart.sh has trained Experiment 1, its run directory is shown on the Training
# tab and its model is offered as the "learned" policy. Extra arguments go to `sslrl serve`
# (e.g. --port 9000, --records DIR).
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target sslrl
run=()
if [ -f runs/exp1_stationary_ball/model.sslrl ]; then
  run=(--run runs/exp1_stationary_ball)
fi
exec build/release/src/app/sslrl serve "${run[@]}" "$@"
