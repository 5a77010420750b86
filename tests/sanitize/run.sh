#!/usr/bin/env bash
# The unit tests once under AddressSanitizer and UndefinedBehaviorSanitizer (build-asan by default,
# -DMITRALSPH_SANITIZE=ON), then the fuzz harnesses (tests/fuzz/run.sh). The README's test
# command and .ci/run call this after ctest; any sanitizer report fails it.
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${MITRALSPH_ASAN_BUILD_DIR:-build-asan}
cmake -S . -B "$build" -DMITRALSPH_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" >/dev/null
cmake --build "$build" -j2 --target mitralsph_unit_tests mitralsph_server_tests
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$build" -L unit --output-on-failure -j2
bash tests/fuzz/run.sh
