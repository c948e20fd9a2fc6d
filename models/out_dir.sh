# Sourced by models/cross_subject.sh and models/cross_dataset.sh. A fold's model is trained once:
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
