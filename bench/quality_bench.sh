#!/usr/bin/env bash
# Quality benchmark of the direct-lighting estimators (issue 12): for each scene and estimator,
# the relMSE of one frame against a converged reference (still camera after a warm-up, and frame
# N of an orbiting camera against a reference of frame N), what that error is made of (the worst
# 1 % of pixels' share, the 99th percentile and the worst pixel, from `restir compare --json`),
# the estimator's GPU ms (the medians of its direct-lighting passes from `--stats`) and the
# efficiency 1 / (relMSE x ms) relative to RIS and to the best single-sample estimator.
# Writes one JSON per run under WORK, results.json, table.md and heat maps under OUT, and prints
# a short table last (tools/quality_table.py). docs/quality.md has the results.
#
#   usage: bench/quality_bench.sh [options]
#     --bin PATH          restir binary (default build/restir-headless, else build/restir)
#     --out DIR           results: results.json, table.md, heat maps, log (default out/quality_bench)
#     --work DIR          images and per-run JSON (default OUT/work; keep it off OUT on the
#                         device machine, which returns few files)
#     --size WxH          resolution (default 1920x1080)
#     --lavapipe          preset for CPU Vulkan: 320x180, 32 warm-up frames, moving frame 31,
#                         256-frame / 256-spp references, each run under nice
#     --scenes LIST       comma-separated subset of ml10k ml1m ml3m default mlroom small (default: all but
#                         ml3m, which is issue 13's DI budget scene)
#     --estimators LIST   comma-separated subset (default all): uniform, power, ris,
#                         restir-{temporal,spatial,spatiotemporal}-{biased,unbiased},
#                         restir-spatiotemporal-biased-fv (with --final-visibility-reuse),
#                         restir-spatiotemporal-biased-boil (with --boiling-filter 0.2),
#                         restir-{spatiotemporal,temporal}-biased-ts8 (with --temporal-search 8),
#                         restir-spatiotemporal-biased-feedback (with --spatial-feedback),
#                         restir-spatiotemporal-biased-nc05 / -nc1 (--neighbor-confidence 0.5 / 1),
#                         restir-spatiotemporal-biased-r4 / -r8 / -r16 / -r32 (--spatial-radius 4 /
#                         8 / 16 / 32 pixels, at any size: the default is 4 px at 1920 wide, scaled
#                         with the width, at least 2 px; -r4 is it at 1080p),
#                         restir-spatiotemporal-biased-novis (--visibility-reuse off: no initial
#                         shadow ray), restir-spatiotemporal-biased-novis-fv (and final-visibility reuse)
#     --warmup W          still camera: frames rendered, the last one measured (default 64)
#     --moving-frame N    moving camera: the frame of --camera-path orbit measured (default 63)
#     --ref-frames R      accumulated-RIS references: frames (default 1024)
#     --ref-spp S         path-traced references: samples per pixel (default 1024)
#     --heatmaps LIST     estimators whose still-camera heat maps are written (default
#                         ris,restir-temporal-biased,restir-spatiotemporal-biased)
#     --reference K       ris (accumulated RIS, default) or path (the path tracer)
#     --nice N            run every render at this niceness (default 0; --lavapipe: 10)
#     --pack              put the heat maps into OUT/heatmaps.tar (the device tool returns at
#                         most 8 files: then OUT holds 6)
#   env: SHARED (default ../shared; RESTIR_SHARED_DIR if set): the folder holding scenes/;
#        scenes whose files are absent are skipped with a message.
#
# Every estimator runs with --indirect off (direct lighting only) at pixel centres (no --jitter)
# and its other settings at their defaults. On the device machine a command may run 10 minutes:
# run a few scenes per call (--scenes) with --work outside $OUT and --pack.
#
# References. By default an accumulated RIS reference (`--direct ris --accumulate --frames R`
# with `--freeze-frame F`: every frame shows frame F, its camera and animation time, so the
# running mean converges to frame F's image even in builtin:default, whose sphere orbits). Like
# the estimators it samples pixel centres, so the comparison measures light-sampling error only.
# `--reference path` uses the path tracer instead (`--mode reference --bounces 1 --spp S
# --frames F+1`: unbiased NEE + BRDF MIS), which integrates each pixel's area: its relMSE then
# also holds the estimator-independent difference between a pixel's centre and its area (edges,
# visible emitters, textures). Each reference's own error is measured against one of half the
# frames or samples, the first half of the same random streams, so relMSE(half, full) estimates
# the full reference's error (half - full = (half - other half) / 2).
set -euo pipefail

BIN=""
OUT=out/quality_bench
WORK=""
SIZE=1920x1080
SCENES=ml10k,ml1m,default,mlroom,small
ESTIMATORS=all
WARMUP=64
MOVING=63
REF_FRAMES=1024
REF_SPP=1024
HEATMAPS=ris,restir-temporal-biased,restir-spatiotemporal-biased
NICE=0
LAVAPIPE=0
REFERENCE=ris
PACK=0
SHARED=${SHARED:-${RESTIR_SHARED_DIR:-../shared}}

die() { echo "quality_bench: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case $1 in
    --bin) BIN=$2; shift 2 ;;
    --out) OUT=$2; shift 2 ;;
    --work) WORK=$2; shift 2 ;;
    --size) SIZE=$2; shift 2 ;;
    --lavapipe) LAVAPIPE=1; SIZE=320x180; WARMUP=32; MOVING=31; REF_FRAMES=256; REF_SPP=256; NICE=10; shift ;;
    --scenes) SCENES=$2; shift 2 ;;
    --estimators) ESTIMATORS=$2; shift 2 ;;
    --warmup) WARMUP=$2; shift 2 ;;
    --moving-frame) MOVING=$2; shift 2 ;;
    --ref-frames) REF_FRAMES=$2; shift 2 ;;
    --ref-spp) REF_SPP=$2; shift 2 ;;
    --heatmaps) HEATMAPS=$2; shift 2 ;;
    --nice) NICE=$2; shift 2 ;;
    --reference) REFERENCE=$2; shift 2 ;;
    --pack) PACK=1; shift ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option $1 (see --help)" ;;
  esac
done
[[ $SIZE =~ ^([0-9]+)x([0-9]+)$ ]] || die "--size $SIZE: expected WxH, e.g. 1920x1080"
WIDTH=${BASH_REMATCH[1]}; HEIGHT=${BASH_REMATCH[2]}
for n in WARMUP MOVING REF_FRAMES REF_SPP NICE; do
  [[ ${!n} =~ ^[0-9]+$ ]] || die "${n,,}: ${!n} is not a whole number"
done
[ "$WARMUP" -ge 1 ] || die "--warmup must be at least 1"
[ "$REFERENCE" = ris ] || [ "$REFERENCE" = path ] || die "--reference $REFERENCE: expected ris or path"
[ "$REF_FRAMES" -ge 2 ] && [ "$REF_SPP" -ge 2 ] || die "--ref-frames and --ref-spp must be at least 2"
if [ -z "$BIN" ]; then
  BIN=build/restir-headless
  [ -x "$BIN" ] || BIN=build/restir
fi
[ -x "$BIN" ] || die "--bin $BIN: not an executable"
WORK=${WORK:-$OUT/work}
mkdir -p "$OUT" "$WORK"
LOG="$OUT/quality_bench.log"
: > "$LOG"

# On the device machine: the carried Vulkan loader and NVIDIA's ICD (as bench/device_bench.sh).
if ! ldconfig -p 2>/dev/null | grep -q libvulkan.so.1 && compgen -G ".gl/*.deb" > /dev/null; then
  for f in .gl/*.deb; do dpkg -x "$f" /; done
  ldconfig
fi
if [ -f /usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json ]; then
  export VK_DRIVER_FILES=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
fi

# Scenes: id|display name|restir arguments
ALL_SCENES=(
  "ml10k|many-lights 10k|--scene builtin:many-lights --lights 10000"
  "ml1m|many-lights 1M|--scene builtin:many-lights --lights 1000000"
  "ml3m|many-lights 3.4M|--scene builtin:many-lights --lights 3400000"
  "default|builtin:default|--scene builtin:default"
  "mlroom|ManyLightsRoom|--scene $SHARED/scenes/AnalyticLightTests/ManyLightsRoom/ManyLightsRoom.gltf"
  "small|small-lights|--scene builtin:small-lights"
)
# Estimators: id|restir arguments (all with --indirect off: direct lighting only)
ALL_ESTIMATORS=(
  "uniform|--direct uniform"
  "power|--direct power"
  "ris|--direct ris"
  "restir-temporal-biased|--direct restir --reuse temporal --bias biased"
  "restir-temporal-unbiased|--direct restir --reuse temporal --bias unbiased"
  "restir-spatial-biased|--direct restir --reuse spatial --bias biased"
  "restir-spatial-unbiased|--direct restir --reuse spatial --bias unbiased"
  "restir-spatiotemporal-biased|--direct restir --reuse spatiotemporal --bias biased"
  "restir-spatiotemporal-unbiased|--direct restir --reuse spatiotemporal --bias unbiased"
  "restir-spatiotemporal-biased-fv|--direct restir --reuse spatiotemporal --bias biased --final-visibility-reuse"
  "restir-spatiotemporal-biased-boil|--direct restir --reuse spatiotemporal --bias biased --boiling-filter 0.2"
  "restir-spatiotemporal-biased-ts8|--direct restir --reuse spatiotemporal --bias biased --temporal-search 8"
  "restir-temporal-biased-ts8|--direct restir --reuse temporal --bias biased --temporal-search 8"
  "restir-spatiotemporal-biased-feedback|--direct restir --reuse spatiotemporal --bias biased --spatial-feedback"
  "restir-spatiotemporal-biased-nc05|--direct restir --reuse spatiotemporal --bias biased --neighbor-confidence 0.5"
  "restir-spatiotemporal-biased-nc1|--direct restir --reuse spatiotemporal --bias biased --neighbor-confidence 1"
  "restir-spatiotemporal-biased-r4|--direct restir --reuse spatiotemporal --bias biased --spatial-radius 4"
  "restir-spatiotemporal-biased-r8|--direct restir --reuse spatiotemporal --bias biased --spatial-radius 8"
  "restir-spatiotemporal-biased-r16|--direct restir --reuse spatiotemporal --bias biased --spatial-radius 16"
  "restir-spatiotemporal-biased-r32|--direct restir --reuse spatiotemporal --bias biased --spatial-radius 32"
  "restir-spatiotemporal-biased-novis|--direct restir --reuse spatiotemporal --bias biased --visibility-reuse off"
  "restir-spatiotemporal-biased-novis-fv|--direct restir --reuse spatiotemporal --bias biased --visibility-reuse off --final-visibility-reuse"
)
selected() {  # id, comma-separated list (or "all")
  [ "$2" = all ] || [[ ",$2," == *",$1,"* ]]
}
for e in ${ESTIMATORS//,/ }; do
  [ "$ESTIMATORS" = all ] && break
  printf '%s\n' "${ALL_ESTIMATORS[@]}" | grep -q "^$e|" || die "--estimators: unknown estimator $e"
done
for s in ${SCENES//,/ }; do
  printf '%s\n' "${ALL_SCENES[@]}" | grep -q "^$s|" || die "--scenes: unknown scene $s (known: ml10k ml1m ml3m default mlroom small)"
done
COMMON=(--width "$WIDTH" --height "$HEIGHT" --indirect off --quiet)

restir() {  # restir arguments; logged, niced, stops the benchmark on failure
  echo "+ $BIN $*" >> "$LOG"
  if ! nice -n "$NICE" "$BIN" "$@" >> "$LOG" 2>&1; then
    echo "quality_bench: failed: $BIN $* (see $LOG)" >&2
    exit 1
  fi
}

# The commit the binary names (`--version`, cmake/version.cmake), not this checkout's HEAD: the
# two differ where the binary was carried (the device machine) or built from uncommitted code.
COMMIT=$("$BIN" --version 2>/dev/null | sed -n 's/^restir //p')
cat > "$OUT/config.json" <<EOF
{"binary": "$BIN", "width": $WIDTH, "height": $HEIGHT, "warmup_frames": $WARMUP, "moving_frame": $MOVING,
 "ref_frames": $REF_FRAMES, "ref_spp": $REF_SPP, "reference": "$REFERENCE", "lavapipe_preset": $LAVAPIPE,
 "estimators": [$(printf '"%s",' "${ALL_ESTIMATORS[@]%%|*}" | sed 's/,$//')],
 "commit": "${COMMIT:-unknown}", "date": "$(date -u +%Y-%m-%d)",
 "host": "$(hostname)"}
EOF
"$BIN" devices > "$OUT/devices.txt" 2>&1 || true
command -v nvidia-smi > /dev/null && nvidia-smi --query-gpu=name,driver_version --format=csv,noheader >> "$OUT/devices.txt" 2>&1 || true

for entry in "${ALL_SCENES[@]}"; do
  IFS='|' read -r sid sname sargs <<< "$entry"
  selected "$sid" "$SCENES" || continue
  if [[ $sargs == *.gltf* ]] && [ ! -f "${sargs#--scene }" ]; then
    echo "quality_bench: skipping $sname: ${sargs#--scene } not found (SHARED=$SHARED)" | tee -a "$LOG"
    continue
  fi
  dir="$WORK/$sid"
  mkdir -p "$dir"
  read -r -a scene <<< "$sargs"
  echo "== $sname ($sid)" | tee -a "$LOG"
  # The estimators: still camera (WARMUP frames, the last one written), then orbit frame MOVING.
  for est in "${ALL_ESTIMATORS[@]}"; do
    IFS='|' read -r eid eargs <<< "$est"
    selected "$eid" "$ESTIMATORS" || continue
    read -r -a flags <<< "$eargs"
    echo "   $eid" | tee -a "$LOG"
    restir render "${scene[@]}" "${COMMON[@]}" "${flags[@]}" --frames "$WARMUP" \
      --out "$dir/${eid}_still.exr" --stats "$dir/${eid}_still_stats.json"
    restir render "${scene[@]}" "${COMMON[@]}" "${flags[@]}" --camera-path orbit --frames $((MOVING + 1)) \
      --out "$dir/${eid}_moving.exr" --stats "$dir/${eid}_moving_stats.json"
  done
  # The references, and each one's own error against its first half.
  echo "   references" | tee -a "$LOG"
  reference() {  # frame shown, output, then more restir arguments
    local frame=$1 out=$2; shift 2
    if [ "$REFERENCE" = ris ]; then
      restir render "${scene[@]}" "${COMMON[@]}" --direct ris --accumulate --freeze-frame "$frame" --out "$out" "$@"
    else
      restir render "${scene[@]}" "${COMMON[@]}" --mode reference --bounces 1 --seed 1 --frames $((frame + 1)) \
        --out "$out" "$@"
    fi
  }
  full=(--frames "$REF_FRAMES"); half=(--frames $((REF_FRAMES / 2)))
  if [ "$REFERENCE" = path ]; then full=(--spp "$REF_SPP"); half=(--spp $((REF_SPP / 2))); fi
  reference $((WARMUP - 1)) "$dir/ref_still.exr" "${full[@]}" --stats "$dir/ref_still_stats.json"
  reference $((WARMUP - 1)) "$dir/ref_still_half.exr" "${half[@]}"
  reference "$MOVING" "$dir/ref_moving.exr" "${full[@]}" --camera-path orbit
  echo "$REFERENCE" > "$dir/reference_kind.txt"
  restir compare "$dir/ref_still_half.exr" "$dir/ref_still.exr" --json "$dir/ref_check.json"
  for est in "${ALL_ESTIMATORS[@]}"; do
    eid=${est%%|*}
    selected "$eid" "$ESTIMATORS" || continue
    heat=()
    selected "$eid" "$HEATMAPS" && heat=(--heatmap "$OUT/heatmaps/${sid}_${eid}.png") && mkdir -p "$OUT/heatmaps"
    restir compare "$dir/${eid}_still.exr" "$dir/ref_still.exr" --json "$dir/${eid}_still_compare.json" "${heat[@]}"
    # Luminance alone: the part of the error that resampling can reduce (a one-sample estimator
    # with a luminance target keeps its colour noise however many candidates it sees).
    restir compare "$dir/${eid}_still.exr" "$dir/ref_still.exr" --luminance --json "$dir/${eid}_still_lum_compare.json"
    restir compare "$dir/${eid}_moving.exr" "$dir/ref_moving.exr" --json "$dir/${eid}_moving_compare.json"
  done
done

if [ "$PACK" = 1 ] && [ -d "$OUT/heatmaps" ]; then
  tar -cf "$OUT/heatmaps.tar" -C "$OUT" heatmaps && rm -r "$OUT/heatmaps"
fi
python3 "$(dirname "$0")/../tools/quality_table.py" "$WORK" "$OUT"
