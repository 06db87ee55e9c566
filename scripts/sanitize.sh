#!/usr/bin/env bash
# The sanitizer stage: every test again in an AddressSanitizer + UndefinedBehaviorSanitizer
# build (its own folder, default build-sanitize; RelWithDebInfo at -O1; ccache). UBSan findings
# abort the test; LeakSanitizer suppresses only the third-party leaks listed in
# cmake/sanitizers/sanitizer_defaults.cpp. Prints the stage's wall time.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${HYBRIDNAV_SANITIZE_BUILD_DIR:-build-sanitize}
start=$SECONDS
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" -DHYBRIDNAV_SANITIZE=address,undefined \
  -DHYBRIDNAV_WERROR=ON -DHYBRIDNAV_BUILD_EXAMPLES=OFF
cmake --build "$build" -j2
built=$SECONDS
ctest --test-dir "$build" --output-on-failure -j2 --timeout 1800
echo "sanitize: build $((built - start)) s, tests $((SECONDS - built)) s"
