#!/usr/bin/env bash
# Checks the C++ sources against .clang-format, builds dockbench and runs
# every test: the quick and slow suites, the quick
# suite again under AddressSanitizer + UndefinedBehaviorSanitizer, and each
# libFuzzer target for a fixed number of seeded inputs from its seed corpus.
# Tests that use the shared real data find it through DOCKBENCH_SHARED_DATA
# (default: ../shared/data next to the repository) and skip when it is absent.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/check-format.sh
bash scripts/build.sh
if [ -z "${DOCKBENCH_SHARED_DATA:-}" ] && [ -d ../shared/data ]; then
  DOCKBENCH_SHARED_DATA="$(cd ../shared/data && pwd)"
fi
export DOCKBENCH_SHARED_DATA="${DOCKBENCH_SHARED_DATA:-}"
ctest --test-dir build --output-on-failure -j2
# Fuzzers first, so the run closes on the sanitized suite's ctest summary.
bash scripts/fuzz.sh
bash scripts/sanitize.sh
