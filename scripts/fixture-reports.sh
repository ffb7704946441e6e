#!/usr/bin/env bash
# Runs each subcommand on the bundled fixtures into OUT_DIR and prints a
# sha256 line per file written, so that a behaviour-preserving change can be
# shown byte-identical: run it before and after, and diff the two listings.
#   bash scripts/fixture-reports.sh OUT_DIR > sums.txt
# Measured times (pose's per-frame time_ms, the sequence report's time
# columns) differ between any two runs and are removed before hashing.
set -euo pipefail
cd "$(dirname "$0")/.."
out="${1:?usage: fixture-reports.sh OUT_DIR}"
[ -e "$out" ] && { echo "fixture-reports: $out exists; give a new folder" >&2; exit 2; }
mkdir -p "$out"
db=./build/apps/dockbench
exec 3>&1 1>&2  # the commands' own messages to stderr, the listing to stdout
cam=fixtures/cameras/synthetic_1280x960.yaml
ring=fixtures/layouts/paper_ring8.yaml

$db groundtest fixtures/groundtest/paper_cases.yaml -o "$out/groundtest" > /dev/null
$db pose --camera "$cam" --layout "$ring" --pixels fixtures/pose/approach_pixels.csv \
  --pixel-sigma 0.5 -o "$out/poses.jsonl"
$db pose --camera "$cam" --layout "$ring" --pixels fixtures/pose/approach_pixels.csv \
  --pixel-sigma 0.5 --format csv --loss huber -o "$out/poses-huber.csv"
$db pose --camera "$cam" --layout "$ring" --pixels fixtures/pose/approach_pixels.csv \
  --solver opencv-sqpnp -o "$out/poses-sqpnp.jsonl"
$db render --camera "$cam" --layout "$ring" --approach 12,4,6 --water coastal --surface 1500 \
  --lamps 2 --seed 7 -o "$out/frames" > /dev/null
$db pose --camera "$cam" --layout "$ring" --images "$out/frames/*.png" --track \
  --annotate "$out/annotated" --report "$out/sequence" -o "$out/frames.jsonl"
$db calib-air --target fixtures/calib/opencv-left/target.yaml --images fixtures/calib/opencv-left \
  --fix-aspect-ratio --subpix-eps 0.1 --quiet -o "$out/left.yaml" --report "$out/calib-air"
$db calib-water --predict --air "$out/left.yaml" --port fixtures/ports/acrylic_20mm_sea.yaml \
  --layout "$ring" -o "$out/left-in-water.yaml" --report "$out/calib-water"
$db layout check --layout "$ring" --camera "$cam" --envelope fixtures/envelopes/envelope_approach.yaml \
  --quiet --no-plots --trials 20 -o "$out/layout-check" > /dev/null || [ $? -eq 3 ]  # 3: FAIL, reported
$db layout compare --quiet --no-plots --trials 20 --camera "$cam" --envelope fixtures/envelopes/envelope_approach.yaml \
  --layouts fixtures/layouts/{paper_ring8,ring4,ring12,ring8_distinguished}.yaml \
  -o "$out/layout-compare" > /dev/null

# Time is measured, not computed: drop it before hashing; and the folder's
# own name, which reports quote.
find "$out" -type f ! -name '.dockbench-output' | sort | while read -r f; do
  case "$f" in
    *.jsonl) sed -E 's/"time_ms":\{[^}]*\},?//g; s/"(detect|match|total)_ms":[-0-9.e]+,?//g' "$f" ;;
    */sequence/track.csv) sed -E 's/,[^,]*$//' "$f" ;;
    */sequence/report.md) sed -E 's/\| [0-9.]+ \/ [0-9.]+ \|$/|/' "$f" ;;
    *) cat "$f" ;;
  esac | sed "s|$out|OUT|g" | sha256sum | sed "s|-\$|${f#"$out"/}|"
done >&3
