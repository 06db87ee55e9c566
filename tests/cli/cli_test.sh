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

# expect_usage_error NAME ARGS...: exit code 2, exactly one line on stderr, nothing on stdout
expect_bad_input() {
  local name=$1
  shift
  "$hn" "$@" >"$tmp/out" 2>"$tmp/err"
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
  ls "$tmp" | grep -q '\.tmp$' && bad "render left a temp file" || ok
else
  bad "render: $(cat "$tmp/err")"
fi

# --- sim-bench --json
"$hn" sim-bench --scene "$scene" --steps 200 --scans 200 --json >"$tmp/bench.json" 2>&1 || bad sim-bench
expect_contains sim-bench "$tmp/bench.json" '"lidar_scans_per_s"'

# --- navigate with a classical controller, then score its trajectory independently
if "$hn" navigate --scene "$scene" --controller pure-pursuit --json --trajectory "$tmp/run.csv" \
    --png "$tmp/run.png" >"$tmp/nav.json" 2>"$tmp/err"; then
  expect_contains navigate "$tmp/nav.json" '"goal_reached":true'
  expect_contains navigate "$tmp/nav.json" '"success_rate":1'
  "$hn" score --scene "$scene" --trajectory "$tmp/run.csv" --json >"$tmp/score.json" 2>&1 || bad score
  expect_contains score "$tmp/score.json" '"goal_reached":true'
  expect_contains score "$tmp/score.json" '"collisions":0'
else
  bad "navigate: $(cat "$tmp/err")"
fi
expect_bad_input unknown-controller navigate --scene "$scene" --controller teleport
expect_bad_input unknown-planner navigate --scene "$scene" --planner warp
printf 't,x,y\n0,1,zz\n' >"$tmp/bad.csv"
expect_bad_input bad-trajectory score --scene "$scene" --trajectory "$tmp/bad.csv"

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
  "$hn" plan --map "$arena" --start 44.5,18.5 --goal 43.5,20.5,0.5 --json \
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

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
