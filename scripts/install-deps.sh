#!/usr/bin/env bash
# Installs every Debian package hybridnav needs to build, test and run.
# Idempotent: packages already present are left alone. Nothing is fetched
# from anywhere but Debian's package archive.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config clang-format
  clang libclang-rt-14-dev llvm
  libeigen3-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  liboctomap-dev libdynamicedt3d-dev
  libfcl-dev libccd-dev
  libnlopt-dev libnlopt-cxx-dev
  libyaml-cpp-dev
  libcairo2-dev
  libsqlite3-dev sqlite3 libssl-dev
  libopenblas-dev libdnnl-dev libblis-dev libxsmm-dev
  libopenmpi-dev openmpi-bin
  nlohmann-json3-dev libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  pybind11-dev python3-dev python3-numpy
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
