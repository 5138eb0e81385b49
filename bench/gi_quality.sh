#!/usr/bin/env bash
# ReSTIR GI against the path tracer (issue 16): for CornellBox and builtin:default, the GPU time
# of the indirect component (`restir bench`: the path tracer's "indirect" scope against the sum
# of "gi-initial", "gi-temporal", "gi-spatial" and "gi-shade") and its one-frame relMSE, still
# and moving camera, against an accumulated path-tracer reference (the GPU test
# RestirGiQuality.DISABLED_IndirectRelMseAgainstPathTracer, which also measures SVGF on each
# input); then the relMSE ratio at equal time, relMSE_path x (t_path / t_gi) / relMSE_gi (path
# tracing's relMSE falls as 1 / time). Each error is the mean over --seeds runs with different
# random streams: one 1080p frame's relMSE is often one firefly's. docs/quality.md has the numbers.
#
#   usage: bench/gi_quality.sh [--size WxH] [--ref-frames R] [--warmup W] [--scenes cornell,default,ml1m]
#                              [--gi-bias biased|unbiased] [--gi-disocclusion-neighbors K]
#                              [--gi-spatial-radius PX] [--gi-boiling-filter S] [--seeds N] [--bin build/restir]
#                              [--tests build/tests/restir_gpu_tests] [--out DIR]
#   defaults: 1920x1080, 128 reference frames, frame 31 measured (32 frames of history), 4 seeds,
#   cornell and default (ml1m: builtin:many-lights with 1M lights, when named).
#   On lavapipe: --size 256x144 and --seeds 1 (a few minutes a scene). env SHARED: the folder holding scenes/.
set -euo pipefail
SIZE=1920x1080
REF=128
WARMUP=32
SCENES=cornell,default
GI_BIAS=  # empty: the renderer's default
GI_DISOCCLUSION=  # empty: the renderer's default
GI_RADIUS=  # empty: the renderer's default
GI_BOILING=  # empty: the renderer's default
SEEDS=4
BIN=build/restir
TESTS=build/tests/restir_gpu_tests
OUT=out/gi_quality
SHARED=${SHARED:-${RESTIR_SHARED_DIR:-../shared}}
die() { echo "gi_quality: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case $1 in
    --size) SIZE=$2; shift 2 ;;
    --ref-frames) REF=$2; shift 2 ;;
    --warmup) WARMUP=$2; shift 2 ;;
    --scenes) SCENES=$2; shift 2 ;;
    --gi-bias) GI_BIAS=$2; shift 2 ;;
    --gi-disocclusion-neighbors) GI_DISOCCLUSION=$2; shift 2 ;;
    --gi-spatial-radius) GI_RADIUS=$2; shift 2 ;;
    --gi-boiling-filter) GI_BOILING=$2; shift 2 ;;
    --seeds) SEEDS=$2; shift 2 ;;
    --bin) BIN=$2; shift 2 ;;
    --tests) TESTS=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    -h|--help) sed -n 2,17p "$0"; exit 0 ;;
    *) die "unknown option $1" ;;
  esac
done
[[ $SIZE =~ ^([0-9]+)x([0-9]+)$ ]] || die "--size: expected WxH, got '$SIZE'"
W=${BASH_REMATCH[1]} H=${BASH_REMATCH[2]}
[ -x "$BIN" ] || die "no restir binary at $BIN"
[ -x "$TESTS" ] || die "no GPU test binary at $TESTS"
mkdir -p "$OUT"

scene_args() {  # sets SCENE_ARGS, the bench's scene options
  case $1 in
    cornell) SCENE_ARGS=(--scene "$SHARED/scenes/CornellBox/glTF/cornellBox.gltf") ;;
    default) SCENE_ARGS=(--scene builtin:default) ;;
    ml1m) SCENE_ARGS=(--scene builtin:many-lights --lights 1000000) ;;
    *) die "unknown scene $1 (cornell, default, ml1m)" ;;
  esac
}

# Timings: 100 measured frames after 20 of warm-up, per mode.
IFS=, read -r -a LIST <<< "$SCENES"
for s in "${LIST[@]}"; do
  for mode in path restir-gi; do
    bias=()
    [ "$mode" = restir-gi ] && [ -n "$GI_BIAS" ] && bias=(--gi-bias "$GI_BIAS")
    [ "$mode" = restir-gi ] && [ -n "$GI_DISOCCLUSION" ] && bias+=(--gi-disocclusion-neighbors "$GI_DISOCCLUSION")
    [ "$mode" = restir-gi ] && [ -n "$GI_RADIUS" ] && bias+=(--gi-spatial-radius "$GI_RADIUS")
    [ "$mode" = restir-gi ] && [ -n "$GI_BOILING" ] && bias+=(--gi-boiling-filter "$GI_BOILING")
    scene_args "$s"
    "$BIN" bench "${SCENE_ARGS[@]}" --width "$W" --height "$H" --indirect "$mode" "${bias[@]}" --frames 100 --warmup 20 \
      --json "$OUT/bench_${s}_${mode}.json" > "$OUT/bench_${s}_${mode}.log" 2>&1 || die "bench $s $mode failed (see $OUT)"
  done
done

# Quality: the GPU test prints one "gi-quality" line per scene and camera.
[ -n "$GI_BIAS" ] && export RESTIR_GI_QUALITY_BIAS="$GI_BIAS"
[ -n "$GI_DISOCCLUSION" ] && export RESTIR_GI_QUALITY_DISOCCLUSION="$GI_DISOCCLUSION"
[ -n "$GI_RADIUS" ] && export RESTIR_GI_QUALITY_RADIUS="$GI_RADIUS"
[ -n "$GI_BOILING" ] && export RESTIR_GI_QUALITY_BOILING="$GI_BOILING"
export RESTIR_GI_QUALITY_SEEDS="$SEEDS"
RESTIR_SHARED_DIR="$SHARED" RESTIR_GI_QUALITY_SIZE="$SIZE" RESTIR_GI_QUALITY_REF="$REF" RESTIR_GI_QUALITY_WARMUP="$WARMUP" \
  RESTIR_GI_QUALITY_SCENES="$SCENES" "$TESTS" --gtest_also_run_disabled_tests \
  --gtest_filter='RestirGiQuality.DISABLED_IndirectRelMseAgainstPathTracer' > "$OUT/quality.log" 2>&1 ||
  die "the quality measurement failed (see $OUT/quality.log)"
grep '^gi-quality' "$OUT/quality.log" | tee "$OUT/quality.txt"

python3 - "$OUT" "$SCENES" <<'PY'
import json, re, sys
out, scenes = sys.argv[1], sys.argv[2].split(",")
quality = open(f"{out}/quality.txt").read().splitlines()
print(f"{'scene':8} {'camera':7} {'t_path ms':>9} {'t_gi ms':>8} {'relMSE path':>11} {'relMSE gi':>10} {'ratio':>6} {'equal-time':>10}")
for s in scenes:
    def ms(mode, names):
        passes = json.load(open(f"{out}/bench_{s}_{mode}.json"))["passes"]
        return sum(passes[n]["median_ms"] for n in names if n in passes)
    tp = ms("path", ["indirect"])
    tg = ms("restir-gi", ["gi-initial", "gi-temporal", "gi-spatial", "gi-shade"])
    for line in quality:
        m = re.match(rf"gi-quality {s} (\w+) .*indirect relMSE path ([0-9.e+-]+), restir-gi ([0-9.e+-]+)", line)
        if not m:
            continue
        rp, rg = float(m.group(2)), float(m.group(3))
        print(f"{s:8} {m.group(1):7} {tp:9.3f} {tg:8.3f} {rp:11.4g} {rg:10.4g} {rp / rg:6.2f} {rp * tp / tg / rg:10.2f}")
PY
