#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan) in build-san/ and runs
# each for FUZZ_SECONDS (default 15) from its committed seed corpus
# (tests/fuzz/corpus/<target>/). A crash stops the script; the input that
# caused it is kept in build-san/crashes/<target>/ and becomes a regression
# seed in the corpus once fixed.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${FUZZ_SECONDS:-15}"
targets=(fuzz_layout fuzz_camera fuzz_observations fuzz_envelope fuzz_study fuzz_solvers)
bash scripts/configure-san.sh
cmake --build build-san -j2 --target "${targets[@]}" >> build-san.log 2>&1 || { tail -n 60 build-san.log; exit 1; }
for t in "${targets[@]}"; do
  work="build-san/corpus/$t"
  crashes="build-san/crashes/$t"
  rm -rf "$work" "$crashes"
  mkdir -p "$work" "$crashes"
  if ! ./build-san/tests/fuzz/"$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix="$crashes/" -print_final_stats=1 "$work" "tests/fuzz/corpus/$t" \
      > "build-san/$t.log" 2>&1; then
    tail -n 40 "build-san/$t.log"
    echo "fuzz: $t FAILED; reproducer in $crashes/"
    exit 1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "build-san/$t.log" | grep -o '[0-9]*$' || echo "?")
  echo "fuzz: $t ok ($runs inputs in ${seconds} s)"
done
