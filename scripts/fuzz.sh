#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz, clang, ASan + UBSan) and runs each for SECONDS
# (default 60) on a corpus made at run time from tests/fuzz/corpus/<harness>, the project's
# data/ and the external benchmark data (../shared/data, or HYBRIDNAV_SHARED_DATA).
#
#   scripts/fuzz.sh [SECONDS]
#
# Environment:
#   HYBRIDNAV_FUZZ_BUILD_DIR  build folder (default build-fuzz; an existing folder configured
#                             with HYBRIDNAV_FUZZ=ON is reused as it is)
#   HYBRIDNAV_FUZZ_ONLY       space-separated harness names to run (default: all)
#   HYBRIDNAV_FUZZ_RUNS       stop each harness after this many executions instead of SECONDS
#   HYBRIDNAV_FUZZ_JOBS       build parallelism (default 2)
#   HYBRIDNAV_FUZZ_KEEP_GOING 1: after a hang or a memory blow-up, keep the input among the
#                             findings and fuzz on (with HYBRIDNAV_FUZZ_RUNS: until that many
#                             executions in all); a crash still stops the harness
#
# The working corpus of each harness (what libFuzzer adds) stays in
# <build>/fuzz/<harness>/corpus between runs; findings go to <build>/fuzz/<harness>/ as
# crash-*, leak-*, timeout-*, oom-* files. Prints one line per harness (executions, rate,
# corpus size, findings) and exits 1 when any harness found something.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
build=${HYBRIDNAV_FUZZ_BUILD_DIR:-build-fuzz}
shared=${HYBRIDNAV_SHARED_DATA:-../shared/data}
jobs=${HYBRIDNAV_FUZZ_JOBS:-2}
all="map_server movingai npy_barn scene bt safetensors train_config corruption trajectory"
only=${HYBRIDNAV_FUZZ_ONLY:-$all}

if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -gline-tables-only -DNDEBUG" -DHYBRIDNAV_FUZZ=ON \
    -DHYBRIDNAV_BUILD_TESTS=OFF -DHYBRIDNAV_BUILD_APPS=OFF -DHYBRIDNAV_BUILD_EXAMPLES=OFF >/dev/null
elif ! grep -q '^HYBRIDNAV_FUZZ:BOOL=ON' "$build/CMakeCache.txt"; then
  echo "fuzz: $build is not configured with -DHYBRIDNAV_FUZZ=ON" >&2
  exit 2
fi
cmake --build "$build" -j"$jobs" --target fuzzers

# The longest input worth mutating, per harness.
max_len() {
  case $1 in
    map_server | npy_barn | safetensors) echo 16384 ;;
    movingai | bt) echo 8192 ;;
    *) echo 4096 ;;
  esac
}

# seeds HARNESS DIR: the hand-made seeds, and seeds made from the repository's and the
# external data.
seeds() {
  local h=$1 out=$2 f n img
  cp tests/fuzz/corpus/"$h"/* "$out"/ 2>/dev/null || true
  case $h in
    map_server)
      # YAML, the line "#pgm", then the image: the BARN maps and nav2's (their first 16 KB).
      n=0
      for f in "$shared"/barn/map_files/*.yaml "$shared"/rosmaps/*.yaml; do
        [ -f "$f" ] || continue
        img=$(dirname "$f")/$(sed -n 's/^image: *//p' "$f" | tr -d '\r')
        [ -f "$img" ] || continue
        { cat "$f"; printf '\n#pgm\n'; head -c 16384 "$img"; } >"$out/$(basename "$f").seed"
        n=$((n + 1))
        [ "$n" -lt 24 ] || break
      done
      ;;
    movingai)
      # Small maps whole, 32 x 32 corners of the large ones, the first lines of each .scen.
      for f in "$shared"/movingai/*/*.map; do
        [ -f "$f" ] || continue
        if [ "$(wc -c <"$f")" -lt 8192 ]; then
          cp "$f" "$out/$(basename "$f")"
        else
          { printf 'type octile\nheight 32\nwidth 32\nmap\n'
            sed -n '5,36p' "$f" | cut -c1-32; } >"$out/$(basename "$f").corner"
        fi
        [ -f "$f.scen" ] && head -n 40 "$f.scen" >"$out/$(basename "$f").scen"
      done
      ;;
    npy_barn)
      # BARN worlds: grid and path files alone and as pairs.
      for n in 0 1 6 42 101 299; do
        local g="$shared/barn/grid_files/grid_$n.npy" p="$shared/barn/path_files/path_$n.npy"
        [ -f "$g" ] && [ -f "$p" ] || continue
        cp "$g" "$out/grid_$n.npy"
        cp "$p" "$out/path_$n.npy"
        cat "$g" "$p" >"$out/world_$n.npy"
      done
      ;;
    scene) cp data/scenes/*.yaml "$out"/ ;;
    safetensors) cp data/policies/*.safetensors "$out"/ ;;
    train_config) cp data/configs/*.yaml "$out"/ ;;
    corruption)
      # The specs of the shipped training configs.
      n=0
      for f in $(grep -ho '"[a-z]*:[^"]*"' data/configs/*.yaml | tr -d '"'); do
        n=$((n + 1))
        printf '%s' "$f" >"$out/config_$n"
      done
      ;;
  esac
}

# run_harness H WORK LIMIT...: one libFuzzer run; sets execs and rate from its final stats.
run_harness() {
  local h=$1 work=$2
  shift 2
  set +e
  "$build/tests/fuzz/fuzz_$h" "$@" -max_len="$(max_len "$h")" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$work/" "$work/corpus" "$work/seeds" >"$work/last_run.log" 2>&1
  rc=$?
  set -e
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/last_run.log" | tail -n 1)
  # Without final stats (a run ended by a hang): the last progress line, "#N<tab>...".
  [ -n "$execs" ] || execs=$(sed -n 's/^#\([0-9]*\)\t.*/\1/p' "$work/last_run.log" | tail -n 1)
}

status=0
printf '%-13s %12s %10s %8s  %s\n' harness executions "exec/s" corpus findings
for h in $only; do
  work=$build/fuzz/$h
  mkdir -p "$work/corpus"
  rm -rf "$work/seeds"
  mkdir -p "$work/seeds"
  seeds "$h" "$work/seeds"
  total=0
  start=$SECONDS
  while true; do
    if [ -n "${HYBRIDNAV_FUZZ_RUNS:-}" ]; then
      run_harness "$h" "$work" -runs=$((HYBRIDNAV_FUZZ_RUNS - total))
    else
      run_harness "$h" "$work" -max_total_time=$((seconds - (SECONDS - start)))
    fi
    total=$((total + ${execs:-0}))
    [ "${HYBRIDNAV_FUZZ_KEEP_GOING:-0}" = 1 ] || break
    # Go on only past a hang or a memory blow-up, while work is left.
    grep -qE 'ERROR: libFuzzer: (timeout|out-of-memory)' "$work/last_run.log" || break
    cp "$work/last_run.log" "$work/hang_$(date +%s).log"
    if [ -n "${HYBRIDNAV_FUZZ_RUNS:-}" ]; then
      [ "$total" -lt "$HYBRIDNAV_FUZZ_RUNS" ] || break
    else
      [ $((SECONDS - start)) -lt "$seconds" ] || break
    fi
  done
  rate=$((total / (SECONDS - start > 0 ? SECONDS - start : 1)))
  size=$(find "$work/corpus" -type f | wc -l)
  findings=$(find "$work" -maxdepth 1 -type f \( -name 'crash-*' -o -name 'leak-*' -o \
    -name 'timeout-*' -o -name 'oom-*' -o -name 'slow-unit-*' \) -newer "$work/seeds" | wc -l)
  printf '%-13s %12s %10s %8s  %s\n' "$h" "$total" "$rate" "$size" "$findings"
  if [ "$findings" -ne 0 ] || { [ "$rc" -ne 0 ] && [ "${HYBRIDNAV_FUZZ_KEEP_GOING:-0}" != 1 ]; }; then
    status=1
    echo "fuzz: $h exited with $rc; see $work/last_run.log" >&2
    grep -m 5 -E 'ERROR|SUMMARY|runtime error|uncaught|Test unit written' "$work/last_run.log" >&2 ||
      true
  fi
done
exit $status
