#!/usr/bin/env bash
# Seated strangers after a calibration (issue 14, item 3; docs/results.md, "Calibrated"): for each
# operator unlike the creators, a calibration session of their own (the paper's 11 classes, N clips
# each, a seed no evaluation uses), `intentbody adapt` on it, then the model with and without the
# adaptation on that operator's other clips:
#   builtin:seated:2:7:OP   the paper's classes (the clips seated_strangers.sh evaluates)
#   FOLD/heldout, OP only   real capture of people no model trained on (seated_strangers.sh's fold)
# CLOCK=operator scores against the target on each operator's clock (eval --target-clock, docs/metrics.md).
# FIT=inputs|readouts|both: what `adapt --fit` fits (default: adapt's own, both); STEPS=N: `adapt
# --adapter-steps`; SMOOTHING=S: `eval --smoothing` (default: eval's own, the mode's).
# Usage: [MOCAP=DIR] models/calibrated_strangers.sh [BUILD_DIR] [FOLD_DIR] [OUT_DIR] [OPERATORS] [N]
# FOLD_DIR: a fold folder of models/seated_strangers.sh (its heldout/ is used; missing: classes only).
# MOCAP (optional): a BVH folder of people other than FOLD's held-out ones (e.g. links to the CMU
# folders of ../shared/data/mocap); the session is then the 11 classes once plus in-place pieces of
# MOCAP, spread over its list, up to 120 s of input in all (a two-minute calibration).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BIN=${1:-build}/tools/intentbody
FOLD=${2:-/tmp/intentbody-seated-strangers/fold-bd-bk-dg-mm-tr}
OUT=${3:-/tmp/intentbody-calibrated}
OPS=${4:-H1,H2,H3,H4,H5,H6,W1,W2,W3,W4,W5,W6,S1,S2,S3}
N=${5:-2}
MODEL=${MODEL:-$ROOT/models/seated-intent.safetensors}
CLOCK=${CLOCK:-target}
mkdir -p "$OUT"
for op in ${OPS//,/ }; do
  s="$OUT/session-$op"
  if [ ! -f "$s/dataset.json" ] && [ -z "${MOCAP:-}" ]; then
    "$BIN" synth --out "$s" --mode seated --mocap none --builtin "$N" --operators "$op" --seed 11 > /dev/null
  elif [ ! -f "$s/dataset.json" ]; then
    "$BIN" synth --out "$s" --mode seated --mocap "$MOCAP" --in-place 0.5 --augment 0 --splices 0 --builtin 1 \
      --operators "$op" --seed 11 > /dev/null
    /usr/bin/python3 - "$s" <<'PY'
import json, sys
d = json.load(open(sys.argv[1] + "/dataset.json"))
def seconds(c):
    rows = [l for l in open(sys.argv[1] + "/" + c["input"]) if l[:1].isdigit()]
    return float(rows[-1].split(",")[0]) - float(rows[0].split(",")[0])
keep = [c for c in d["clips"] if c["label"] != "mocap"]
total = sum(seconds(c) for c in keep)
pieces = [c for c in d["clips"] if c["label"] == "mocap"]
for k in range(len(pieces)):  # evenly spread over the list: 0, n/2, n/4, 3n/4, ...
    c = pieces[int((k * 0.6180339887 % 1.0) * len(pieces))]
    if c in keep: continue
    if total + seconds(c) > 120.0: break
    keep.append(c); total += seconds(c)
d["clips"] = keep
json.dump(d, open(sys.argv[1] + "/dataset.json", "w"), indent=1)
print("session %s: %d clips, %.0f s" % (sys.argv[1], len(keep), total))
PY
  fi
  [ -f "$OUT/$op.adapt.json" ] || { "$BIN" adapt --model "$MODEL" --data "$s" ${FIT:+--fit "$FIT"} ${STEPS:+--adapter-steps "$STEPS"} --out "$OUT/$op.adapt.safetensors" --json > "$OUT/$op.adapt.json" || true; }
  if [ -f "$FOLD/heldout/dataset.json" ] && [ ! -f "$OUT/real-$op/dataset.json" ]; then
    mkdir -p "$OUT/real-$op"
    ln -sfn "$(realpath "$FOLD/heldout/inputs")" "$OUT/real-$op/inputs"
    ln -sfn "$(realpath "$FOLD/heldout/targets")" "$OUT/real-$op/targets"
    /usr/bin/python3 -c "
import json, sys
d = json.load(open(sys.argv[1])); d['clips'] = [c for c in d['clips'] if c['operator'] == sys.argv[2]]
json.dump(d, open(sys.argv[3], 'w'), indent=1)" "$FOLD/heldout/dataset.json" "$op" "$OUT/real-$op/dataset.json"
  fi
  for data in classes real; do
    spec=builtin:seated:2:7:$op; [ $data = real ] && spec=$OUT/real-$op
    [ $data = real ] && [ ! -f "$spec/dataset.json" ] && continue
    [ -s "$OUT/$op-$data-base.json" ] || "$BIN" eval --model "$MODEL" --data "$spec" --target-clock "$CLOCK" ${SMOOTHING:+--smoothing "$SMOOTHING"} --json > "$OUT/$op-$data-base.json"
    if [ -f "$OUT/$op.adapt.safetensors" ] && [ ! -s "$OUT/$op-$data-adapted.json" ]; then
      "$BIN" eval --model "$MODEL" --adaptation "$OUT/$op.adapt.safetensors" --data "$spec" --target-clock "$CLOCK" ${SMOOTHING:+--smoothing "$SMOOTHING"} --json > "$OUT/$op-$data-adapted.json"
    fi
  done
done
/usr/bin/python3 - "$OUT" "$OPS" <<'PY'
import json, os, sys
out, ops = sys.argv[1], sys.argv[2].split(",")
def mean(f, key):
    if not os.path.exists(f): return None
    c = json.load(open(f))["per_clip"]; n = sum(x["frames"] for x in c)
    return sum(x[key] * x["frames"] for x in c) / n, n
print("%-4s %9s %6s %5s | %-23s | %-23s" % ("op", "accepted", "fit s", "check", "classes MPJPE base -> cal", "real capture base -> cal"))
tot = {}
for op in ops:
    a = json.load(open("%s/%s.adapt.json" % (out, op)))
    cells = []
    for data in ("classes", "real"):
        b = mean("%s/%s-%s-base.json" % (out, op, data), "mpjpe_cm")
        c = mean("%s/%s-%s-adapted.json" % (out, op, data), "mpjpe_cm") if a["accepted"] else b
        if not b: cells.append("-"); continue
        cells.append("%6.2f -> %6.2f" % (b[0], c[0]))
        k = (op[0], data); t = tot.setdefault(k, [0, 0.0, 0.0]); t[0] += b[1]; t[1] += b[0] * b[1]; t[2] += c[0] * b[1]
    print("%-4s %9s %6.2f %5.2f | %-23s | %-23s" % (op, a["accepted"], a["seconds"], a["adapted_check_mpjpe_cm"], cells[0], cells[1]))
for (kind, data), t in sorted(tot.items()):
    print("%s operators, %-7s: %6.2f -> %6.2f cm (%d frames)" % (kind, data, t[1] / t[0], t[2] / t[0], t[0]))
PY
