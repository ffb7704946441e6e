#!/usr/bin/env bash
# The main job on the bundled fixtures: installs what is needed, builds, and
# re-runs the paper's ground study (8 cases x sigma 0, 3, 5 px x 1000 trials)
# on fixtures/groundtest/paper_cases.yaml; then estimates the poses of the
# fixture frames, calibrates the opencv-left camera and predicts it behind
# an example flat port. Output: out/groundtest-paper_cases/, out/poses.csv,
# out/calib-air-left/, out/calib-water-predicted/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
mkdir -p out
./build/apps/dockbench groundtest fixtures/groundtest/paper_cases.yaml \
  -o out/groundtest-paper_cases
echo "demo: report in out/groundtest-paper_cases/report.md"
./build/apps/dockbench pose \
  --camera fixtures/cameras/synthetic_1280x960.yaml \
  --layout fixtures/layouts/paper_ring8.yaml \
  --pixels fixtures/pose/approach_pixels.csv \
  --pixel-sigma 0.5 --format csv -o out/poses.csv
echo "demo: wrote out/poses.csv"
./build/apps/dockbench calib-air --target fixtures/calib/opencv-left/target.yaml \
  --images fixtures/calib/opencv-left --fix-aspect-ratio --subpix-eps 0.1 --quiet \
  -o out/left.yaml --report out/calib-air-left
./build/apps/dockbench calib-water --predict --air out/left.yaml \
  --port fixtures/ports/acrylic_20mm_sea.yaml --layout fixtures/layouts/paper_ring8.yaml \
  -o out/left-in-water.yaml --report out/calib-water-predicted
echo "demo: calibration reports in out/calib-air-left/ and out/calib-water-predicted/"
