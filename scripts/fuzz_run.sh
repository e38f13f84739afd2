#!/usr/bin/env bash
# Runs one libFuzzer target for a fixed time (docs/FUZZING.md).
# Usage: scripts/fuzz_run.sh FUZZER SECONDS MAX_LEN WORK_DIR SEED_DIR...
# New inputs go to WORK_DIR/corpus, a crashing input to WORK_DIR/crash-*; the exit status is the
# fuzzer's (non-zero on any finding). The last lines printed are libFuzzer's final statistics.
set -euo pipefail
fuzzer="$1" seconds="$2" max_len="$3" work="$4"
shift 4
mkdir -p "$work/corpus"
# -timeout: one input taking longer than this [s] is a finding (a hang);
# -rss_limit_mb: more memory than this is a finding (an unbounded allocation).
exec "$fuzzer" -max_total_time="$seconds" -max_len="$max_len" -timeout=10 -rss_limit_mb=2560 \
  -print_final_stats=1 -artifact_prefix="$work/" "$work/corpus" "$@"
