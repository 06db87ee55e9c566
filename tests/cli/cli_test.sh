#!/usr/bin/env bash
# End-to-end checks of the hybridnav command line: real runs on the shipped scenes and on
# the shared benchmark data, and bad input giving one line on stderr and exit code 2.
# Usage: cli_test.sh HYBRIDNAV_BINARY SOURCE_DIR SHARED_DATA_DIR
set -uo pipefail
hn=$1
src=$2
data=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0
fail=0

ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }

# expect_bad_input NAME ARGS...: exit code 2, exactly one line on stderr, nothing on stdout,
# within a minute (bad input is found before the work starts)
expect_bad_input() {
  local name=$1
  shift
  timeout 60 "$hn" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  local lines
  lines=$(wc -l <"$tmp/err")
  if [ "$rc" -ne 2 ]; then bad "$name: exit code $rc, want 2"; return; fi
  if [ "$lines" -ne 1 ]; then bad "$name: $lines stderr lines, want 1: $(cat "$tmp/err")"; return; fi
  if [ -s "$tmp/out" ]; then bad "$name: wrote to stdout"; return; fi
  ok
}

expect_contains() {  # NAME FILE TEXT
  if grep -q -- "$3" "$2"; then ok; else bad "$1: '$3' not in output: $(head -c 400 "$2")"; fi
}

# --- help and dispatch
"$hn" --help >"$tmp/help" 2>&1 && ok || bad "--help exit code"
expect_contains help "$tmp/help" "sim-bench"
expect_bad_input unknown-command frobnicate
expect_bad_input unknown-option scene --scnee x
expect_bad_input switch-with-value scene --json=1 --scene "$src/data/scenes/office_01.yaml"
expect_bad_input option-without-value navigate --seed
expect_bad_input positional-argument scene stray
expect_bad_input exclusive-options train --env pendulum --out "$tmp/p.safetensors" --resume a --init b
"$hn" scene --scene="$src/data/scenes/office_01.yaml" --json >"$tmp/out" 2>&1 \
  && ok || bad "--name=value: $(cat "$tmp/out")"
# --version: the project's version (CMakeLists.txt) and, from a git checkout, the revision;
# every --json output carries both.
version=$(sed -n 's/^project(hybridnav VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")
"$hn" --version >"$tmp/version" 2>&1 && ok || bad "--version exit code"
expect_contains version "$tmp/version" "^hybridnav $version"
# From a git checkout the revision is there (the one of the build, 12 hex digits).
if git -C "$src" rev-parse HEAD >/dev/null 2>&1; then
  expect_contains version-revision "$tmp/version" "(git [0-9a-f]\{12\}"
fi
expect_contains json-version "$tmp/out" "\"hybridnav\":{\"version\":\"$version\",\"revision\":"
expect_bad_input repeated-option navigate --scene "$src/data/scenes/office_01.yaml" --runs 1 --runs 2
expect_contains repeated-option-message "$tmp/err" "option --runs is given 2 times; give it once"
expect_bad_input predictor-without-fill eval --policy "$src/data/policies/td3_clean.safetensors" \
  --config "$src/data/configs/td3_clean.yaml" --predictor "$src/data/policies/ppo_jackal_predictor.safetensors"
expect_contains predictor-without-fill-message "$tmp/err" "needs --fill predictor"
expect_bad_input repeated-flag scene --scene "$src/data/scenes/office_01.yaml" --json --json

# --- scene summaries of the shipped scenes
for f in "$src"/data/scenes/*.yaml; do
  if "$hn" scene --scene "$f" --json >"$tmp/scene.json" 2>"$tmp/err"; then
    expect_contains "scene $f" "$tmp/scene.json" '"connected":true'
  else
    bad "scene $f: $(cat "$tmp/err")"
  fi
done

# --- bare maps: the known map_server counts
if [ -d "$data/rosmaps" ]; then
  "$hn" scene --scene "$data/rosmaps/depot.yaml" --json >"$tmp/depot.json" 2>&1 || bad "depot"
  expect_contains depot "$tmp/depot.json" '"free":179481'
  expect_contains depot "$tmp/depot.json" '"occupied":5947'
  expect_contains depot "$tmp/depot.json" '"unknown":0'
  "$hn" scene --scene "$data/rosmaps/tb3_sandbox.yaml" --json >"$tmp/tb3.json" 2>&1 || bad "tb3"
  expect_contains tb3 "$tmp/tb3.json" '"free":7903'
  expect_contains tb3 "$tmp/tb3.json" '"occupied":870'
  expect_contains tb3 "$tmp/tb3.json" '"unknown":138683'
else
  echo "skip: no shared rosmaps at $data/rosmaps"
fi
if [ -f "$data/barn/grid_files/grid_0.npy" ]; then
  "$hn" scene --scene "$data/barn/grid_files/grid_0.npy" --json >"$tmp/barn.json" 2>&1 || bad barn
  expect_contains barn "$tmp/barn.json" '"width":30'
fi

# --- render writes a real PNG (and SVG) and nothing else
scene="$src/data/scenes/office_01.yaml"
if "$hn" render --scene "$scene" --png "$tmp/o.png" --svg "$tmp/o.svg" \
    --corruption 'sectors:k=2,width=30deg' >/dev/null 2>"$tmp/err"; then
  [ "$(head -c 8 "$tmp/o.png" | od -An -tx1 | tr -d ' ')" = "89504e470d0a1a0a" ] && ok || bad "png magic"
  expect_contains svg "$tmp/o.svg" "<svg"
  ls -A "$tmp" | grep -q '\.tmp[0-9]*$' && bad "render left a temp file" || ok
else
  bad "render: $(cat "$tmp/err")"
fi

# --- sim-bench --json
"$hn" sim-bench --scene "$scene" --steps 200 --scans 200 --json >"$tmp/bench.json" 2>&1 || bad sim-bench
expect_contains sim-bench "$tmp/bench.json" '"lidar_scans_per_s"'

# --- env-bench --json
"$hn" env-bench --config "$src/data/configs/td3_clean.yaml" --steps 300 --json \
  >"$tmp/env_bench.json" 2>&1 || bad env-bench
expect_contains env-bench "$tmp/env_bench.json" '"steps_per_s"'
expect_bad_input env-bench-steps env-bench --config "$src/data/configs/td3_clean.yaml" --steps 0
# --- navigate's default planner is the guided OMPL configuration, Theta* one flag away
"$hn" navigate --help >"$tmp/nav_help" 2>&1 || bad "navigate --help exit code"
expect_contains navigate-help "$tmp/nav_help" "(default RRTConnect+guided)"
expect_contains navigate-help-planners "$tmp/nav_help" "thetastar"
"$hn" plan-bench --help >"$tmp/pb_help" 2>&1 || bad "plan-bench --help exit code"
expect_contains plan-bench-guided "$tmp/pb_help" "BITstar+guided"

# --- navigate with a classical controller, then score its trajectory independently
if "$hn" navigate --scene "$scene" --controller pure-pursuit --json --trajectory "$tmp/run.csv" \
    --png "$tmp/run.png" >"$tmp/nav.json" 2>"$tmp/err"; then
  expect_contains navigate "$tmp/nav.json" '"goal_reached":true'
  expect_contains navigate "$tmp/nav.json" '"success_rate":1'
  expect_contains navigate "$tmp/nav.json" '"tracking":true'
  "$hn" score --scene "$scene" --trajectory "$tmp/run.csv" --json >"$tmp/score.json" 2>&1 || bad score
  expect_contains score "$tmp/score.json" '"goal_reached":true'
  expect_contains score "$tmp/score.json" '"collisions":0'
else
  bad "navigate: $(cat "$tmp/err")"
fi
"$hn" navigate --scene "$scene" --controller dwa --no-tracking --json >"$tmp/nav_plain.json" \
    2>"$tmp/err" || bad "navigate --no-tracking: $(cat "$tmp/err")"
expect_contains navigate-no-tracking "$tmp/nav_plain.json" '"tracking":false'
expect_bad_input missing-policy navigate --scene "$scene" --policy "$tmp/none.safetensors"
sed 's/beams: 360/beams: 180/' "$src/data/scenes/office_01.yaml" >"$tmp/office_180.yaml"
expect_bad_input lidar-mismatch navigate --scene "$tmp/office_180.yaml" \
  --policy "$src/data/policies/td3_clean.safetensors"
expect_bad_input unknown-controller navigate --scene "$scene" --controller teleport
# A picture's file name says its format.
expect_bad_input png-extension render --scene "$scene" --png "$tmp/render.jpg"
expect_contains png-extension-message "$tmp/err" "must end in .png"
expect_bad_input svg-extension render --scene "$scene" --svg "$tmp/render.png"
expect_bad_input unknown-planner navigate --scene "$scene" --planner warp
# --- soak: a short one, simulator steps and navigation legs on the method's navigator
# (the memory bound is the soak's own measurement; a sanitizer's quarantine grows past 16 MiB)
"$hn" soak --sim-steps 2000 --legs 10 --bound-mib 4096 --json >"$tmp/soak.json" 2>"$tmp/err" ||
  bad "soak: $(cat "$tmp/err")"
expect_contains soak-legs "$tmp/soak.json" '"legs":10,"reached":[1-9]'
expect_contains soak-bound "$tmp/soak.json" '"within_bound":true'
# --- explore an unknown office floor for a minute of simulated time
if "$hn" explore --scene "$src/data/scenes/explore_01.yaml" --controller pure-pursuit \
    --time-limit 60 --out "$tmp/explored.bt" --map-out "$tmp/explored" --png "$tmp/explored.png" \
    --json >"$tmp/explore.json" 2>"$tmp/err"; then
  expect_contains explore "$tmp/explore.json" '"explored_fraction":0\.[1-9]'
  expect_contains explore "$tmp/explore.json" '"outcome":"stopped"'
  expect_contains explore-bt "$tmp/explored.bt" '# Octomap OcTree binary file'
  [ -s "$tmp/explored.png" ] && ok || bad "explore: no picture"
  # Both saved maps read back as maps with the belief's cell counts (.bt: over its box).
  expect_contains explore-yaml "$tmp/explored.yaml" 'free_thresh: 0.196'
  free=$(grep -o '"free_cells":[0-9]*' "$tmp/explore.json" | cut -d: -f2)
  occupied=$(grep -o '"occupied_cells":[0-9]*' "$tmp/explore.json" | cut -d: -f2)
  for m in explored.yaml explored.bt; do
    "$hn" scene --scene "$tmp/$m" --json >"$tmp/map.json" 2>"$tmp/err" || bad "scene $m: $(cat "$tmp/err")"
    expect_contains "map-back-$m" "$tmp/map.json" "\"free\":$free,\"occupied\":$occupied,"
  done
  # The explored map as the starting belief of a run on the same floor.
  "$hn" navigate --scene "$src/data/scenes/explore_01.yaml" \
    --map "$tmp/explored.yaml" --json >"$tmp/prior.json" 2>"$tmp/err" \
    || bad "navigate --map FILE: $(cat "$tmp/err")"
  expect_contains navigate-prior "$tmp/prior.json" '"success_rate":1'
else
  bad "explore: $(cat "$tmp/err")"
fi
# --- exit codes: 1 when the task ran but failed, 0 when it succeeded
printf 'type octile\nheight 5\nwidth 7\nmap\n...@...\n...@...\n...@...\n...@...\n...@...\n' \
  >"$tmp/walled.map"
expect_exit() {  # NAME CODE ARGS...
  local name=$1 want=$2
  shift 2
  "$hn" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  [ "$rc" -eq "$want" ] && ok || bad "$name: exit code $rc, want $want: $(head -c 300 "$tmp/err")"
}
expect_exit plan-no-path 1 plan --map "$tmp/walled.map" --start 1.5,1.5 --goal 5.5,1.5 --json
expect_contains plan-no-path-json "$tmp/out" '"solved":false'
expect_exit plan-found 0 plan --map "$tmp/walled.map" --start 1.5,1.5 --goal 2.5,3.5
sed 's/^time_limit: 120/time_limit: 2/' "$scene" >"$tmp/office_2s.yaml"
expect_exit navigate-single-fails 1 navigate --scene "$tmp/office_2s.yaml" --json
expect_contains navigate-single-fails-json "$tmp/out" '"success":false'
expect_exit navigate-many-fail 0 navigate --scene "$tmp/office_2s.yaml" --runs 2
expect_exit navigate-require-success 1 navigate --scene "$tmp/office_2s.yaml" --runs 2 \
  --require-success
# --- reads are bounded before they happen: devices, FIFOs and directories are refused by kind
expect_bad_input policy-dev-zero eval --policy /dev/zero --config "$src/data/configs/td3_clean.yaml"
expect_contains policy-dev-zero-message "$tmp/err" "is a character device"
expect_bad_input policy-dev-urandom navigate --scene "$tmp/office_2s.yaml" --policy /dev/urandom
expect_bad_input train-config-dev-zero train --config /dev/zero --out "$tmp/never.safetensors"
mkdir -p "$tmp/folder.yaml"
expect_bad_input scene-directory scene --scene "$tmp/folder.yaml"
expect_contains scene-directory-message "$tmp/err" "is a directory"
# --- a YAML alias bomb (ten levels of ten aliases) is refused before any tree is walked
{
  echo 'a: &a [x, x, x, x, x, x, x, x, x, x]'
  prev=a
  for c in b c d e f g h i j; do
    echo "$c: &$c [*$prev, *$prev, *$prev, *$prev, *$prev, *$prev, *$prev, *$prev, *$prev, *$prev]"
    prev=$c
  done
} >"$tmp/bomb.yaml"
expect_bad_input yaml-alias-scene scene --scene "$tmp/bomb.yaml"
expect_contains yaml-alias-scene-message "$tmp/err" "YAML aliases"
expect_bad_input yaml-alias-train train --config "$tmp/bomb.yaml" --out "$tmp/never.safetensors"
expect_bad_input yaml-alias-map navigate --scene "$tmp/office_2s.yaml" --map "$tmp/bomb.yaml"
# --- one number grammar: no hexadecimal, no surrounding spaces, in options and in files
expect_bad_input float-hex navigate --scene "$tmp/office_2s.yaml" --margin 0x10
expect_contains float-hex-message "$tmp/err" "is not a finite decimal number"
expect_bad_input float-space navigate --scene "$tmp/office_2s.yaml" --margin " 0.1"
sed 's/^goal_tolerance: 0.3/goal_tolerance: 0x1/' "$scene" >"$tmp/hex_scene.yaml"
expect_bad_input scene-hex-number scene --scene "$tmp/hex_scene.yaml"
# --- echoed values are capped at 120 bytes and bytes that are not UTF-8 are written out
expect_bad_input long-value navigate --scene "$tmp/office_2s.yaml" --planner "$(head -c 100000 /dev/zero | tr '\0' a)"
[ "$(wc -c <"$tmp/err")" -lt 2000 ] && ok || bad "long-value: $(wc -c <"$tmp/err") bytes on stderr"
expect_bad_input raw-bytes navigate --scene "$tmp/office_2s.yaml" --planner "$(printf 'x\xff\xfey')"
expect_contains raw-bytes-escaped "$tmp/err" 'x\\xff\\xfey'
# --- controller names say what runs: td3 and ppo refuse a file of the other algorithm; every
# run's JSON names the policy file, its algorithm and its SHA-256
expect_bad_input td3-given-a-ppo-policy navigate --scene "$tmp/office_2s.yaml" --controller td3 \
  --policy "$src/data/policies/ppo_jackal_conv.safetensors" --robot jackal
expect_contains td3-given-a-ppo-policy-message "$tmp/err" "was trained with ppo"
expect_bad_input ppo-given-a-td3-policy navigate --scene "$tmp/office_2s.yaml" --controller ppo \
  --policy "$src/data/policies/td3_clean.safetensors"
expect_exit navigate-provenance 1 navigate --scene "$tmp/office_2s.yaml" --json
sha=$(sha256sum "$src/data/policies/td3_clean.safetensors" | cut -d' ' -f1)
expect_contains navigate-provenance-sha "$tmp/out" "\"sha256\":\"$sha\""
expect_contains navigate-provenance-algorithm "$tmp/out" '"algorithm":"td3"'
expect_contains navigate-provenance-controller "$tmp/out" '"controller":"policy"'
# --- plot: a training curve and a navigation summary, PNGs of the expected size
png_size() { od -An -tu1 -j16 -N8 "$1" | awk '{print $3*256+$4 "x" $7*256+$8}'; }
if "$hn" plot --log "$src/data/policies/td3_clean.csv" --png "$tmp/curve.png" >/dev/null 2>"$tmp/err"; then
  [ "$(png_size "$tmp/curve.png")" = "1440x360" ] && ok || bad "plot --log: size $(png_size "$tmp/curve.png")"
else
  bad "plot --log: $(cat "$tmp/err")"
fi
printf '{"controller":"td3","summary":{"success_rate":0.75,"collision_rate":0.25,"timeout_rate":0}}' \
  >"$tmp/nav_a.json"
if "$hn" plot --navigation "$tmp/nav_a.json,$tmp/nav_a.json" --labels a,b --png "$tmp/bars.png" \
    >/dev/null 2>"$tmp/err"; then
  [ "$(png_size "$tmp/bars.png")" = "480x360" ] && ok || bad "plot --navigation: size $(png_size "$tmp/bars.png")"
else
  bad "plot --navigation: $(cat "$tmp/err")"
fi
expect_bad_input plot-both plot --log a.csv --navigation b.json --png "$tmp/x.png"
expect_bad_input plot-no-summary plot --navigation "$tmp/walled.map" --png "$tmp/x.png"
expect_bad_input plot-labels plot --navigation "$tmp/nav_a.json" --labels a,b --png "$tmp/x.png"
expect_bad_input plot-not-csv plot --log "$tmp/nav_a.json" --png "$tmp/x.png"
expect_bad_input explore-out-folder explore --scene "$scene" --out "$tmp/no/such/map.bt"
expect_bad_input explore-map-out-folder explore --scene "$scene" --map-out "$tmp/no/such/map"
expect_bad_input navigate-map-file navigate --scene "$scene" --map "$tmp/no-such-map.yaml"
expect_bad_input navigate-png-folder navigate --scene "$scene" --png "$tmp/no/such/run.png"
expect_bad_input explore-e2e explore --scene "$scene" --controller e2e-td3
expect_bad_input explore-time-limit explore --scene "$scene" --time-limit -5
printf 't,x,y\n0,1,zz\n' >"$tmp/bad.csv"
expect_bad_input bad-trajectory score --scene "$scene" --trajectory "$tmp/bad.csv"

# --- the shipped local policy on a few held-out episodes, damaged, with the scan memory
if "$hn" eval --policy "$src/data/policies/td3_local.safetensors" \
    --config "$src/data/configs/td3_local.yaml" --episodes 4 \
    --corruption 'sectors:fraction=25%,k=2' --fill memory --json >"$tmp/evalnav.json" 2>"$tmp/err"; then
  expect_contains eval-nav "$tmp/evalnav.json" '"episodes":4'
  expect_contains eval-nav "$tmp/evalnav.json" '"fill":"memory"'
else
  bad "eval-nav: $(cat "$tmp/err")"
fi
expect_bad_input eval-bad-fill eval --policy "$src/data/policies/td3_local.safetensors" \
  --config "$src/data/configs/td3_local.yaml" --fill magic

# --- a damaged-sector predictor trained on a few hundred scans, then used by eval
if "$hn" train-predictor --policy "$src/data/policies/td3_local.safetensors" \
    --config "$src/data/configs/td3_local.yaml" --steps 300 --epochs 2 \
    --out "$tmp/predictor.safetensors" --json >"$tmp/pred.json" 2>"$tmp/err"; then
  expect_contains train-predictor "$tmp/pred.json" '"train_samples":300'
  if "$hn" eval --policy "$src/data/policies/td3_local.safetensors" \
      --config "$src/data/configs/td3_local.yaml" --episodes 2 \
      --corruption 'sectors:fraction=25%,k=2' --fill predictor \
      --predictor "$tmp/predictor.safetensors" --json >"$tmp/evalpred.json" 2>"$tmp/err"; then
    expect_contains eval-predictor "$tmp/evalpred.json" '"fill":"predictor"'
  else
    bad "eval-predictor: $(cat "$tmp/err")"
  fi
else
  bad "train-predictor: $(cat "$tmp/err")"
fi
expect_bad_input eval-predictor-missing eval --policy "$src/data/policies/td3_local.safetensors" \
  --config "$src/data/configs/td3_local.yaml" --fill predictor
expect_bad_input train-predictor-out-folder train-predictor \
  --policy "$src/data/policies/td3_local.safetensors" \
  --config "$src/data/configs/td3_local.yaml" --out "$tmp/no/such/p.safetensors"

# --- train, resume, eval and td3-bench on Pendulum with tiny networks
cat >"$tmp/tiny.yaml" <<'YAML'
td3: {actor_hidden: [16], critic_hidden: [16], batch_size: 16, buffer_size: 1000, warmup_steps: 100}
trainer: {steps: 300, eval_every: 0, eval_episodes: 2, log_every: 100, log: tiny.csv}
env: {type: pendulum}
YAML
# The progress line names the warm-up instead of guessing an ETA from its faster steps.
sed 's/warmup_steps: 100/warmup_steps: 250/' "$tmp/tiny.yaml" >"$tmp/tiny_warm.yaml"
HYBRIDNAV_PROGRESS=1 "$hn" train --config "$tmp/tiny_warm.yaml" --out "$tmp/tiny_warm.safetensors" \
  >/dev/null 2>"$tmp/warm.err" || bad "train warm-up: $(cat "$tmp/warm.err")"
expect_contains train-warmup-eta "$tmp/warm.err" 'ETA after the warm-up (250 steps)'
"$hn" train --config "$tmp/tiny_warm.yaml" --out "$tmp/tiny_warm.safetensors" >/dev/null \
  2>"$tmp/quiet.err" || bad "train quiet: $(cat "$tmp/quiet.err")"
[ -s "$tmp/quiet.err" ] && bad "train: progress on a stderr that is not a terminal" || ok
if HYBRIDNAV_PROGRESS=1 "$hn" train --config "$tmp/tiny.yaml" --out "$tmp/tiny.safetensors" \
    --checkpoint "$tmp/tiny.ckpt" --json >"$tmp/train.json" 2>"$tmp/train.err"; then
  expect_contains train "$tmp/train.json" '"steps":300'
  expect_contains train "$tmp/train.json" '"eval_episodes":2'
  expect_contains train-progress "$tmp/train.err" 'train: 300/300 steps'
  expect_contains train-policy "$tmp/tiny.safetensors" '"kind":"policy"'
  expect_contains train-policy "$tmp/tiny.safetensors" '"actor.0.weight":{"dtype":"F32","shape":\[16,3\]'
  expect_contains train-log "$tmp/tiny.csv" '^step,episode_return,success_rate,collision_rate,timeout_rate'
  [ "$(wc -l <"$tmp/tiny.csv")" -eq 4 ] && ok || bad "train log: want a header and 3 rows"
  # Resuming the 300-step checkpoint to 400 steps ends where a straight 400-step run ends.
  "$hn" train --config "$tmp/tiny.yaml" --out "$tmp/straight.safetensors" --steps 400 --json \
    >"$tmp/straight.json" 2>/dev/null || bad "straight 400-step run"
  "$hn" train --config "$tmp/tiny.yaml" --out "$tmp/resumed.safetensors" --resume "$tmp/tiny.ckpt" \
    --steps 400 --json >"$tmp/resumed.json" 2>/dev/null || bad "resumed run"
  a=$(grep -o '"mean_return":[^,]*' "$tmp/straight.json")
  b=$(grep -o '"mean_return":[^,]*' "$tmp/resumed.json")
  [ -n "$a" ] && [ "$a" = "$b" ] && ok || bad "resume: '$a' vs '$b'"
  if HYBRIDNAV_PROGRESS=1 "$hn" eval --policy "$tmp/tiny.safetensors" --config "$tmp/tiny.yaml" \
      --episodes 3 --json >"$tmp/eval.json" 2>"$tmp/err"; then
    expect_contains eval "$tmp/eval.json" '"episodes":3'
    expect_contains eval-progress "$tmp/err" 'eval: 3/3 episodes'
    expect_contains eval "$tmp/eval.json" '"timeout_rate":1'
    expect_contains eval "$tmp/eval.json" '"mean_length":200'
  else
    bad "eval: $(cat "$tmp/err")"
  fi
else
  bad "train: $(cat "$tmp/train.err")"
fi
# The --env pendulum shortcut is the shipped pendulum config (same seed, same evaluation).
"$hn" train --env pendulum --steps 300 --seed 4 --json >"$tmp/env.json" 2>/dev/null || bad "train --env"
"$hn" train --config "$src/data/configs/pendulum_td3.yaml" --out "$tmp/pz.safetensors" --steps 300 \
  --seed 4 --json >"$tmp/cfg.json" 2>/dev/null || bad "train pendulum_td3.yaml"
a=$(grep -o '"mean_return":[^,]*' "$tmp/env.json")
b=$(grep -o '"mean_return":[^,]*' "$tmp/cfg.json")
[ -n "$a" ] && [ "$a" = "$b" ] && ok || bad "--env pendulum vs pendulum_td3.yaml: '$a' vs '$b'"
"$hn" td3-bench --hidden 32,32 --batch 16 --obs 24 --seconds 0.2 --json >"$tmp/td3.json" 2>&1 || bad td3-bench
expect_contains td3-bench "$tmp/td3.json" '"updates_per_s"'
expect_contains td3-bench "$tmp/td3.json" '"hidden":\[32,32\]'

# --- train / eval bad input
expect_bad_input train-missing-config train --config "$tmp/nope.yaml" --out "$tmp/x"
printf 'td3: {gama: 0.9}\nenv: {type: pendulum}\n' >"$tmp/typo.yaml"
expect_bad_input train-unknown-key train --config "$tmp/typo.yaml" --out "$tmp/x"
expect_contains train-unknown-key "$tmp/err" "typo.yaml: unknown key 'td3.gama'"
printf 'env: {type: cartpole}\n' >"$tmp/cartpole.yaml"
expect_bad_input train-unknown-env-type train --config "$tmp/cartpole.yaml" --out "$tmp/x"
expect_bad_input train-no-out train --config "$tmp/tiny.yaml"
expect_bad_input train-config-and-env train --env pendulum --config "$tmp/tiny.yaml"
expect_bad_input train-unknown-builtin train --env cartpole
expect_bad_input train-resume-and-init train --config "$tmp/tiny.yaml" --out "$tmp/x" \
  --resume "$tmp/tiny.ckpt" --init "$tmp/tiny.safetensors"
sed 's/batch_size: 16/batch_size: 16, gamma: 0.5/' "$tmp/tiny.yaml" >"$tmp/other.yaml"
expect_bad_input train-resume-other-config train --config "$tmp/other.yaml" --out "$tmp/x" \
  --resume "$tmp/tiny.ckpt"
expect_contains train-resume-other-config "$tmp/err" "td3.gamma is 0.99 in the checkpoint, 0.5"
head -c 200 "$tmp/tiny.safetensors" >"$tmp/corrupt.safetensors"
expect_bad_input eval-corrupt-policy eval --policy "$tmp/corrupt.safetensors" --config "$tmp/tiny.yaml"
expect_bad_input train-init-corrupt train --config "$tmp/tiny.yaml" --out "$tmp/x" \
  --init "$tmp/corrupt.safetensors"
expect_bad_input eval-missing-policy eval --policy "$tmp/nope.safetensors" --config "$tmp/tiny.yaml"
expect_bad_input eval-bad-episodes eval --policy "$tmp/tiny.safetensors" --config "$tmp/tiny.yaml" \
  --episodes 0
expect_bad_input td3-bench-bad-hidden td3-bench --hidden 400,x
[ -e "$tmp/x" ] && bad "a failed train wrote a policy" || ok

# --- bad input: one line, exit code 2
expect_bad_input missing-file scene --scene "$tmp/nope.yaml"
printf 'name: x\ngenerator: {type: office, seed: 1\n' >"$tmp/broken.yaml"
expect_bad_input malformed-yaml scene --scene "$tmp/broken.yaml"
printf 'P5\n10 10\n255\nabc' >"$tmp/short.pgm"
printf 'image: short.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n' >"$tmp/short.yaml"
expect_bad_input truncated-pgm scene --scene "$tmp/short.yaml"
printf 'not numpy' >"$tmp/bad.npy"
expect_bad_input bad-npy scene --scene "$tmp/bad.npy"
expect_bad_input unknown-corruption render --scene "$scene" --png "$tmp/x.png" --corruption 'smudge:k=1'
[ -e "$tmp/x.png" ] && bad "unknown-corruption wrote a PNG" || ok
sed 's/^start: .*/start: [nan, 1.0, 0.0]/' "$scene" >"$tmp/nan.yaml"
grep -q '^start:' "$tmp/nan.yaml" || printf 'start: [.nan, 1.0, 0.0]\n' >>"$tmp/nan.yaml"
expect_bad_input nan-pose scene --scene "$tmp/nan.yaml"
expect_bad_input bad-number sim-bench --beams many

# --- plan: one query on a shipped scene (printed and drawn) and on a bare MovingAI map
if "$hn" plan --scene "$scene" --png "$tmp/plan.png" >"$tmp/plan.txt" 2>"$tmp/err"; then
  expect_contains plan "$tmp/plan.txt" "status     exact"
  expect_contains plan "$tmp/plan.txt" "valid      yes"
  [ "$(head -c 8 "$tmp/plan.png" | od -An -tx1 | tr -d ' ')" = "89504e470d0a1a0a" ] && ok || bad "plan png magic"
else
  bad "plan: $(cat "$tmp/err")"
fi
arena="$data/movingai/arena/arena.map"
if [ -f "$arena" ]; then
  # Scenario (44, 30) -> (43, 28) of arena.map.scen (optimal 2.41421356): cells (44, 18) and
  # (43, 20) of the 49-row grid, centres in metres at 1 m per cell.
  "$hn" plan --map "$arena" --start 44.5,18.5 --goal 43.5,20.5,0.5 --planner astar --json \
    >"$tmp/plan.json" 2>"$tmp/err" || bad "plan --map: $(cat "$tmp/err")"
  expect_contains plan-map "$tmp/plan.json" '"status":"exact"'
  expect_contains plan-map "$tmp/plan.json" '"valid":true'
  expect_contains plan-map "$tmp/plan.json" '"length":2.414213562'
  # plan-bench: every A* ratio is 1 on a sample; OMPL-format database and log
  "$hn" plan-bench --movingai "$arena" --limit 20 --planners astar,thetastar --json \
    --db "$tmp/arena.db" --log "$tmp/arena.log" >"$tmp/pb.json" 2>"$tmp/err" ||
    bad "plan-bench movingai: $(cat "$tmp/err")"
  expect_contains plan-bench "$tmp/pb.json" '"planner":"astar","runs":20,"successes":20'
  expect_contains plan-bench "$tmp/pb.json" '"median_ratio":1,'
  [ "$(head -c 15 "$tmp/arena.db")" = "SQLite format 3" ] && ok || bad "plan-bench db magic"
  expect_contains plan-bench-log "$tmp/arena.log" "^Experiment movingai_arena"
  expect_contains plan-bench-log "$tmp/arena.log" "^2 planners"
  ls -a "$tmp" | grep -q 'tmp[0-9]' && bad "plan-bench left a temp file" || ok
  "$hn" plan-bench --movingai "$arena" --buckets 12- --quiet >"$tmp/pb.txt" 2>"$tmp/err" ||
    bad "plan-bench buckets: $(cat "$tmp/err")"
  expect_contains plan-bench-table "$tmp/pb.txt" "10 scenarios x 2 planners"
  [ -s "$tmp/err" ] && bad "plan-bench --quiet wrote to stderr" || ok
else
  echo "skip: no MovingAI data at $data/movingai"
fi
if [ -f "$data/barn/grid_files/grid_0.npy" ]; then
  "$hn" plan-bench --barn "$data/barn" --worlds 0,6 --planners astar --json >"$tmp/barn_pb.json" \
    2>"$tmp/err" || bad "plan-bench barn: $(cat "$tmp/err")"
  expect_contains plan-bench-barn "$tmp/barn_pb.json" '"scenarios":2'
  expect_contains plan-bench-barn "$tmp/barn_pb.json" '"robot_radius":0.25'
  "$hn" plan --barn "$data/barn" --world 6 --json >"$tmp/barn_plan.json" 2>"$tmp/err" ||
    bad "plan barn: $(cat "$tmp/err")"
  expect_contains plan-barn "$tmp/barn_plan.json" '"reference_length"'
fi

# --- plan / plan-bench bad input: one line, exit code 2
expect_bad_input unknown-planner plan --scene "$scene" --planner rrt_magic
grep -q "astar" "$tmp/err" && grep -q "thetastar" "$tmp/err" && ok || bad "unknown planner: valid names not listed: $(cat "$tmp/err")"
expect_bad_input unknown-bench-planner plan-bench --movingai "$arena" --planners astar,rrt_magic
grep -q "thetastar" "$tmp/err" && ok || bad "unknown bench planner: valid names not listed"
expect_bad_input bad-start-junk plan --map "$arena" --start 1,abc --goal 2,2
grep -q -- "--start" "$tmp/err" && ok || bad "bad --start: option not named: $(cat "$tmp/err")"
expect_bad_input bad-start-nan plan --map "$arena" --start nan,1 --goal 2,2
expect_bad_input bad-goal-count plan --map "$arena" --start 1,1 --goal 2
expect_bad_input map-without-goal plan --map "$arena" --start 1,1
expect_bad_input no-bench-source plan-bench --planners astar
expect_bad_input bad-buckets plan-bench --movingai "$arena" --buckets 9-3
expect_bad_input bad-worlds plan-bench --barn "$data/barn" --worlds 1,x
expect_bad_input missing-map plan-bench --movingai "$tmp/none.map"

# --- messages stay one line whatever the input holds (control characters escaped)
printf 'P\n3 2\n255\n' >"$tmp/magic.pgm"
printf 'image: magic.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n' >"$tmp/magic.yaml"
expect_bad_input pgm-magic-newline scene --scene "$tmp/magic.yaml"
expect_contains pgm-magic-newline "$tmp/err" "'P\\\\n'"
npy_header="{'descr': '<i8', 'fortran_order': False, 'shape': (1,) ]"$'\n'
{ printf '\223NUMPY\001\000'; printf "\\x$(printf %02x ${#npy_header})\\x00"; printf '%s' "$npy_header"; } >"$tmp/header.npy"
expect_bad_input npy-header-newline scene --scene "$tmp/header.npy"
printf 'name: x\ngenerator: {type: "off\\nice", seed: 1}\n' >"$tmp/newline.yaml"
expect_bad_input scene-value-newline scene --scene "$tmp/newline.yaml"
expect_bad_input corruption-newline render --scene "$scene" --png "$tmp/x.png" --corruption $'bogus\nmodel'
expect_bad_input controller-newline navigate --scene "$scene" --controller $'pure\npursuit'
expect_bad_input planner-newline plan --scene "$scene" --planner $'a\nstar'
expect_bad_input planners-newline plan-bench --movingai "$tmp/none.map" --planners $'astar,theta\nstar'
expect_bad_input command-newline $'fro\nb'
expect_bad_input option-value-newline sim-bench --beams $'3\n60'
printf 'td3: {gamma: "0.9\\nx"}\nenv: {type: pendulum}\n' >"$tmp/gamma.yaml"
expect_bad_input config-value-newline train --config "$tmp/gamma.yaml" --out "$tmp/x"
# scene --json stays valid UTF-8 JSON when the scene name is not valid UTF-8
sed 's/^name: .*/name: caf\xe9\xff/' "$scene" >"$tmp/latin1.yaml"
if "$hn" scene --scene "$tmp/latin1.yaml" --json >"$tmp/latin1.json" 2>"$tmp/err"; then
  if command -v python3 >/dev/null; then
    python3 -c 'import json, sys; json.load(open(sys.argv[1], encoding="utf-8"))' "$tmp/latin1.json"
  else
    iconv -f UTF-8 -t UTF-8 "$tmp/latin1.json" >/dev/null
  fi && ok || bad "scene --json with a latin-1 name: not valid UTF-8 JSON: $(head -c 200 "$tmp/latin1.json")"
  expect_contains latin1-name "$tmp/latin1.json" $'"name":"caf\xef\xbf\xbd\xef\xbf\xbd"'
else
  bad "scene latin-1 name: $(cat "$tmp/err")"
fi

# --- bounds before work: sizes, counts and iterations beyond their limits are exit code 2
sed 's/beams: 360/beams: 1000000000/' "$scene" >"$tmp/beams.yaml"
expect_bad_input scene-lidar-beams scene --scene "$tmp/beams.yaml"
grep -q "lidar.beams" "$tmp/err" && grep -q "100000" "$tmp/err" && ok || bad "beams: field or limit not named: $(cat "$tmp/err")"
printf 'generator: {type: random, seed: 1, boxes: 1000000000}\n' >"$tmp/boxes.yaml"
expect_bad_input generator-boxes scene --scene "$tmp/boxes.yaml"
printf 'generator: {type: random, seed: 1, max_attempts: 1000000000}\n' >"$tmp/attempts.yaml"
expect_bad_input generator-attempts scene --scene "$tmp/attempts.yaml"
printf 'generator: {type: cave, seed: 1, smoothing_iterations: 1000000000}\n' >"$tmp/smooth.yaml"
expect_bad_input cave-smoothing scene --scene "$tmp/smooth.yaml"
printf 'generator: {type: random, seed: 1}\nrobot: {footprint: rectangle, length: 0.5, width: 4294967296}\n' >"$tmp/wide.yaml"
expect_bad_input robot-width plan --scene "$tmp/wide.yaml"
for hidden in '[1048576, 300]' '[100000, 100000]' '[16384, 16384]'; do
  printf 'td3: {actor_hidden: %s}\nenv: {type: pendulum}\n' "$hidden" >"$tmp/wide_net.yaml"
  expect_bad_input "actor-hidden $hidden" train --config "$tmp/wide_net.yaml" --out "$tmp/x"
done
printf 'td3: {buffer_size: 1000000000}\nenv: {type: pendulum}\n' >"$tmp/buffer.yaml"
expect_bad_input buffer-size train --config "$tmp/buffer.yaml" --out "$tmp/x"
cat >"$tmp/pool.yaml" <<YAML
env:
  type: navigation
  scene_pool: 1000000000
  stages: [{goal_min_distance: 1, goal_max_distance: 3, scenes: [{file: $src/data/scenes/random_01.yaml}]}]
YAML
expect_bad_input scene-pool train --config "$tmp/pool.yaml" --out "$tmp/x"
sed 's/scene_pool: 1000000000/observation: {frames: 1000000}/' "$tmp/pool.yaml" >"$tmp/frames.yaml"
expect_bad_input observation-frames train --config "$tmp/frames.yaml" --out "$tmp/x"
expect_bad_input td3-bench-wide td3-bench --hidden 100000,100000
expect_bad_input td3-bench-parameters td3-bench --hidden 16384,16384
expect_bad_input plan-radius-huge plan --scene "$scene" --radius 1e300
expect_bad_input plan-radius-1e6 plan --scene "$scene" --radius 1e6
expect_bad_input plan-radius-20 plan --scene "$scene" --radius 20
expect_bad_input navigate-margin navigate --scene "$scene" --margin 50
if [ -f "$data/barn/grid_files/grid_0.npy" ]; then
  expect_bad_input plan-bench-barn-radius plan-bench --barn "$data/barn" --worlds 0 --radius 100
fi
expect_bad_input sim-bench-beams-wrap sim-bench --beams 4294967656
expect_bad_input sim-bench-beams-int sim-bench --beams 2147483648
grep -q "100000" "$tmp/err" && ok || bad "--beams range not named: $(cat "$tmp/err")"
expect_bad_input eval-episodes-wrap eval --policy "$src/data/policies/td3_local.safetensors" \
  --config "$src/data/configs/td3_local.yaml" --episodes 4294967297
expect_bad_input plan-time-limit plan --scene "$scene" --time-limit 9.3e9
expect_bad_input plan-bench-time-limit plan-bench --movingai "$tmp/none.map" --time-limit 9.3e9
expect_bad_input explore-time-limit-huge explore --scene "$scene" --time-limit 1e12
printf 'type octile\nheight 2\nwidth 2\nmap\n..\n..\n' >"$tmp/two.map"
printf 'version 1\n0\ttwo.map\t2\t2\t0\t0\t1\t1\tinf\n' >"$tmp/two.map.scen"
expect_bad_input scen-inf-length plan-bench --movingai "$tmp/two.map"

# --- output paths that are folders are refused before the work starts
mkdir -p "$tmp/outdir"
expect_bad_input train-out-dir train --config "$tmp/tiny.yaml" --out "$tmp/outdir"
expect_bad_input train-checkpoint-dir train --config "$tmp/tiny.yaml" --out "$tmp/x" \
  --checkpoint "$tmp/outdir"
expect_bad_input train-log-dir train --config "$tmp/tiny.yaml" --out "$tmp/x" --log "$tmp/outdir"
sed "s|log: tiny.csv|log: $tmp/outdir|" "$tmp/tiny.yaml" >"$tmp/logdir.yaml"
expect_bad_input train-config-log-dir train --config "$tmp/logdir.yaml" --out "$tmp/x"
expect_bad_input explore-out-dir explore --scene "$scene" --out "$tmp/outdir"
expect_bad_input explore-png-dir explore --scene "$scene" --png "$tmp/outdir"
expect_bad_input render-png-dir render --scene "$scene" --png "$tmp/outdir"
expect_bad_input render-svg-dir render --scene "$scene" --svg "$tmp/outdir/"
expect_bad_input plan-png-dir plan --scene "$scene" --png "$tmp/outdir"
expect_bad_input plan-bench-db-dir plan-bench --movingai "$tmp/two.map" --db "$tmp/outdir"
expect_bad_input plan-bench-log-dir plan-bench --movingai "$tmp/two.map" --log "$tmp/outdir"
expect_bad_input plan-bench-png-dir plan-bench --movingai "$tmp/two.map" --png "$tmp/outdir"
expect_bad_input plan-bench-jobs-zero plan-bench --movingai "$tmp/two.map" --jobs 0
expect_bad_input plan-bench-jobs-many plan-bench --movingai "$tmp/two.map" --jobs 257
expect_bad_input navigate-jobs-zero navigate --scene "$scene" --jobs 0
expect_bad_input navigate-png-dir navigate --scene "$scene" --png "$tmp/outdir"
expect_bad_input navigate-trajectory-dir navigate --scene "$scene" --trajectory "$tmp/outdir"
[ -e "$tmp/x" ] && bad "a refused train wrote a policy" || ok

# --- one seed rule for every command: an integer in [0, 4294967295]
for cmd in "render --scene $scene --png $tmp/seed.png" "sim-bench --steps 10 --scans 10" \
    "plan --scene $scene" "plan-bench --movingai $tmp/two.map --scen $tmp/none.scen" \
    "navigate --scene $scene --controller pure-pursuit" "explore --scene $scene" \
    "train --env pendulum --steps 10" \
    "eval --policy $tmp/tiny.safetensors --config $tmp/tiny.yaml --episodes 1"; do
  read -r -a words <<<"$cmd"
  expect_bad_input "${words[0]} --seed -1" "${words[@]}" --seed -1
  expect_bad_input "${words[0]} --seed 2^32" "${words[@]}" --seed 4294967296
done
"$hn" render --scene "$scene" --png "$tmp/seed.png" --seed 4294967295 >/dev/null 2>"$tmp/err" &&
  ok || bad "render --seed 4294967295: $(cat "$tmp/err")"

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
