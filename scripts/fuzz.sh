#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (AddressSanitizer + UndefinedBehaviorSanitizer) into
# build-fuzz/ and fuzzes each one for a while from its seed corpus (docs/FUZZING.md).
# Usage: scripts/fuzz.sh [--seconds N] [TARGET...]
#   --seconds N   how long each target runs (default 30, the smoke run of the test command)
#   TARGET        pcd ply xyz map_file label_jsonl weights_json robot_file urdf label_request png
#                 frame_poses depth_image walk_shard boosted_weights ros1_bag mcap cdr
#                 rosbag2_sqlite rosbag2_metadata
#                 (default: all); two run at a time.
# A finding fails the run and leaves the input in build-fuzz/fuzz/work/TARGET/crash-*.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$here/build-fuzz"
seconds=30
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
case "$seconds" in ''|*[!0-9]*) echo "fuzz.sh: --seconds needs a whole number, got '$seconds'" >&2; exit 2 ;; esac
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="-g1" \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DFOOTHOLD_SANITIZE=address,undefined -DFOOTHOLD_BUILD_FUZZERS=ON \
  -DFOOTHOLD_BUILD_TESTS=OFF -DFOOTHOLD_BUILD_PYTHON=OFF -DFOOTHOLD_BUILD_BENCH=OFF \
  -DFOOTHOLD_FUZZ_SMOKE_SECONDS="$seconds" >/dev/null
cmake --build "$build" -j"$(nproc)" --target fuzzers
regex="fuzz_smoke_"
if [ ${#targets[@]} -gt 0 ]; then
  regex="fuzz_smoke_($(IFS='|'; echo "${targets[*]}"))\$"
fi
ctest --test-dir "$build" --output-on-failure --no-tests=error -j2 -L fuzz -R "$regex" --timeout $((seconds + 300))
