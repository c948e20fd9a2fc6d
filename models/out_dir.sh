# Sourced by models/cross_subject.sh, models/cross_dataset.sh and models/seated_strangers.sh.
# A fold's model is trained once:
# claim_out_dir SCRIPT OUT STAMP makes OUT and records STAMP (what it is made with) in it; an OUT
# made with another STAMP is refused (exit 2), not reused.
claim_out_dir() {
  local script=$1 out=$2 stamp=$3
  mkdir -p "$out"
  if [ -f "$out/made-with" ] && [ "$(cat "$out/made-with")" != "$stamp" ]; then
    echo "$script: $out was made with $(cat "$out/made-with"); this run is $stamp: use another OUT_DIR" >&2
    exit 2
  fi
  echo "$stamp" > "$out/made-with"
}

# held_out_fold DIR DATA HELD [split_by_subject.py options]: DIR as a copy of DATA's dataset.json
# split by person (split_by_subject.py --heldout HELD), and DIR/heldout/ holding only its held-out
# clips; both share DATA's clip files through links.
held_out_fold() {
  local dir=$1 data=$2 held=$3 d
  shift 3
  mkdir -p "$dir/heldout"
  for d in "$dir" "$dir/heldout"; do
    ln -sfn "$(realpath "$data/inputs")" "$d/inputs"
    ln -sfn "$(realpath "$data/targets")" "$d/targets"
  done
  cp "$data/dataset.json" "$dir/dataset.json"
  /usr/bin/python3 "$(dirname "${BASH_SOURCE[0]}")/split_by_subject.py" "$dir" --heldout "$held" "$@"
  /usr/bin/python3 - "$dir" <<'PY'
import json, sys
d = json.load(open(sys.argv[1] + "/dataset.json"))
d["clips"] = [e for e in d["clips"] if e["group"] == "heldout"]
json.dump(d, open(sys.argv[1] + "/heldout/dataset.json", "w"), indent=1)
PY
}
