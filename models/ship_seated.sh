#!/usr/bin/env bash
# The shipped seated-intent model (docs/results.md, "Fine-tuning on real motion"), in two steps:
#   1. the base: the paper's 11 classes by 24 creators (models/seated-intent.train.json);
#   2. the base fine-tuned (train --start, models/seated-finetune.train.json) on DATA's creators
#      expressing every person of ../shared (CMU, HDM05) and the classes, whose clips are listed
#      twice (split_by_subject.py --builtin-copies 2) so that the model keeps them.
# Usage: models/ship_seated.sh [BUILD_DIR] [DATA_DIR] [OUT_DIR]; then copy
# OUT_DIR/seated-intent.safetensors to models/. DATA_DIR from: intentbody synth --out DATA_DIR
#   --mode seated --builtin 30 --in-place 0.5 --operators C1-C24,H1-H6,W1-W6,S1-S3
# (only the creators' clips train). A step whose output exists is not run again. Both configs take
# the controllers' orientations as input (paper30+ori); the shipped model is this script on data
# made with every clip on the floor (docs/results.md, "The controllers' orientations as seated
# input, on the floor").
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BIN=${1:-build}/tools/intentbody
DATA=${2:-/tmp/seated-mix}
OUT=${3:-/tmp/intentbody-ship-seated}
source "$ROOT/models/out_dir.sh"
claim_out_dir ship_seated.sh "$OUT" "data $(realpath "$DATA"), configs $(cat "$ROOT/models/seated-intent.train.json" \
  "$ROOT/models/seated-finetune.train.json" | sha256sum | cut -c1-16)"
[ -f "$OUT/base.safetensors" ] ||
  "$BIN" train --data builtin:seated:30:1:C1-C24 --config "$ROOT/models/seated-intent.train.json" \
    --out "$OUT/base.safetensors" --no-checkpoint --quiet | tail -1
held_out_fold "$OUT/all" "$DATA" "" --operators --builtin-copies 2
[ -f "$OUT/seated-intent.safetensors" ] ||
  "$BIN" train --data "$OUT/all" --config "$ROOT/models/seated-finetune.train.json" --start "$OUT/base.safetensors" \
    --out "$OUT/seated-intent.safetensors" --no-checkpoint --quiet | tail -1
