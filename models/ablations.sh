#!/usr/bin/env bash
# The design-choice ablations of docs/results.md: short runs (H = 128, 800 + 400 steps, root output
# seat_offset) on the built-in seated-intent data, each changing one thing from the base,
# evaluated on unseen clips (another seed) of all 9 operators with the estimator's defaults
# (smoothing 0.5). Usage: models/ablations.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
BIN=${1:-build}/tools/intentbody
OUT=${2:-/tmp/intentbody-ablations}
mkdir -p "$OUT"
base='"batch": 32, "steps": 64, "pose_iterations": 800, "root_iterations": 400, "validate_every": 200, "seed": 1'
seat=', "root_output": "seat_offset"'
declare -A variants=(
  [base]=', "hidden": 128'"$seat"
  [root-step]=', "hidden": 128, "root_output": "step"'
  [room-frame]=', "hidden": 128, "feature_frame": "room"'"$seat"
  [sixd]=', "hidden": 128, "rotation": "6d"'"$seat"
  [controller-orientations]=', "hidden": 128, "feature_set": "paper30+ori"'"$seat"
  [velocity-3]=', "hidden": 128, "velocity_weight": 3'"$seat"
  [fk-30]=', "hidden": 128, "fk_weight": 30'"$seat"
  [hidden-64]=', "hidden": 64'"$seat"
  [hidden-256]=', "hidden": 256'"$seat"
)
for name in base root-step room-frame sixd controller-orientations velocity-3 fk-30 hidden-64 hidden-256; do
  extra=${variants[$name]}
  echo "{ $base $extra }" > "$OUT/$name.json"
  "$BIN" train --data builtin:seated:4:1 --config "$OUT/$name.json" --out "$OUT/$name.safetensors" --no-checkpoint --quiet \
    | tail -1
  "$BIN" eval --model "$OUT/$name.safetensors" --data builtin:seated:1:7 --json > "$OUT/$name.eval.json"
  /usr/bin/python3 - "$name" "$OUT/$name.eval.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[2]))
g = r["groups"]
print("%-24s creators %6.2f cm  held-out %6.2f cm  root-rel %5.2f / %5.2f cm  MPJRE %5.2f deg  jitter %7.1f" % (
    sys.argv[1], g["creator"]["mpjpe_cm"], g["heldout"]["mpjpe_cm"], g["creator"]["mpjpe_root_relative_cm"],
    g["heldout"]["mpjpe_root_relative_cm"], r["mpjre_deg"], r["jitter"]))
PY
done
