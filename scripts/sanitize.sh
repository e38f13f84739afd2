#!/usr/bin/env bash
# Builds foothold with AddressSanitizer and UndefinedBehaviorSanitizer into build-asan/ and runs
# the whole test suite there (docs/RELIABILITY.md). Any sanitizer finding aborts the test.
# Usage: scripts/sanitize.sh [ctest options...]     (after scripts/setup.sh)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$here/build-asan"
# Release optimisation keeps the suite fast under the sanitizers; -g1 gives line numbers in
# reports. The Python module is left out: it would be loaded by an uninstrumented interpreter.
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="-g1" \
  -DFOOTHOLD_SANITIZE=address,undefined -DFOOTHOLD_BUILD_PYTHON=OFF -DFOOTHOLD_BUILD_BENCH=OFF \
  >/dev/null
cmake --build "$build" -j"$(nproc)"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$here/testing/sanitizers/lsan.supp:print_suppressions=0"
ctest --test-dir "$build" --output-on-failure -j2 "$@"
