#!/usr/bin/env bash
# The main job: installs the dependencies, builds hybridnav (Release) and runs the office
# scene demo: a summary of the scene, a picture with one damaged LiDAR scan, and the
# simulator's throughput. The picture lands in out/office_01.png.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
build_dir=${HYBRIDNAV_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$build_dir" -j2 --target hybridnav
mkdir -p out
hn="$build_dir/apps/hybridnav"
"$hn" scene --scene data/scenes/office_01.yaml
"$hn" render --scene data/scenes/office_01.yaml --png out/office_01.png \
  --corruption 'sectors:k=3,width=30deg+noise:sigma=0.01'
"$hn" sim-bench --scene data/scenes/office_01.yaml --steps 2000
echo "picture: out/office_01.png"
