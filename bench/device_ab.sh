#!/usr/bin/env bash
# A/B GPU timing of two restir binaries in one run on the device machine (docs/performance.md):
# each configuration is benchmarked with A, then B, then A again (the A runs bracket B, so drift
# of the card's clocks shows), per-pass medians of FRAMES frames. Prints a table last.
#   usage: bench/device_ab.sh BINARY_A BINARY_B [CONFIGS]
#   CONFIGS: space-separated names below (default: all); FRAMES (default 200), SIZE.
set -uo pipefail
A=$1
B=$2
WANT=${3:-all}
OUT=${OUT:-out/device-ab}
mkdir -p "$OUT/runs"
. "$(dirname "$0")/device_env.sh"
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader > "$OUT/gpu.txt" 2>&1 || true
FRAMES=${FRAMES:-200}
SIZE=${SIZE:---width 1920 --height 1080}
LOG="$OUT/ab.log"
declare -A CONFIG=(
  [default]="--scene builtin:default --indirect on"
  [default_svgf]="--scene builtin:default --indirect on --denoise svgf"
  [default_direct]="--scene builtin:default --indirect off"
  [ml_1m]="--scene builtin:many-lights --lights 1000000 --indirect on"
  [ml_1m_direct]="--scene builtin:many-lights --lights 1000000 --indirect off"
  [default_gi]="--scene builtin:default --indirect restir-gi --gi-bias biased --denoise svgf"
  [cornell_gi]="--scene ${SHARED:-../shared}/scenes/CornellBox/glTF/cornellBox.gltf --indirect restir-gi --gi-bias biased"
  [cornell_path]="--scene ${SHARED:-../shared}/scenes/CornellBox/glTF/cornellBox.gltf --indirect path"
)
# The default set; default_gi, cornell_gi and cornell_path (ReSTIR GI against the path tracer,
# CornellBox from $SHARED/scenes) run when named.
for name in default default_svgf default_direct ml_1m ml_1m_direct default_gi cornell_gi cornell_path; do
  case $name in default_gi|cornell_*) [[ " $WANT " == *" $name "* ]] || continue ;; esac
  [ "$WANT" = all ] || [[ " $WANT " == *" $name "* ]] || continue
  for run in A1 B A2; do
    bin=$A; [ "$run" = B ] && bin=$B
    echo "== $name $run: $bin bench ${CONFIG[$name]}" >> "$LOG"
    "$bin" bench --frames "$FRAMES" --warmup 20 --quiet --json "$OUT/runs/${name}_$run.json" $SIZE ${CONFIG[$name]} >> "$LOG" 2>&1
    echo "$name $run rc=$?" >> "$LOG"
  done
done
python3 - "$OUT" <<'PY'
import json, os, sys
out = sys.argv[1]
print(f"GPU: {open(os.path.join(out, 'gpu.txt')).read().strip()}")
runs = os.path.join(out, 'runs')
res = {f[:-5]: json.load(open(os.path.join(runs, f))) for f in os.listdir(runs) if f.endswith('.json')}
names = sorted({k.rsplit('_', 1)[0] for k in res})
for n in names:
    a1, b, a2 = (res.get(f'{n}_{r}') for r in ('A1', 'B', 'A2'))
    if not (a1 and b and a2):
        print(n, 'incomplete'); continue
    passes = [p for p in a1['passes'] if a1['passes'][p]['median_ms'] is not None]
    print(f"{n}: pass  A1 / B / A2 median ms")
    for p in passes + ['total']:
        get = lambda d: d['total_median_ms'] if p == 'total' else (d['passes'].get(p, {}).get('median_ms') or float('nan'))
        print(f"  {p:12s} {get(a1):8.3f} {get(b):8.3f} {get(a2):8.3f}   B/A {get(b) / ((get(a1) + get(a2)) / 2):6.3f}")
json.dump(res, open(os.path.join(out, 'ab.json'), 'w'), indent=1)
for f in os.listdir(runs): os.remove(os.path.join(runs, f))
os.rmdir(runs)
PY
