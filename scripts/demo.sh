#!/usr/bin/env bash
# The main job on the bundled fixtures: installs what is needed, builds, and
# estimates the station pose for the fixture frames. Output: out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
mkdir -p out
./build/apps/dockbench pose \
  --camera fixtures/cameras/synthetic_1280x960.yaml \
  --layout fixtures/layouts/paper_ring8.yaml \
  --pixels fixtures/pose/approach_pixels.csv \
  --pixel-sigma 0.5 --format csv -o out/poses.csv
echo "demo: wrote out/poses.csv"
cat out/poses.csv
