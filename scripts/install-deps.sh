#!/usr/bin/env bash
# Installs the Debian packages sslrl needs to build and test. Idempotent: a package that is
# already installed is skipped, and apt-get runs only when something is missing.
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config
  ccache                 # build: a rebuild compiles only what changed (CMakeLists.txt)
  libeigen3-dev          # rl: matrices of the MLP
  libtomlplusplus-dev    # app: scene and experiment configs
  libcli11-dev           # app: command line
  libspdlog-dev libfmt-dev
  nlohmann-json3-dev     # app: --json outputs
  gnuplot-nox            # app: the figures of sslrl report
  libgtest-dev libgmock-dev libbenchmark-dev
  libcpp-httplib-dev     # web: the viewer's HTTP server (sslrl serve)
  chromium               # tests: the browser test drives it headless
  libprotobuf-dev protobuf-compiler  # net: SSL wire formats
  clang libclang-rt-dev  # tests: the fuzz pass (libFuzzer's runtime is in libclang-rt-dev,
                         # only a recommendation of clang, so --no-install-recommends skips it)
  zlib1g-dev             # net: gzip-compressed SSL logs
  libopenmpi-dev openmpi-bin  # dist: mpirun -np N sslrl train|report (docs/scaling.md)
  pybind11-dev python3-dev python3-numpy  # python/: the module sslrl (docs/python.md)
  python3-pytest         # tests: the Python suite (python/tests, run by ctest)
  python3-torch          # examples/ppo_exp1.py and its test (a model-free agent in PyTorch)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# The browser test runs on node and installs playwright-core with npm. A machine may have
# node from elsewhere (with its own npm): only what is missing as a command is installed.
command -v node >/dev/null 2>&1 || missing+=(nodejs)
command -v npm >/dev/null 2>&1 || missing+=(npm)

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  SUDO=sudo
else
  SUDO=
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
