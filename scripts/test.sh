#!/usr/bin/env bash
# Installs the dependencies, builds hybridnav (Release, warnings as errors) and runs every test;
# then the reliability stages: every test again under ASan + UBSan (scripts/sanitize.sh) and
# a short run of every fuzz harness (scripts/fuzz.sh, about 2 s each). HYBRIDNAV_QUICK=1 stops
# after the Release tests.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
build_dir=${HYBRIDNAV_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DHYBRIDNAV_WERROR=ON
cmake --build "$build_dir" -j2
ctest --test-dir "$build_dir" --output-on-failure -j2 --timeout 900
[ "${HYBRIDNAV_QUICK:-0}" = 1 ] && exit 0
scripts/sanitize.sh
scripts/fuzz.sh 2
