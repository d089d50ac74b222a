#!/usr/bin/env bash
# The test command: installs what is missing, builds with -Wall -Wextra -Werror
# in the release preset and in the ASan+UBSan debug preset, runs ctest in both,
# then builds the libFuzzer targets with clang and runs each for a bounded time.
# The ASan test preset leaves out the tests labelled `long` (tests/CMakeLists.txt):
# the freight critical-speed searches and the long train runs (minutes under
# ASan each); the same code paths run under ASan in the shorter tests.
# Both leave out the tests labelled `extended` (further points of a
# validation checked at others; `ctest --test-dir build/release -L extended`
# runs them).
# The asan and fuzz presets write line-table debug info only (-g1): the
# sanitizers' reports keep file:line, the compile and link write a fraction
# of the full -g information (build time).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs="$(nproc)"
fuzz_seconds="${RAILVAL_FUZZ_SECONDS:-30}"

for preset in release asan; do
  echo "== build and test: $preset"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  ctest --preset "$preset" -j "$jobs"
done

echo "== fuzz: ${fuzz_seconds} s per target"
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$jobs"
for target in build/fuzz/tests/fuzz/*_fuzz; do
  name="$(basename "$target")"
  corpus="build/fuzz/corpus/$name"
  mkdir -p "$corpus"
  seeds="tests/fuzz/seeds/$name"
  [ -d "$seeds" ] && cp -n "$seeds"/* "$corpus"/ 2>/dev/null || true
  echo "-- $name"
  "$target" -max_total_time="$fuzz_seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 "$corpus" 2>&1 | tail -n 4
done
echo "all tests and fuzz runs passed"
