#!/usr/bin/env bash
# Records what the program gives for a fixed set of runs, so that two builds (before and after a
# change meant to keep behaviour) can be compared byte for byte.
# Usage: scripts/behaviour_snapshot.sh [--build DIR] [--quick] OUT
#          runs every command below with DIR/foothold (default build/) inside the new folder OUT:
#          each command's stdout, stderr and exit status, and every file it writes (maps, clouds,
#          labels, weights, layers, figures, trials.json, the reproduce page)
#        scripts/behaviour_snapshot.sh --compare A B
#          lists every file that differs between two snapshots; exit 1 when any does
#   --quick   leaves out the walk and reproduce runs (the slow part, a few minutes)
# The runs are deterministic (fixed seeds, relative paths), so a snapshot taken twice with one
# build is the same bytes; the wall-clock "seconds" of a JSON output and the source tree's path
# are replaced by marks.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$here/build"
quick=0
if [ "${1:-}" = "--compare" ]; then
  [ $# -eq 3 ] || { echo "behaviour_snapshot.sh: --compare needs two folders" >&2; exit 2; }
  if diff -r -q "$2" "$3"; then
    echo "behaviour_snapshot.sh: $2 and $3 are the same bytes ($(find "$2" -type f | wc -l) files)"
    exit 0
  fi
  exit 1
fi
while [ $# -gt 1 ]; do
  case "$1" in
    --build) build="$(cd "$2" && pwd)"; shift 2 ;;
    --quick) quick=1; shift ;;
    *) echo "behaviour_snapshot.sh: unknown option '$1' (see the comment at its top)" >&2; exit 2 ;;
  esac
done
[ $# -eq 1 ] || { echo "behaviour_snapshot.sh: give the snapshot folder" >&2; exit 2; }
out="$1"
[ ! -e "$out" ] || { echo "behaviour_snapshot.sh: '$out' exists; give a new folder" >&2; exit 2; }
foothold="$build/foothold"
[ -x "$foothold" ] || { echo "behaviour_snapshot.sh: no program at $foothold" >&2; exit 2; }
mkdir -p "$out"
cd "$out"
n=0
# run NAME ARGS...: foothold ARGS with stdout, stderr and the exit status kept as NAME.*
run() {
  local name="$1"
  shift
  n=$((n + 1))
  set +e
  FOOTHOLD_PROGRESS=0 "$foothold" "$@" >"$name.out" 2>"$name.err"
  echo $? >"$name.status"
  set -e
  # Wall-clock times are the one thing that differs between two runs of one build.
  sed -i -E 's/("seconds": )[0-9.eE+-]+/\1"(wall time)"/' "$name.out"
}

# Kinematics and default footholds, for the paper's robot and a URDF one.
run fk_paper fk --leg LF --joints 10,-20,30 --json
run fk_go1 fk --leg RB --robot go1 --joints 0,40,-80 --json
run ik_paper ik --leg LF --foot 0.1,0.1,-0.5 --json
run footholds footholds --center 1.5,1.0 --heading 30 --json
run fk_anymal fk --leg LB --robot anymal_c --joints 0,30,-60 --json
run fk_go1_text fk --leg LF --robot go1 --joints 5,45,-90
run fk_paper_text fk --leg RB --joints 10,-20,30
run ik_go1 ik --leg RF --robot go1 --foot 0.2,-0.15,-0.3 --frame body --json
run ik_anymal_text ik --leg LB --robot anymal_c --foot -0.35,0.2,-0.5 --frame body
run ik_paper_text ik --leg LF --foot 0.1,0.1,-0.5
run footholds_go1 footholds --center 1.5,1.0 --heading 30 --robot go1 --json
run urdf_paper urdf -o paper_robot.urdf
# Clouds and maps.
run scan_step scan --scene step -o step.pcd --seed 3 --json --quiet
run scan_rough scan --scene rough -o rough.ply --seed 4 --json --quiet
run map_step map step.pcd -o step.map --json
run map_rough map rough.ply -o rough.map --resolution 0.02 --json
run scan_frames scan --scene step --frames-dir frames --frames 8 --lanes 1 --pose-sigma 0.02 \
  --pose-sigma-deg 1 --seed 5 --json --quiet
run map_frames map --frames-dir frames --register -o frames.map --poses-out frames_poses.json --json
run probe probe step.map --at 2.0,1.0 --heading 0 --leg LF --center 1.6,1.0 --json
run view_elevation view step.map --png view_elevation.png --json
run view_slope view step.map --layer slope --png view_slope.png --json
run export export step.map --out layers --center 1.6,1.0 --heading 0 --format both --json
# Learning.
run expert expert step.map --groups 40 -o labels.jsonl --seed 6 --json
run train train labels.jsonl -o weights.json --json
run evaluate evaluate labels.jsonl --weights weights.json --json
# Selection.
run select_default select step.map --center 1.6,1.0 --heading 0 --no-check-legs --json
run select_paper select step.map --center 1.6,1.0 --heading 0 --weights paper --no-check-legs --json
run select_line select step.map --center 1.6,1.0 --heading 0 --mode line --no-check-legs --json
run select_checked select step.map --center 1.6,1.0 --heading 0 --check-legs --json \
  --png select_checked.png
run select_go1 select step.map --center 1.6,1.0 --heading 0 --robot go1 --no-check-legs --json
run select_learned select step.map --center 1.6,1.0 --heading 15 --weights weights.json --no-check-legs --json
run select_go1_checked select step.map --center 1.6,1.0 --heading 0 --robot go1 --check-legs \
  --json
run select_anymal select step.map --center 1.6,1.0 --heading 0 --robot anymal_c --check-legs \
  --json
run select_paper_urdf select step.map --center 1.6,1.0 --heading 0 --robot paper_robot.urdf \
  --check-legs --json
run probe_go1 probe step.map --at 2.0,1.0 --heading 0 --leg LF --center 1.6,1.0 --robot go1 --json
if [ "$quick" -eq 0 ]; then
  run walk walk --strategy static,line,rect,rect+check --trials 4 --seed 3 --out walk --quiet \
    --json
  run reproduce reproduce --trials 10 --seed 3 --out reproduce --quiet --json
  run walk_go1 walk --robot go1 --strategy static,rect+check --trials 2 --seed 3 --out walk_go1 \
    --quiet --json
  run walk_anymal walk --robot anymal_c --strategy rect+check --trials 2 --seed 3 --quiet --json
fi
# Pages link the documents of the source tree the program was built from: its path is replaced
# by a mark, so that builds of two source trees (two worktrees) compare.
source_tree="$(cd "$(dirname "$(readlink -f "$foothold")")" && \
  sed -n 's/^CMAKE_HOME_DIRECTORY:INTERNAL=//p' CMakeCache.txt)"
if [ -n "$source_tree" ]; then
  grep -rlI -F "${source_tree#/}" . | while read -r f; do
    sed -i "s|${source_tree#/}|(source tree)|g" "$f"
  done
fi
echo "behaviour_snapshot.sh: $n runs into $out ($(find . -type f | wc -l) files)"
