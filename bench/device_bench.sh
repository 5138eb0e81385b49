#!/usr/bin/env bash
# The GPU benchmark suite, run on the device machine by the `device` tool (see
# docs/performance.md): unpacks the carried Vulkan loader, lists devices, runs `restir bench`
# per configuration, writes JSON and logs under $OUT, and prints a short table last.
#   usage: bench/device_bench.sh [RESTIR_BINARY]    (default build/restir)
set -uo pipefail
BIN=${1:-build/restir}
OUT=${OUT:-out/device}
mkdir -p "$OUT"
if ! ldconfig -p | grep -q libvulkan.so.1; then
  for f in .gl/*.deb; do dpkg -x "$f" /; done
  ldconfig
fi
if [ -f /usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json ]; then
  export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
fi
# At most 8 files come back from the device: one log, one GPU line, one JSON per run.
LOG="$OUT/bench.log"
mkdir -p "$OUT/runs"
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader > "$OUT/gpu.txt" 2>&1 || true
"$BIN" devices 2>&1 | tee -a "$LOG"

FRAMES=${FRAMES:-200}
SIZE=${SIZE:---width 1920 --height 1080}
run() {  # name, then restir bench arguments
  local name=$1; shift
  echo "== $name: $*" >> "$LOG"
  "$BIN" bench --frames "$FRAMES" --warmup 20 --json "$OUT/runs/$name.json" "$@" >> "$LOG" 2>&1
  echo "$name rc=$?" >> "$LOG"
}
# Configurations: RUNS selects suites, space-separated (gbuffer direct denoise indirect, or all).
RUNS=${RUNS:-all}
want() { [ "$RUNS" = all ] || [[ " $RUNS " == *" $1 "* ]]; }
if want gbuffer; then
  run gbuffer_default --scene builtin:default $SIZE --direct preview --indirect off
  run gbuffer_ml_1m --scene builtin:many-lights --lights 1000000 $SIZE --direct preview --indirect off
  run gbuffer_ml_3p4m --scene builtin:many-lights --lights 3400000 $SIZE --direct preview --indirect off
fi
if want direct; then
  run restir_default --scene builtin:default $SIZE --indirect off
  run restir_default_unbiased --scene builtin:default $SIZE --bias unbiased --indirect off
  run restir_default_notiles --scene builtin:default $SIZE --indirect off --light-tiles off
  run restir_ml_1000000_notiles --scene builtin:many-lights --lights 1000000 $SIZE --indirect off --light-tiles off
  for n in 1000 100000 1000000 3400000; do
    run restir_ml_$n --scene builtin:many-lights --lights $n $SIZE --indirect off
  done
fi
if want denoise; then
  run denoise_none_default --scene builtin:default $SIZE --denoise none
  run denoise_bilateral_default --scene builtin:default $SIZE --denoise bilateral
  run denoise_svgf_default --scene builtin:default $SIZE --denoise svgf
  # builtin:default's sphere orbits: --accumulate runs the reprojected accumulation every frame.
  run accumulate_default --scene builtin:default $SIZE --accumulate
fi
if want indirect; then
  # --bounces counts reflections with direct lighting included: 1 = no indirect pass (baseline).
  for b in 1 3 6; do
    run indirect_default_b$b --scene builtin:default $SIZE --bounces $b
    run indirect_ml_1m_b$b --scene builtin:many-lights --lights 1000000 $SIZE --bounces $b
  done
  # Reference mode: each measured frame is one dispatch of meta.reference_batch samples per pixel.
  run reference_default --scene builtin:default $SIZE --mode reference --bounces 6
fi

python3 - "$OUT" <<'PY'
import json, os, sys
out = sys.argv[1]
print(f"GPU: {open(os.path.join(out, 'gpu.txt')).read().strip()}")
passes = ['tlas', 'gbuffer', 'presample', 'initial', 'temporal', 'spatial', 'shade', 'indirect', 'denoise', 'svgf', 'reference']
print(f"{'run':24s} {'triangles':>9s} {'lights':>8s} {'BLAS':>7s} " + ' '.join(f"{p:>8s}" for p in passes) + f" {'total':>8s}")
runs = os.path.join(out, 'runs')
results = {}
for name in sorted(f[:-5] for f in os.listdir(runs) if f.endswith('.json')):
    d = json.load(open(os.path.join(runs, name + '.json')))
    results[name] = d
    m, p = d['meta'], d['passes']
    med = lambda k: p[k]['median_ms'] if k in p and p[k]['median_ms'] is not None else float('nan')
    lights = m['emissive_triangles'] + m['punctual_lights']
    print(f"{name:24s} {m['triangles']:>9d} {lights:>8d} {m['blas_build_ms']:>7.2f} " + ' '.join(f"{med(p):>8.4f}" for p in passes) + f" {d['total_median_ms']:>8.4f}")
for name, d in results.items():
    if 'reference' in d['passes'] and d['passes']['reference']['median_ms']:
        m = d['meta']
        spp_per_s = m['reference_batch'] / (d['passes']['reference']['median_ms'] / 1000.0)
        print(f"{name}: {spp_per_s:.1f} samples per pixel per second at {m['width']}x{m['height']} "
              f"({spp_per_s * m['width'] * m['height'] / 1e6:.1f} M paths/s)")
print(''.join(l for l in open(os.path.join(out, 'bench.log')) if ' rc=' in l))
# One file back instead of one per run (the device tool returns at most 8 files).
json.dump(results, open(os.path.join(out, 'results.json'), 'w'), indent=1)
for f in os.listdir(runs):
    os.remove(os.path.join(runs, f))
os.rmdir(runs)
PY
