#!/usr/bin/env bash
# Installs every Debian package gbt needs to build, test and benchmark.
# Idempotent: re-running it only checks that the packages are present.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libompl-dev libboost-dev libboost-filesystem-dev libboost-serialization-dev libboost-system-dev
  libfcl-dev libccd-dev libeigen3-dev
  libassimp-dev libcgal-dev libgmp-dev libmpfr-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-format clang-tidy
  pybind11-dev python3-dev python3-numpy python3-pytest python3-yaml python3-matplotlib
  clang-14 libfuzzer-14-dev libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
