#!/usr/bin/env bash
# Regenerates the numbers and pictures of docs/quality.md: a reference-mode render of each scene,
# then every real-time mode at equal frame count (accumulated, still camera) and at equal time
# (frame counts scaled by the modes' measured wall-clock time per frame on this machine, so on
# lavapipe the equal-time column uses CPU timings as relative ratios only), relMSE against the
# reference (`restir compare`), heat maps and PNGs under docs/images/quality/.
#   usage: tools/make_quality_report.sh [BINARY] [OUT]   (defaults build/restir-headless, out/quality)
#   env:   SIZE="--width 64 --height 36"  FRAMES=16  SPP=1024  SHARED=../shared
set -euo pipefail
BIN=${1:-build/restir-headless}
OUT=${2:-out/quality}
SHARED=${SHARED:-../shared}
SIZE=${SIZE:---width 64 --height 36}
FRAMES=${FRAMES:-16}
SPP=${SPP:-1024}
IMAGES=docs/images/quality
mkdir -p "$OUT" "$IMAGES"
TABLE="$OUT/table.md"
: > "$TABLE"

declare -A SCENES=(
  [ManyLightsRoom]="$SHARED/scenes/AnalyticLightTests/ManyLightsRoom/ManyLightsRoom.gltf"
  [CornellBox]="$SHARED/scenes/CornellBox/glTF/cornellBox.gltf"
)
# name -> flags (all with --bounces 3 so every mode has the same light transport as the reference,
# except the direct-only rows, which are compared against a 1-bounce reference).
MODES=(
  "uniform|--direct uniform --bounces 1"
  "power|--direct power --bounces 1"
  "ris|--direct ris --bounces 1"
  "restir-spatial|--direct restir --bias unbiased --reuse spatial --bounces 1"
  "restir-spatiotemporal|--direct restir --bias unbiased --reuse spatiotemporal --bounces 1"
  "restir+indirect|--direct restir --bias unbiased --reuse spatial --bounces 3"
)

seconds() { date +%s.%N; }

for scene in ManyLightsRoom CornellBox; do
  path=${SCENES[$scene]}
  [ -f "$path" ] || { echo "skip $scene (no $path)"; continue; }
  for b in 1 3; do
    "$BIN" render --scene "$path" $SIZE --mode reference --spp "$SPP" --bounces "$b" --seed 1 --quiet \
      --out "$OUT/${scene}_reference_b$b.exr"
  done
  "$BIN" render --scene "$path" $SIZE --mode reference --spp "$SPP" --bounces 3 --seed 1 --quiet \
    --out "$IMAGES/${scene}_reference.png"
  echo "### $scene" >> "$TABLE"
  echo "" >> "$TABLE"
  echo "| mode | ms/frame (this machine) | relMSE, $FRAMES frames | frames at equal time | relMSE, equal time |" >> "$TABLE"
  echo "|---|---|---|---|---|" >> "$TABLE"
  declare -A MS=()
  for entry in "${MODES[@]}"; do
    name=${entry%%|*}; flags=${entry#*|}
    t0=$(seconds)
    "$BIN" render --scene "$path" $SIZE $flags --jitter --accumulate --frames "$FRAMES" --quiet --out "$OUT/${scene}_$name.exr"
    t1=$(seconds)
    MS[$name]=$(python3 -c "print(1000*($t1-$t0)/$FRAMES)")
  done
  # Equal time: the budget of the slowest mode's FRAMES frames.
  budget=$(python3 -c "print(max([$(IFS=,; echo "${MS[*]}")])*$FRAMES)")
  for entry in "${MODES[@]}"; do
    name=${entry%%|*}; flags=${entry#*|}
    b=1; [[ $flags == *"--bounces 3"* ]] && b=3
    ref="$OUT/${scene}_reference_b$b.exr"
    rel=$("$BIN" compare "$OUT/${scene}_$name.exr" "$ref" --heatmap "$IMAGES/${scene}_${name}_heat.png" | awk '/relMSE/ {print $2}')
    n=$(python3 -c "print(max(1, int($budget / ${MS[$name]})))")
    "$BIN" render --scene "$path" $SIZE $flags --jitter --accumulate --frames "$n" --quiet --out "$OUT/${scene}_${name}_eqt.exr"
    "$BIN" render --scene "$path" $SIZE $flags --jitter --accumulate --frames "$FRAMES" --quiet --out "$IMAGES/${scene}_$name.png"
    relt=$("$BIN" compare "$OUT/${scene}_${name}_eqt.exr" "$ref" | awk '/relMSE/ {print $2}')
    printf '| %s | %.1f | %s | %s | %s |\n' "$name" "${MS[$name]}" "$rel" "$n" "$relt" >> "$TABLE"
  done
  unset MS
  echo "" >> "$TABLE"
done
cat "$TABLE"
