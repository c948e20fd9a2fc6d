#!/usr/bin/env bash
# The design-choice ablations of docs/results.md: short runs (H = 128, 800 + 400 steps) on the
# built-in seated-intent data, each changing one thing from the base, evaluated on unseen clips
# (another seed) of all 9 operators. Usage: models/ablations.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
BIN=${1:-build}/tools/intentbody
OUT=${2:-/tmp/intentbody-ablations}
mkdir -p "$OUT"
base='"batch": 32, "steps": 64, "pose_iterations": 800, "root_iterations": 400, "validate_every": 200, "seed": 1'
declare -A variants=(
  [base]=', "hidden": 128'
  [room-frame]=', "hidden": 128, "feature_frame": "room"'
  [sixd]=', "hidden": 128, "rotation": "6d"'
  [controller-orientations]=', "hidden": 128, "feature_set": "paper30+ori"'
  [hidden-64]=', "hidden": 64'
  [hidden-256]=', "hidden": 256'
)
for name in base room-frame sixd controller-orientations hidden-64 hidden-256; do
  extra=${variants[$name]}
  echo "{ $base $extra }" > "$OUT/$name.json"
  "$BIN" train --data builtin:seated:4:1 --config "$OUT/$name.json" --out "$OUT/$name.safetensors" --no-checkpoint --quiet \
    | tail -1
  "$BIN" eval --model "$OUT/$name.safetensors" --data builtin:seated:1:7 --json > "$OUT/$name.eval.json"
  /usr/bin/python3 - "$name" "$OUT/$name.eval.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[2]))
g = r["groups"]
print("%-24s creators %6.2f cm  held-out %6.2f cm  MPJRE %5.2f deg  jitter %7.1f" % (
    sys.argv[1], g["creator"]["mpjpe_cm"], g["heldout"]["mpjpe_cm"], r["mpjre_deg"], r["jitter"]))
PY
done
