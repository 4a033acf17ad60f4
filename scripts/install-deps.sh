#!/usr/bin/env bash
# Installs every build, test and benchmark dependency of conetrace from Debian 12 packages.
# Idempotent: does nothing when everything is already there; runs `apt-get update` only when needed.
set -euo pipefail

packages=(
  cmake ninja-build g++ pkg-config
  libembree-dev libtbb-dev libassimp-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libstb-dev libopenexr-dev libmeshoptimizer-dev libopenimageio-dev openimageio-tools libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox clang-14 libclang-rt-14-dev
  help2man man-db
  pybind11-dev python3-dev python3-numpy python3-pytest
  libopenmpi-dev openmpi-bin
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  exit 0
fi

if [[ $(id -u) -ne 0 ]]; then
  SUDO=sudo
else
  SUDO=
fi

echo "install-deps: installing ${missing[*]} (this can take a few minutes)" >&2
export DEBIAN_FRONTEND=noninteractive
# Update the package lists when they are missing or older than a day, or when an install fails on them.
lists=/var/lib/apt/lists
if [[ -z $(find "$lists" -maxdepth 1 -name '*Packages*' -mmin -1440 2>/dev/null | head -1) ]]; then
  $SUDO apt-get update -qq
fi
if ! $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null; then
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
