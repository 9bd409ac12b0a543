#!/usr/bin/env bash
# Installs the Debian packages rarl needs to build, test and benchmark.
# Idempotent: checks what is installed first and says nothing when all is there.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libtorch-dev libopenblas-dev
  libcairo2-dev libgif-dev fonts-dejavu-core
  coinor-libcbc-dev libgraphviz-dev
  libcpp-httplib-dev
  libgloo-dev
  clang
  pybind11-dev python3-dev python3-numpy
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "setup: installing ${missing[*]}"
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
