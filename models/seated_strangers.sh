#!/usr/bin/env bash
# Seated intent for people and operators nobody trained on (issue 14; docs/results.md, "Seated
# strangers"): a seated dataset made by `intentbody synth --mode seated` with creator, held-out,
# wide and strategy operators (docs/operator-model.md) expressing CMU, HDM05 and built-in targets,
# split by person and by operator (split_by_subject.py --operators): the creators express the
# training people's motions and the built-in classes, every other operator only the held-out
# people's motions. CONFIG (default: the shipped seated configuration) is trained on the training
# side; then the new model and the shipped one are evaluated on
#   heldout/                  the held-out people's motions by H, W and S operators (real capture)
#   builtin:seated:2:7        the paper's classes, the default operators (the shipped figure)
#   builtin:seated:2:7:unseen the paper's classes by the W and S operators
# and a table per motion family (by_motion.py's names) and per operator kind is printed.
# CLOCK=operator scores against the target on each operator's clock (eval --target-clock operator,
# docs/metrics.md); the default is the target's own. START=MODEL fine-tunes from that model
# (train --start) instead of training from scratch; COPIES=N lists the built-in classes' training
# clips N times (split_by_subject.py --builtin-copies). The shipped recipe's fold:
#   FOLD=mm,tr CLOCK=operator START=BASE COPIES=2 models/seated_strangers.sh build DATA OUT \
#     models/seated-finetune.train.json
# with BASE from models/ship_seated.sh's first step (the built-in classes only).
# Usage: FOLD=bd,bk,dg,mm,tr models/seated_strangers.sh [BUILD_DIR] [DATA_DIR] [OUT_DIR] [CONFIG]
# DATA_DIR from: intentbody synth --out DATA_DIR --mode seated --builtin 30 --in-place 0.5 \
#   --operators C1,C2,C3,H1,H2,H3,H4,H5,H6,W1,W2,W3,W4,W5,W6,S1,S2,S3
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BIN=${1:-build}/tools/intentbody
DATA=${2:-/tmp/seated-mix}
OUT=${3:-/tmp/intentbody-seated-strangers}
CONFIG=${4:-$ROOT/models/seated-intent.train.json}
FOLD=${FOLD:-bd,bk,dg,mm,tr}
SHIPPED=$ROOT/models/seated-intent.safetensors
source "$ROOT/models/out_dir.sh"
COPIES=${COPIES:-1}
start=(); [ -z "${START:-}" ] || start=(--start "$START")
claim_out_dir seated_strangers.sh "$OUT" "config $(realpath "$CONFIG") $(sha256sum < "$CONFIG" | cut -c1-16), data $(realpath "$DATA")${START:+, start $(realpath "$START") $(sha256sum < "$START" | cut -c1-16)}, copies $COPIES"
dir="$OUT/fold-${FOLD//,/-}"
held_out_fold "$dir" "$DATA" "$FOLD" --operators --builtin-copies "$COPIES"
[ -f "$dir/model.safetensors" ] ||
  "$BIN" train --data "$dir" --config "$CONFIG" "${start[@]}" --out "$dir/model.safetensors" --no-checkpoint --quiet | tail -1
CLOCK=${CLOCK:-target}
sfx=; [ "$CLOCK" = target ] || sfx=-$CLOCK
run() {  # run OUTPUT.json MODEL DATA
  [ -s "$dir/$1" ] || "$BIN" eval --model "$2" --data "$3" --target-clock "$CLOCK" --json > "$dir/$1.tmp"
  [ -s "$dir/$1" ] || mv "$dir/$1.tmp" "$dir/$1"
}
for m in new shipped; do
  model="$dir/model.safetensors"; [ $m = shipped ] && model=$SHIPPED
  run "$m-heldout$sfx.json" "$model" "$dir/heldout"
  run "$m-classes$sfx.json" "$model" builtin:seated:2:7
  run "$m-classes-unseen$sfx.json" "$model" builtin:seated:2:7:unseen
done
/usr/bin/python3 - "$dir" "$ROOT/models" "${LISTING:-$ROOT/../shared/data/mocap/cmu_motion_listing.csv}" "$sfx" <<'PY'
import collections, json, sys
fold, models, listing, sfx = sys.argv[1:5]
sys.path.insert(0, models)
from by_motion import clip_motion, listing_descriptions
desc = listing_descriptions(listing)
def load(f): return json.load(open("%s/%s" % (fold, f.replace(".json", sfx + ".json"))))
def kind(op): return {"H": "held-out (H)", "W": "wide (W)", "S": "strategy (S)", "C": "creator (C)"}[op[0]]
def table(title, key, files):
    rows = collections.defaultdict(lambda: collections.defaultdict(lambda: [0, 0.0, 0.0, 0.0]))
    for m, f in files:
        for c in load(f)["per_clip"]:
            r = rows[key(c)][m]
            r[0] += c["frames"]; r[1] += c["mpjpe_cm"] * c["frames"]
            r[2] += c["mpjpe_root_relative_cm"] * c["frames"]; r[3] += c["hand_error_cm"] * c["frames"]
    print("\n%s (MPJPE / pelvis-relative MPJPE / hands, cm; frame-weighted)" % title)
    print("%-24s %7s | %-20s | %-20s" % ("", "frames", "shipped", "new"))
    tot = collections.defaultdict(lambda: [0, 0.0, 0.0, 0.0])
    for k, r in sorted(rows.items(), key=lambda x: -x[1]["shipped"][0]):
        cells = []
        for m in ("shipped", "new"):
            a = r[m]; cells.append("%6.2f %6.2f %6.2f" % (a[1] / a[0], a[2] / a[0], a[3] / a[0]))
            for i in range(4): tot[m][i] += a[i]
        print("%-24s %7d | %s | %s" % (k, r["shipped"][0], cells[0], cells[1]))
    print("%-24s %7d | %s | %s" % ("all", tot["shipped"][0], *["%6.2f %6.2f %6.2f" % (
        tot[m][1] / tot[m][0], tot[m][2] / tot[m][0], tot[m][3] / tot[m][0]) for m in ("shipped", "new")]))
held = [("shipped", "shipped-heldout.json"), ("new", "new-heldout.json")]
table("held-out people's real motions, by motion family", lambda c: clip_motion(c["name"], c["label"], desc), held)
table("held-out people's real motions, by operator kind", lambda c: kind(c["operator"]), held)
table("the paper's classes, default operators (creators and H1-H6)", lambda c: kind(c["operator"]),
      [("shipped", "shipped-classes.json"), ("new", "new-classes.json")])
table("the paper's classes, operators unlike the creators", lambda c: kind(c["operator"]),
      [("shipped", "shipped-classes-unseen.json"), ("new", "new-classes-unseen.json")])
PY
