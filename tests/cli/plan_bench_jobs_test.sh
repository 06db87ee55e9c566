#!/usr/bin/env bash
# plan-bench and navigate give the same rows on one thread, on two, and (plan-bench, when an
# MPI launcher is given) on two MPI ranks; the rank-0 database holds the serial run's rows.
# Times differ from run to run and are left out of the comparison.
# Usage: plan_bench_jobs_test.sh HYBRIDNAV_BINARY SOURCE_DIR [MPIEXEC]
set -uo pipefail
hn=$1
src=$2
mpiexec=${3:-}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
bad() { fail=1; echo "FAIL: $*"; }

# A 64 x 64 MovingAI map: a border, walls every 8 columns with a door at a row that moves,
# and 24 queries across it (reference = the octile distance, a lower bound).
awk 'BEGIN {
  print "type octile"; print "height 64"; print "width 64"; print "map";
  for (y = 0; y < 64; y++) {
    row = "";
    for (x = 0; x < 64; x++) {
      wall = (x % 8 == 4) && (y != (x * 7) % 60 + 2) && (y != (x * 3) % 61 + 1);
      row = row ((x == 0 || y == 0 || x == 63 || y == 63 || wall) ? "@" : ".");
    }
    print row;
  }
}' >"$tmp/doors.map"
awk 'BEGIN {
  print "version 1";
  for (k = 0; k < 24; k++) {
    sx = 1 + (k * 5) % 3; sy = 2 + (k * 11) % 60; gx = 61 + (k % 2); gy = 2 + (k * 17) % 60;
    dx = gx - sx; dy = gy - sy; if (dy < 0) dy = -dy;
    lo = dx < dy ? dx : dy; hi = dx < dy ? dy : dx;
    printf "%d\tdoors.map\t64\t64\t%d\t%d\t%d\t%d\t%.8f\n", 0, sx, sy, gx, gy, hi - lo + lo * sqrt(2);
  }
}' >"$tmp/doors.map.scen"

# The per-query rows of a plan-bench --json output without the times.
rows() { grep -o '"queries":\[.*\]' "$1" | sed -E 's/"time":[-0-9.e+]*,//g'; }
db_rows() {  # the runs table without time columns, in id order
  local cols
  cols=$(sqlite3 "$1" "SELECT group_concat(name) FROM pragma_table_info('runs') WHERE name NOT LIKE '%time%'")
  sqlite3 "$1" "SELECT $cols FROM runs ORDER BY id"
}

bench=(plan-bench --movingai "$tmp/doors.map" --planners astar,thetastar,RRTConnect --time-limit 5
       --seed 4 --quiet --json)
"$hn" "${bench[@]}" --jobs 1 --db "$tmp/one.db" --png "$tmp/one.png" >"$tmp/one.json" 2>"$tmp/err" ||
  bad "plan-bench --jobs 1: $(cat "$tmp/err")"
"$hn" "${bench[@]}" --jobs 2 --db "$tmp/two.db" >"$tmp/two.json" 2>"$tmp/err" ||
  bad "plan-bench --jobs 2: $(cat "$tmp/err")"
[ "$(rows "$tmp/one.json" | grep -o '"planner"' | wc -l)" -eq 72 ] ||
  bad "plan-bench --json: want 72 query rows, got $(rows "$tmp/one.json" | head -c 300)"
grep -q '"status":"exact"' "$tmp/one.json" || bad "plan-bench: no query solved"
[ "$(rows "$tmp/one.json")" = "$(rows "$tmp/two.json")" ] || bad "--jobs 2 rows differ from --jobs 1"
grep -q '"jobs":2' "$tmp/two.json" || bad "--jobs 2 not reported"
if command -v sqlite3 >/dev/null; then
  [ "$(db_rows "$tmp/one.db")" = "$(db_rows "$tmp/two.db")" ] || bad "--jobs 2 database rows differ"
  [ "$(sqlite3 "$tmp/one.db" 'SELECT count(*) FROM runs')" -eq 72 ] || bad "database: want 72 runs"
fi
# The picture: a PNG of 1200 x 380 (IHDR width and height, big-endian).
[ "$(od -An -tx1 -j12 -N12 "$tmp/one.png" | tr -d ' \n')" = "49484452000004b00000017c" ] ||
  bad "plan-bench --png: not a 1200 x 380 PNG"

if [ -n "$mpiexec" ]; then
  # As root OpenMPI needs --allow-run-as-root; --oversubscribe lets ranks share the cores.
  "$mpiexec" --allow-run-as-root --oversubscribe -n 2 "$hn" "${bench[@]}" --db "$tmp/mpi.db" \
    >"$tmp/mpi.json" 2>"$tmp/err" || bad "mpirun -n 2 plan-bench: $(cat "$tmp/err")"
  [ "$(wc -l <"$tmp/mpi.json")" -eq 1 ] || bad "mpirun -n 2: want one JSON line (rank 0 only)"
  grep -q '"ranks":2' "$tmp/mpi.json" || bad "mpirun -n 2: ranks not reported"
  [ "$(rows "$tmp/one.json")" = "$(rows "$tmp/mpi.json")" ] || bad "mpirun -n 2 rows differ from serial"
  if command -v sqlite3 >/dev/null; then
    [ "$(db_rows "$tmp/one.db")" = "$(db_rows "$tmp/mpi.db")" ] || bad "mpirun -n 2 database rows differ"
  fi
fi

# navigate over several runs: the same rows on two threads (wall times aside).
nav=(navigate --scene "$src/data/scenes/random_01.yaml" --controller pure-pursuit --runs 3 --json)
"$hn" "${nav[@]}" --jobs 1 >"$tmp/nav1.json" 2>"$tmp/err" || bad "navigate --jobs 1: $(cat "$tmp/err")"
"$hn" "${nav[@]}" --jobs 2 >"$tmp/nav2.json" 2>"$tmp/err" || bad "navigate --jobs 2: $(cat "$tmp/err")"
strip_wall() { sed -E 's/"(mean_)?wall_time_s":[-0-9.e+]*,?//g' "$1"; }
[ "$(strip_wall "$tmp/nav1.json")" = "$(strip_wall "$tmp/nav2.json")" ] ||
  bad "navigate --jobs 2 rows differ from --jobs 1"
grep -q '"runs":\[{' "$tmp/nav1.json" || bad "navigate: no runs"

[ "$fail" -eq 0 ] && echo "plan-bench and navigate: threads${mpiexec:+ and ranks} agree"
exit "$fail"
