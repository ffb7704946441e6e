#!/usr/bin/env bash
# Fails when a C++ source differs from .clang-format; prints the files.
# Fix with: git ls-files '*.cpp' '*.h' | xargs clang-format -i
set -euo pipefail
cd "$(dirname "$0")/.."
if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.cpp' '*.h')
else
  mapfile -t files < <(find . -path ./build -prune -o -path ./build-san -prune -o \
                         \( -name '*.cpp' -o -name '*.h' \) -print)
fi
bad=()
for f in "${files[@]}"; do
  clang-format --style=file "$f" | cmp -s - "$f" || bad+=("$f")
done
if [ ${#bad[@]} -gt 0 ]; then
  printf 'format: differs from .clang-format: %s\n' "${bad[@]}"
  echo "format: ${#bad[@]} file(s); fix with: git ls-files '*.cpp' '*.h' | xargs clang-format -i"
  exit 1
fi
echo "format: ok (${#files[@]} files)"
