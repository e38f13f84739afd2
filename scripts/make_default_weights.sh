#!/usr/bin/env bash
# Regenerates the shipped cost weights, data/weights/default.json (the default wherever
# --weights is not given): the built-in training terrain (like Fig. 7 of the paper) is scanned by
# the simulated TOF camera, mapped at 1 cm, labelled by the synthetic expert with 1,000 groups
# per leg (Section 5.2) and learned with the ranking SVM (5-fold cross-validation) over the
# extended feature set (docs/FEATURES.md, "Feature sets").
# Usage: scripts/make_default_weights.sh   (after scripts/setup.sh)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
fh="$here/build/foothold"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$fh" scan --scene steps --seed 7 -o "$work/steps.pcd" >/dev/null
"$fh" map "$work/steps.pcd" -o "$work/steps.map" --resolution 0.01 >/dev/null
"$fh" expert "$work/steps.map" --groups 1000 --seed 7 --features extended \
  -o "$work/labels.jsonl" >/dev/null
# The weights' "source" field records how they were made, not the temporary folder.
source="scripts/make_default_weights.sh: scan --scene steps --seed 7; map --resolution 0.01;"
source+=" expert --groups 1000 --seed 7 --features extended; train --folds 5 --seed 7 --features extended"
"$fh" train "$work/labels.jsonl" -o "$here/data/weights/default.json" --folds 5 --seed 7 \
  --features extended \
  --source "$source"
