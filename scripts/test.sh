#!/usr/bin/env bash
# Every test of foothold: set-up and build, the sources' formatting (scripts/format.sh --check),
# the test suite, the same suite under AddressSanitizer and UndefinedBehaviorSanitizer, and a
# 30-second run of every fuzzer (docs/RELIABILITY.md).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$here/scripts/setup.sh"
bash "$here/scripts/format.sh" --check
ctest --test-dir "$here/build" --output-on-failure -j2
bash "$here/scripts/sanitize.sh"
bash "$here/scripts/fuzz.sh" --seconds 30
