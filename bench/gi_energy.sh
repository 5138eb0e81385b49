#!/usr/bin/env bash
# ReSTIR GI's energy at 1920x1080 (issue 16: unbiased within 1 %, biased within 3 % of the path
# tracer): CornellBox with --lambert, R accumulated frames per mode (a still camera, jittered),
# and the image means of restir-gi (biased, unbiased) and of direct lighting alone against the
# path tracer's, from `restir compare`. The indirect share of the error follows:
# (mean_gi - mean_path) / (mean_path - mean_direct).
#   usage: bench/gi_energy.sh [--frames R] [--size WxH] [--seed S] [--gi-args "OPTIONS"] [--bin .gpu/restir-headless]
#                             [--out DIR]
#   --gi-args: more restir options for both ReSTIR GI runs (e.g. "--gi-boiling-filter 0.2").
#   env SHARED: the folder holding scenes/ (default .gpu/shared).
set -euo pipefail
FRAMES=512
SEED=0
GI_ARGS=
SIZE=1920x1080
BIN=.gpu/restir-headless
OUT=${OUT:-out/gi_energy}
SHARED=${SHARED:-.gpu/shared}
while [ $# -gt 0 ]; do
  case $1 in
    --frames) FRAMES=$2; shift 2 ;;
    --size) SIZE=$2; shift 2 ;;
    --seed) SEED=$2; shift 2 ;;
    --gi-args) GI_ARGS=$2; shift 2 ;;
    --bin) BIN=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    -h|--help) sed -n 2,10p "$0"; exit 0 ;;
    *) echo "gi_energy: unknown option $1" >&2; exit 2 ;;
  esac
done
[[ $SIZE =~ ^([0-9]+)x([0-9]+)$ ]] || { echo "gi_energy: --size: expected WxH" >&2; exit 2; }
W=${BASH_REMATCH[1]} H=${BASH_REMATCH[2]}
S=$SHARED/scenes/CornellBox/glTF/cornellBox.gltf
[ -f "$S" ] || { echo "gi_energy: no CornellBox under $SHARED/scenes" >&2; exit 2; }
mkdir -p "$OUT"
run() {  # name, restir render arguments
  "$BIN" render --scene "$S" --width "$W" --height "$H" --lambert --jitter --accumulate --frames "$FRAMES" --seed "$SEED" --quiet \
    --out "$OUT/$1.exr" "${@:2}" > "$OUT/$1.log" 2>&1 || { echo "gi_energy: $1 failed (see $OUT/$1.log)" >&2; exit 1; }
}
run path --indirect path
read -r -a EXTRA <<< "$GI_ARGS"
run gi_biased --indirect restir-gi --gi-bias biased "${EXTRA[@]}"
run gi_unbiased --indirect restir-gi --gi-bias unbiased "${EXTRA[@]}"
run direct --indirect off
mean() { "$BIN" compare "$OUT/$1.exr" "$OUT/path.exr" | awk '/^mean:/{print $2, $3}'; }
read -r direct path < <(mean direct)
for m in gi_biased gi_unbiased; do
  read -r gi _ < <(mean $m)
  python3 -c "import sys; g, p, d = map(float, sys.argv[2:]); print(f'{sys.argv[1]}: image mean {g:.6f}, path {p:.6f}, direct {d:.6f}; indirect ratio {(g - d) / (p - d):.4f}')" \
    "$m" "$gi" "$path" "$direct"
done
rm -f "$OUT"/*.exr
