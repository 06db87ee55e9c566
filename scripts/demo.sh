#!/usr/bin/env bash
# The main job: installs the dependencies, builds hybridnav (Release) and runs the office
# example: the shipped TD3 policy tracks an RRT-Connect path guided by A* (the default planner)
# across a generated office floor with a quarter of its LiDAR's field of view dead; the run is
# scored with FCL and drawn to out/office.png.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
build_dir=${HYBRIDNAV_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build_dir" -j2 --target hybridnav example_office
mkdir -p out
"$build_dir/apps/hybridnav" scene --scene data/scenes/office_01.yaml
echo
if ! "$build_dir/examples/office" out/office.png; then
  echo "(this run did not reach the goal free of collisions; see the table above)"
fi
