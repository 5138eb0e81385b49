#!/usr/bin/env bash
# restir's reference mode against Blender Cycles under the same equirectangular environment map
# (issue 15: "agrees with Cycles-Lambert within 2 % (mean)"). Each case renders one scene with
# `restir render --mode reference --lambert` and with tools/cycles_environment.py (Cycles,
# --material-model lambert, through ../shared/tools/cycles_reference.py; --float-textures, so
# Cycles filters decoded sRGB texels as Vulkan does, see that tool), same camera, map,
# rotation and path length, then compares them with `restir compare --json` (image mean ratio,
# relMSE) and per channel. Each renderer renders two halves of the samples with seeds 0 and 1,
# averaged into the compared image, so its own noise is known: relMSE(half 1, half 0) is about
# 4 times the average's relMSE against the converged image (twice the variance of a half, which
# is twice the average's).
#
#   usage: bench/cycles_environment.sh [--size N] [--spp N] [--cycles-spp N] [--cases a,b,...]
#                                      [--bin build/restir] [--out DIR]
#   defaults: 128 x 128, 256 spp (restir), 256 spp (Cycles), every case, out/cycles_environment.
#   Cycles takes about 2.5 minutes a case at the defaults on the shared 2-core machine, restir
#   (lavapipe) about 1; 256 x 256 at 512 spp takes eight times as long.
#   env BLENDER (default: blender), SHARED (default: $RESTIR_SHARED_DIR or ../shared).
#   Cases (docs/quality.md, "Environment maps: reference mode against Cycles"):
#     box-rot-90, box-rot180   Box (red Lambert cube) under tools/make_environment_map.py's sky
#                              with a sun at 30 degrees elevation in the map's centre column, at
#                              rotation -90 (the sun along +X: the cube's right face, on the
#                              image's right) and 180 (along +Z: its left face). The script
#                              asserts in both renderers which third of the image is brighter:
#                              this is the test that the Cycles world mapping is restir's.
#     helmet-sun               DamagedHelmet under the same sky, rotation 200 (the sun in front,
#                              to the left), background hidden
#     helmet-sunrise           DamagedHelmet under Blender's CC0 studio light sunrise.exr (1024 x
#                              512; a sun 8 degrees up whose 10 texels above 1000, up to 32,700,
#                              carry 57 % of the map's power; the median texel is 0.11), rotation
#                              150 (the sun in front), background hidden
#     helmet-sunrise-visible   the same with the background shown: compares the map lookup itself
# Exit status: 0 when every case's mean ratio is within 2 % and every side check holds, 1 when
# one is not, 2 on a usage error or a missing tool. Needs blender (Debian: blender, python3-numpy);
# without it the script says so and exits 2; nothing else in the project needs blender.
set -euo pipefail
SIZE=128
SPP=256
CYCLES_SPP=256
CASES=box-rot-90,box-rot180,helmet-sun,helmet-sunrise,helmet-sunrise-visible
BIN=build/restir
OUT=out/cycles_environment
BLENDER=${BLENDER:-blender}
SHARED=${SHARED:-${RESTIR_SHARED_DIR:-../shared}}
BOUNCES=3  # Cycles' max bounces (indirect bounces); restir's --bounces counts direct lighting too: 4
die() { echo "cycles_environment: $*" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case $1 in
    --size) SIZE=${2:-}; shift 2 ;;
    --spp) SPP=${2:-}; shift 2 ;;
    --cycles-spp) CYCLES_SPP=${2:-}; shift 2 ;;
    --cases) CASES=${2:-}; shift 2 ;;
    --bin) BIN=${2:-}; shift 2 ;;
    --out) OUT=${2:-}; shift 2 ;;
    -h|--help) sed -n 2,30p "$0"; exit 0 ;;
    *) die "unknown option $1" ;;
  esac
done
for n in "$SIZE" "$SPP" "$CYCLES_SPP"; do [[ $n =~ ^[1-9][0-9]*$ ]] || die "expected a positive integer, got '$n'"; done
[ $((SPP % 2)) -eq 0 ] && [ $((CYCLES_SPP % 2)) -eq 0 ] || die "--spp and --cycles-spp must be even (two halves)"
[ -x "$BIN" ] || die "no restir binary at $BIN (build the restir target)"
command -v "$BLENDER" > /dev/null || die "blender not found (apt-get install blender python3-numpy); this benchmark needs it"
command -v python3 > /dev/null || die "python3 not found"
TOOL=$SHARED/tools/cycles_reference.py
[ -f "$TOOL" ] || die "$TOOL not found (set SHARED to the folder holding tools/ and scenes/)"
HERE=$(cd "$(dirname "$0")/.." && pwd)
STUDIO=$(ls /usr/share/blender/*/datafiles/studiolights/world/sunrise.exr /usr/share/blender/datafiles/studiolights/world/sunrise.exr 2> /dev/null | head -n 1 || true)
mkdir -p "$OUT"

# The generated sky as .hdr, then as a float32 EXR of the same values for both renderers: Cycles
# reads .hdr through OpenImageIO, which decodes RGBE as m 2^(e - 136), half a quantisation step
# below restir's and Blender's own (m + 1/2) 2^(e - 136) (0.2 to 0.8 % here: docs/quality.md).
[ -f "$OUT/sky_sun.hdr" ] || python3 "$HERE/tools/make_environment_map.py" "$OUT/sky_sun.hdr" > /dev/null
SUN=$OUT/sky_sun.exr
[ -f "$SUN" ] || "$BLENDER" -b --factory-startup --python "$HERE/tools/cycles_environment.py" -- \
  --average "$SUN" "$OUT/sky_sun.hdr" > "$OUT/sky_sun_convert.log" 2>&1 || die "converting the generated map failed"
# Blender's studio lights are compressed in a way restir's EXR reader (tinyexr) does not decode:
# the same texels as a float32 ZIP EXR, for both renderers.
if [ -n "$STUDIO" ]; then
  [ -f "$OUT/sunrise.exr" ] || "$BLENDER" -b --factory-startup --python "$HERE/tools/cycles_environment.py" -- \
    --average "$OUT/sunrise.exr" "$STUDIO" > "$OUT/sunrise_convert.log" 2>&1 || die "converting $STUDIO failed"
  STUDIO=$OUT/sunrise.exr
fi

# case -> scene, map, rotation, visible, camera position, camera target, yfov (degrees)
BOX=$SHARED/scenes/Box/glTF-Binary/Box.glb
HELMET=$SHARED/scenes/DamagedHelmet/glTF-Binary/DamagedHelmet.glb
case_args() {
  case $1 in
    box-rot-90) echo "$BOX|$SUN|-90|on|2.2,1.6,2.2|0,0,0|40" ;;
    box-rot180) echo "$BOX|$SUN|180|on|2.2,1.6,2.2|0,0,0|40" ;;
    helmet-sun) echo "$HELMET|$SUN|200|off|1.3,0.5,2.6|0,0,0|40" ;;
    helmet-sunrise) echo "$HELMET|$STUDIO|150|off|1.3,0.5,2.6|0,0,0|40" ;;
    helmet-sunrise-visible) echo "$HELMET|$STUDIO|150|on|1.3,0.5,2.6|0,0,0|40" ;;
    *) die "unknown case $1" ;;
  esac
}

blender_stats() {  # per-channel means of EXRs, one JSON object keyed by path
  "$BLENDER" -b --factory-startup --python "$HERE/tools/cycles_environment.py" -- --stats "$@" 2>&1 |
    sed -n 's/^CYCLES_ENVIRONMENT_STATS //p'
}

STATUS=0
IFS=, read -r -a LIST <<< "$CASES"
for c in "${LIST[@]}"; do case_args "$c" > /dev/null || exit 2; done
for c in "${LIST[@]}"; do
  IFS='|' read -r SCENE MAP ROT VIS POS TARGET YFOV <<< "$(case_args "$c")"
  [ -n "$MAP" ] || die "$c: Blender's studiolights/world/sunrise.exr not found"
  [ -f "$SCENE" ] || die "$c: $SCENE not found"
  D=$OUT/$c
  mkdir -p "$D"
  IFS=, read -r PX PY PZ <<< "$POS"
  IFS=, read -r TX TY TZ <<< "$TARGET"
  printf '{"keyframes": [{"frame": 0, "position": [%s, %s, %s], "target": [%s, %s, %s], "yfov_degrees": %s}]}\n' \
    "$PX" "$PY" "$PZ" "$TX" "$TY" "$TZ" "$YFOV" > "$D/camera.json"
  for seed in 0 1; do
    if [ ! -f "$D/restir_seed$seed.exr" ]; then
      nice "$BIN" render --quiet --scene "$SCENE" --mode reference --lambert --bounces $((BOUNCES + 1)) \
        --spp $((SPP / 2)) --seed "$seed" --width "$SIZE" --height "$SIZE" --camera-path "$D/camera.json" \
        --environment "$MAP" --environment-rotation "$ROT" --environment-visible "$VIS" \
        --out "$D/restir_seed$seed.exr" > "$D/restir_seed$seed.log" 2>&1 || die "$c: restir failed (see $D)"
    fi
    if [ ! -f "$D/cycles_seed$seed.exr" ]; then
      nice "$BLENDER" -b --factory-startup --python "$HERE/tools/cycles_environment.py" -- \
        --reference-tool "$TOOL" --float-textures --environment "$MAP" --environment-rotation "$ROT" --environment-visible "$VIS" \
        "$SCENE" --out "$D/cycles_seed$seed.exr" --res "${SIZE}x${SIZE}" --spp $((CYCLES_SPP / 2)) --seed "$seed" \
        --material-model lambert --max-bounces "$BOUNCES" --camera-pos "$POS" --camera-target "$TARGET" \
        --yfov "$YFOV" > "$D/cycles_seed$seed.log" 2>&1 || die "$c: Cycles failed (see $D/cycles_seed$seed.log)"
    fi
  done
  for who in restir cycles; do
    "$BLENDER" -b --factory-startup --python "$HERE/tools/cycles_environment.py" -- --average "$D/$who.exr" \
      "$D/${who}_seed0.exr" "$D/${who}_seed1.exr" > "$D/${who}_average.log" 2>&1 || die "$c: averaging failed (see $D)"
  done
  "$BIN" compare "$D/restir.exr" "$D/cycles.exr" --json "$D/compare.json" > /dev/null
  "$BIN" compare "$D/restir_seed1.exr" "$D/restir_seed0.exr" --json "$D/restir_noise.json" > /dev/null
  "$BIN" compare "$D/cycles_seed1.exr" "$D/cycles_seed0.exr" --json "$D/cycles_noise.json" > /dev/null
  blender_stats "$D/restir.exr" "$D/cycles.exr" > "$D/stats.json"
  python3 - "$c" "$D" "$ROT" <<'EOF' || STATUS=1
import json, sys
case, d, rot = sys.argv[1], sys.argv[2], float(sys.argv[3])
cmp = json.load(open(d + "/compare.json"))
rn = json.load(open(d + "/restir_noise.json"))
cn = json.load(open(d + "/cycles_noise.json"))
st = json.load(open(d + "/stats.json"))
get = lambda who: st[d + "/%s.exr" % who]
r, y = get("restir")["mean_rgb"], get("cycles")["mean_rgb"]
ratios = [a / b if b > 1e-6 else None for a, b in zip(r, y)]
ok = abs(cmp["mean_ratio"] - 1.0) <= 0.02 and all(q is None or abs(q - 1.0) <= 0.02 for q in ratios)
sides = ""
if case.startswith("box-"):
    # The cube is red: its red channel says which face the sun lights. -90: +X face (right).
    want_right = rot == -90.0
    for who in ("restir", "cycles"):
        s = get(who)
        left, right = s["left_third_rgb"][0], s["right_third_rgb"][0]
        side_ok = (right > 1.5 * left) if want_right else (left > 1.5 * right)
        ok = ok and side_ok
        sides += " %s left/right third R %.3f/%.3f %s" % (who, left, right, "ok" if side_ok else "WRONG SIDE")
fmt = lambda q: "-" if q is None else "%.4f" % q
# The averages' own relMSE, from their halves (see the header).
noise_r, noise_c = rn["rel_mse"] / 4, cn["rel_mse"] / 4
print("%-24s mean ratio %.4f  per channel %s  relMSE %.4g  own relMSE: restir %.4g, cycles %.4g%s  %s" % (
    case, cmp["mean_ratio"], "/".join(fmt(q) for q in ratios), cmp["rel_mse"], noise_r, noise_c, sides,
    "ok" if ok else "FAIL"))
json.dump({"case": case, "mean_ratio": cmp["mean_ratio"], "channel_ratios": ratios, "rel_mse": cmp["rel_mse"],
           "restir_own_rel_mse": noise_r, "cycles_own_rel_mse": noise_c, "restir_mean_rgb": r, "cycles_mean_rgb": y,
           "ok": ok}, open(d + "/summary.json", "w"), indent=1)
sys.exit(0 if ok else 1)
EOF
done
exit $STATUS
