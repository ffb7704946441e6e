#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) in build-san/ and runs
# each from its committed seed corpus (tests/fuzz/corpus/<target>/).
#
# CI runs are reproducible: a fixed libFuzzer seed (FUZZ_SEED, default 1)
# and a fixed number of inputs per target (2 to 6 s each here, two targets
# at a time; CI's whole run has to stay under 20 minutes on 2 cores, so the
# budgets are 60 % of the previous ones since the Python module joined the
# build, 2026-12-15; fuzz_matcher's 40 became 200 when the pose refinement
# got twice as fast, 2026-12-21: 3 s). For
# exploratory runs set FUZZ_SECONDS to fuzz each target for that long with a
# random seed instead. A crash stops the script; the input that caused it is
# kept in build-san/crashes/<target>/ and, once fixed, joins the corpus as a
# regression seed.
set -euo pipefail
cd "$(dirname "$0")/.."
declare -A runs=([fuzz_layout]=15000 [fuzz_camera]=9000 [fuzz_observations]=50000
                 [fuzz_envelope]=9000 [fuzz_study]=4000 [fuzz_target]=36000 [fuzz_solvers]=1200
                 [fuzz_detection_cache]=21000 [fuzz_survey]=36000 [fuzz_matcher]=200
                 [fuzz_image]=2500 [fuzz_detector]=3000 [fuzz_design_spec]=12000
                 [fuzz_tracker]=40)
# Longest first, so that the two lanes end together.
targets=(fuzz_layout fuzz_camera fuzz_target fuzz_observations fuzz_detection_cache fuzz_survey
         fuzz_matcher fuzz_tracker fuzz_envelope fuzz_study fuzz_design_spec fuzz_solvers fuzz_image
         fuzz_detector)
bash scripts/configure-san.sh
cmake --build build-san -j2 --target "${targets[@]}" >> build-san.log 2>&1 || { tail -n 60 build-san.log; exit 1; }
# Two targets at a time (each libFuzzer run is one process): the machine's
# two cores. Each prints one line; a failure prints its log's tail.
run_one() {
  local t=$1 runs=$2
  local work="build-san/corpus/$t"
  local crashes="build-san/crashes/$t"
  rm -rf "$work" "$crashes"
  mkdir -p "$work" "$crashes"
  if [ -n "${FUZZ_SECONDS:-}" ]; then
    local budget=(-max_total_time="$FUZZ_SECONDS")
  else
    local budget=(-runs="$runs" -seed="${FUZZ_SEED:-1}")
  fi
  if ! ./build-san/tests/fuzz/"$t" "${budget[@]}" -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix="$crashes/" -print_final_stats=1 "$work" "tests/fuzz/corpus/$t" \
      > "build-san/$t.log" 2>&1; then
    tail -n 40 "build-san/$t.log"
    echo "fuzz: $t FAILED; reproducer in $crashes/"
    return 1
  fi
  done_runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "build-san/$t.log" | grep -o '[0-9]*$' || echo "?")
  secs=$(grep -o 'Done [0-9]* runs in [0-9]* second' "build-san/$t.log" | grep -o 'in [0-9]*' | grep -o '[0-9]*' || echo "?")
  if [ -n "${FUZZ_SECONDS:-}" ]; then seed_note="random seed"; else seed_note="seed ${FUZZ_SEED:-1}"; fi
  echo "fuzz: $t ok ($done_runs inputs, ${secs} s, $seed_note)"
}
export -f run_one
export FUZZ_SECONDS FUZZ_SEED
for t in "${targets[@]}"; do echo "$t ${runs[$t]}"; done \
  | xargs -P 2 -L 1 bash -c 'run_one "$0" "$1"' || { echo "fuzz: FAILED"; exit 1; }
