#!/usr/bin/env bash
# Strangers (docs/results.md, "Strangers: cross-dataset and held-out CMU"; issue 20): folds of a
# direct-mode dataset made by `intentbody synth --mode direct` with CMU and HDM05 in it, each held
# out by person (split_by_subject.py --heldout: CMU subject numbers or HDM05 actor names; the
# default "mm,tr" is HDM05's own test split, "8,14" a CMU fold of models/cross_subject.sh), the
# shipped direct configuration trained on everybody else, then four bodies evaluated on the
# held-out clips only (FOLD/heldout/, the clip files shared):
#   eval.json     the network with the leg fix (the layer's default)
#   nofix.json    the network alone (--no-still-feet)
#   ik.json       the IK peer (--baseline ik)
#   mean.json     the mean pose (--baseline mean)
# and three on the still-stance variant of the held-out clips (their arms over a still stance,
# --data still:FOLD/heldout): still.json, still-nofix.json, still-ik.json.
# Prints one table per fold; models/by_motion.py --bodies FOLD gives the same per motion.
# Usage: FOLDS="mm,tr 8,14" models/cross_dataset.sh [BUILD_DIR] [DATA_DIR] [OUT_DIR] [CONFIG]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BIN=${1:-build}/tools/intentbody
DATA=${2:-/tmp/direct-mix}
OUT=${3:-/tmp/intentbody-cross-dataset}
CONFIG=${4:-$ROOT/models/standing-direct.train.json}
read -r -a FOLDS <<< "${FOLDS:-mm,tr 8,14}"
source "$ROOT/models/out_dir.sh"
claim_out_dir cross_dataset.sh "$OUT" "config $(realpath "$CONFIG") $(sha256sum < "$CONFIG" | cut -c1-16), data $(realpath "$DATA")"
for held in "${FOLDS[@]}"; do
  dir="$OUT/fold-${held//,/-}"
  held_out_fold "$dir" "$DATA" "$held"
  [ -f "$dir/model.safetensors" ] ||
    "$BIN" train --data "$dir" --config "$CONFIG" --out "$dir/model.safetensors" --no-checkpoint --quiet | tail -1
  run() {  # run OUTPUT.json DATA [eval options]
    local out=$1 data=$2; shift 2
    [ -s "$dir/$out" ] || "$BIN" eval --model "$dir/model.safetensors" --data "$data" --json "$@" > "$dir/$out.tmp"
    [ -s "$dir/$out" ] || mv "$dir/$out.tmp" "$dir/$out"
  }
  run eval.json "$dir/heldout"
  run nofix.json "$dir/heldout" --no-still-feet
  run ik.json "$dir/heldout" --baseline ik
  run mean.json "$dir/heldout" --baseline mean
  run still.json "still:$dir/heldout"
  run still-nofix.json "still:$dir/heldout" --no-still-feet
  run still-ik.json "still:$dir/heldout" --baseline ik
  /usr/bin/python3 "$ROOT/models/by_motion.py" --bodies "$dir" --summary
done
