#!/usr/bin/env bash
# Builds the libFuzzer harnesses with Debian's clang in their own build folder (build-fuzz,
# ASan+UBSan) and runs each for a bounded time (MITRALSPH_FUZZ_SECONDS, default 60) on a
# copy of the seed corpus in tests/fuzz/corpus. A crash, timeout, leak or sanitizer report
# makes libFuzzer exit non-zero, and so this script; the input is kept as build-fuzz/crash-*.
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${MITRALSPH_FUZZ_SECONDS:-60}
build=${MITRALSPH_FUZZ_BUILD_DIR:-build-fuzz}
if ! command -v clang++ >/dev/null 2>&1; then
  echo "fuzz: clang++ is not installed (deploy/install-deps.sh installs it); harnesses not built"
  exit 0
fi
CC=clang CXX=clang++ cmake -S . -B "$build" -DMITRALSPH_FUZZ=ON -DMITRALSPH_BUILD_TESTS=OFF \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" >/dev/null
cmake --build "$build" -j2 --target fuzz_scene fuzz_router
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
for harness in scene router; do
  corpus=$(mktemp -d)
  cp tests/fuzz/corpus/"$harness"/* "$corpus"/
  echo "fuzz_$harness: ${seconds} s from $(ls "$corpus" | wc -l) seeds"
  "$build/tests/fuzz/fuzz_$harness" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 \
    -max_len=16384 -print_final_stats=1 -artifact_prefix="$build/" "$corpus" 2>"$build/fuzz_$harness.log" ||
    { tail -60 "$build/fuzz_$harness.log"; echo "fuzz_$harness: FAILED (see above)"; exit 1; }
  grep -E "^(stat::number_of_executed_units|stat::peak_rss_mb)" "$build/fuzz_$harness.log" || true
  echo "fuzz_$harness: no crash in ${seconds} s ($(ls "$corpus" | wc -l) corpus inputs)"
  rm -rf "$corpus"
done
