#!/usr/bin/env bash
# Regenerates README.md's environment-map pictures (docs/images/env_*.png): glTF sample models
# from ../shared/scenes lit by Blender's bundled CC0 studio-light HDRIs (Greg Zaal, HDRI Haven),
# rendered by `restir render` in reference mode (full glTF BRDF, the map as the only light and
# the background), 480 x 270. The studio lights are DWAB-compressed EXRs, which restir's EXR
# reader cannot decompress, so Blender converts each to a float32 ZIP EXR first
# (tools/cycles_environment.py --average): this script needs blender (Debian: blender,
# python3-numpy) for that step only.
#   usage: docs/images/make_env_images.sh [RESTIR_BINARY]     (default build/restir)
#   env SHARED (default: $RESTIR_SHARED_DIR or ../shared), BLENDER (default: blender), SPP (128)
set -euo pipefail
cd "$(dirname "$0")/../.."
BIN=${1:-build/restir}
SHARED=${SHARED:-${RESTIR_SHARED_DIR:-../shared}}
BLENDER=${BLENDER:-blender}
SPP=${SPP:-128}
die() { echo "make_env_images: $*" >&2; exit 2; }
[ -x "$BIN" ] || die "no restir binary at $BIN"
command -v "$BLENDER" > /dev/null || die "blender not found (apt-get install blender python3-numpy): it holds the HDRIs"
STUDIO=$(dirname "$(ls /usr/share/blender/*/datafiles/studiolights/world/courtyard.exr \
                        /usr/share/blender/datafiles/studiolights/world/courtyard.exr 2> /dev/null | head -n 1)")
[ -f "$STUDIO/courtyard.exr" ] || die "Blender's studiolights/world/*.exr not found"
TMP=out/env_images
mkdir -p "$TMP"

# name | model | studio light | rotation (degrees) | intensity
while IFS='|' read -r name model light rotation intensity; do
  map=$TMP/$light.exr
  [ -f "$map" ] || "$BLENDER" -b --factory-startup --python tools/cycles_environment.py -- \
    --average "$map" "$STUDIO/$light.exr" > "$TMP/$light.log" 2>&1 || die "converting $light.exr failed"
  "$BIN" render --quiet --scene "$SHARED/scenes/$model" --mode reference --spp "$SPP" --width 480 --height 270 \
    --environment "$map" --environment-rotation "$rotation" --environment-intensity "$intensity" \
    --out "docs/images/env_$name.png"
  echo "docs/images/env_$name.png: $model under $light.exr, rotation $rotation, intensity $intensity, $SPP spp"
done << 'EOF'
helmet_courtyard|DamagedHelmet/glTF-Binary/DamagedHelmet.glb|courtyard|0|1
helmet_sunset|DamagedHelmet/glTF-Binary/DamagedHelmet.glb|sunset|150|1
spheres_interior|MetalRoughSpheresNoTextures/glTF-Binary/MetalRoughSpheresNoTextures.glb|interior|0|1
EOF
