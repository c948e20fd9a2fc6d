#!/usr/bin/env bash
# Direct mode on CMU subjects held out from training, every subject once (docs/results.md, section 2):
# five folds by subject over a direct-mode dataset made by `intentbody synth --mode direct`
# (each fold: a copy of dataset.json re-split with split_by_subject.py, the clip files shared),
# the shipped direct configuration trained on the other subjects, then evaluated on the held-out
# ones. Prints each fold and the frame-weighted mean over all held-out clips.
# Usage: models/cross_subject.sh [BUILD_DIR] [DATA_DIR] [OUT_DIR] [CONFIG]
# TRAIN_FRACTION=F trains each fold on that fraction of its training subjects (the learning curve).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BIN=${1:-build}/tools/intentbody
DATA=${2:-/tmp/direct-mix}
OUT=${3:-/tmp/intentbody-cross-subject}
CONFIG=${4:-$ROOT/models/standing-direct.train.json}
FRACTION=${TRAIN_FRACTION:-1}
FOLDS=("5,13" "8,14" "2,16,124" "1,6,10,12" "3,11,64,118")
source "$ROOT/models/out_dir.sh"
claim_out_dir cross_subject.sh "$OUT" \
  "config $(realpath "$CONFIG") $(sha256sum < "$CONFIG" | cut -c1-16), data $(realpath "$DATA"), training subjects x$FRACTION"
for k in "${!FOLDS[@]}"; do
  held=${FOLDS[$k]}
  dir="$OUT/fold$k"
  mkdir -p "$dir"
  ln -sfn "$(realpath "$DATA/inputs")" "$dir/inputs"
  ln -sfn "$(realpath "$DATA/targets")" "$dir/targets"
  cp "$DATA/dataset.json" "$dir/dataset.json"
  /usr/bin/python3 "$ROOT/models/split_by_subject.py" "$dir" --heldout "$held" --train-fraction "$FRACTION"
  [ -f "$dir/model.safetensors" ] ||
    "$BIN" train --data "$dir" --config "$CONFIG" --out "$dir/model.safetensors" --no-checkpoint --quiet | tail -1
  "$BIN" eval --model "$dir/model.safetensors" --data "$dir" --json > "$dir/eval.json"
  "$BIN" eval --model "$dir/model.safetensors" --data "$dir" --json --baseline mean > "$dir/baseline.json"
done
/usr/bin/python3 - "$OUT" "${FOLDS[@]}" <<'PY'
import json, sys
out, folds = sys.argv[1], sys.argv[2:]
keys = ["mpjpe_cm", "mpjpe_root_relative_cm", "upper_body_cm", "lower_body_cm", "hand_error_cm"]
tot, base, frames = dict.fromkeys(keys, 0.0), 0.0, 0
print("%-14s %7s %7s %7s %7s %7s %7s %9s %9s" % ("held out", "frames", "MPJPE", "rootrel", "upper", "lower",
                                                "hands", "mean pose", "train"))
for k, held in enumerate(folds):
    g = json.load(open("%s/fold%d/eval.json" % (out, k)))["groups"]
    b = json.load(open("%s/fold%d/baseline.json" % (out, k)))["groups"]["heldout"]["mpjpe_cm"]
    h = g["heldout"]
    print("%-14s %7d %7.2f %7.2f %7.2f %7.2f %7.2f %9.2f %9.2f" % (held, h["frames"], *[h[x] for x in keys], b,
                                                               g["creator"]["mpjpe_cm"]))
    for x in keys: tot[x] += h[x] * h["frames"]
    base += b * h["frames"]
    frames += h["frames"]
print("%-14s %7d %7.2f %7.2f %7.2f %7.2f %7.2f %9.2f" % ("all subjects", frames, *[tot[x] / frames for x in keys],
                                                        base / frames))
PY
