#!/usr/bin/env bash
# One device-machine call (docs/performance.md): sets up the Vulkan loader from .gl/ if the machine
# lacks it, then runs the named stages with the binaries carried in .gpu/, each under a time
# limit so one slow stage cannot lose the others' results. The device tool returns at most 8
# files, so each stage's results are packed: $OUT/<stage>.tar.gz, with summary.txt (the short
# tables, printed last) and gpu.txt beside them.
#
#   usage: OUT=dir bench/device_session.sh STAGE...
#   stages:
#     ab            bench/device_ab.sh .gpu/restir-before .gpu/restir-headless (FRAMES=100; env
#                   AB_CONFIGS: its configurations, default all)
#     limits        bench --trace-limits on builtin:default and many-lights 1M / 3.4M
#     frame         bench of the full frame: builtin:default with --indirect path / restir-gi,
#                   with and without SVGF, and many-lights 1M with restir-gi
#     quality:LIST  bench/quality_bench.sh --scenes LIST at 1920x1080; env QUALITY_ESTIMATORS (default
#                   all) and QUALITY_HEATMAPS (default the default estimator's alone: 1080p heat
#                   maps of every estimator exceed the 16 MiB a returned file may have)
#     gi[:BIAS]     bench/gi_quality.sh at 1920x1080 with .gpu/restir_gpu_tests, for --gi-bias
#                   unbiased and biased (or the one named); env GI_ARGS: more gi_quality.sh
#                   options (e.g. "--scenes cornell --gi-disocclusion-neighbors 10"), GI_TAG: a
#                   suffix for its result folder
#     gi-energy     bench/gi_energy.sh: ReSTIR GI's image mean (biased, unbiased) against the path
#                   tracer's on CornellBox at 1920x1080, 512 accumulated frames a mode; env
#                   GI_ENERGY_ARGS: more restir options for the GI runs
#     fv            DI passes with --final-visibility-reuse off / on (many-lights 3.4M, 1M,
#                   builtin:default, small-lights) and its error in the quality benchmark;
#                   fv:bench: only the many-lights passes
#     mini          few runs: final-visibility reuse at 3.4M lights, builtin:default with path
#                   and ReSTIR GI (unbiased, biased), with SVGF
#     env           DI passes (--indirect off) without an environment, with a constant one and
#                   with .gpu/env/sky_sun.hdr (tools/make_environment_map.py --size 1024x512)
#   env: SHARED (default .gpu/shared): the folder holding scenes/ (CornellBox, ManyLightsRoom).
set -uo pipefail
cd "$(dirname "$0")/.."
FINAL=${OUT:-out/device}
OUT=$(mktemp -d /tmp/device_session.XXXX)
SHARED=${SHARED:-$PWD/.gpu/shared}
export RESTIR_SHARED_DIR=$SHARED SHARED
mkdir -p "$OUT"
. bench/device_env.sh
BIN=${BIN:-.gpu/restir-headless}  # the binary under test (env BIN overrides, for a dry run)
nvidia-smi --query-gpu=name,driver_version,clocks.max.sm --format=csv,noheader > "$OUT/gpu.txt" 2>&1 || true
# The binary's own stamp (cmake/version.cmake): the device machine's checkout may keep stale git metadata.
"$BIN" --version > "$OUT/commit.txt" 2>/dev/null || true
SUMMARY="$OUT/summary.txt"
: > "$SUMMARY"

bench_line() {  # name, json: total and per-pass medians
  python3 - "$1" "$2" >> "$SUMMARY" <<'PY'
import json, sys
name, path = sys.argv[1], sys.argv[2]
try:
    j = json.load(open(path))
except Exception as e:
    print(f"{name}: no result ({e})"); sys.exit()
p = j["passes"]
parts = " ".join(f"{k} {v['median_ms']:.3f}" for k, v in p.items() if v.get("median_ms") is not None)
lim = j["meta"].get("trace_limits")
extra = "" if not lim else " | " + " ".join(f"{k} {v['grays_per_s']:.2f} Grays/s ({v['median_ms']:.3f} ms)" for k, v in lim.items())
thr = j["meta"].get("ray_throughput")
if thr:
    extra += " | " + " ".join(f"{k} {v['grays_per_s']:.2f} Grays/s = {100 * v.get('fraction_of_bare', 0):.0f}% of {v['bare']}" for k, v in thr.items())
rays = j["meta"].get("rays_per_frame", {})
if "shade" in rays:
    extra += f" | shade rays/frame {rays['shade'] / 1e6:.2f} M"
mem = j["meta"].get("memory", {}).get("frame_resources_bytes")
mem = f" | frame resources {mem / 2**20:.0f} MiB" if mem else ""
print(f"{name}: total {j['total_median_ms']:.3f} ms | {parts}{extra}{mem}")
PY
}

# bench_runs STAGE LIMIT_S FRAMES "name|restir bench arguments"...: one 1920x1080 `restir bench`
# per entry (20 warm-up frames, each under LIMIT_S), its JSON and log in $OUT/STAGE, and a
# summary line.
bench_runs() {
  local stage=$1 limit=$2 frames=$3 c n args
  shift 3
  mkdir -p "$OUT/$stage"
  for c in "$@"; do
    n=${c%%|*}; args=${c#*|}
    timeout "$limit" "$BIN" bench --width 1920 --height 1080 --frames "$frames" --warmup 20 --quiet \
      --json "$OUT/$stage/$n.json" $args > "$OUT/$stage/$n.log" 2>&1
    bench_line "$stage $n" "$OUT/$stage/$n.json"
  done
}

mkdir -p "$FINAL"
pack() {
  for d in "$OUT"/*/; do
    [ -d "$d" ] && tar -C "$OUT" -czf "$FINAL/$(basename "$d").tar.gz" "$(basename "$d")"
  done
  cp "$OUT"/*.txt "$FINAL"/ 2>/dev/null
}

for stage in "$@"; do
  echo "== $stage $(date +%T)" | tee -a "$SUMMARY"
  case $stage in
    ab)
      mkdir -p "$OUT/ab"
      OUT="$OUT/ab" FRAMES=100 timeout 300 bench/device_ab.sh .gpu/restir-before "$BIN" "${AB_CONFIGS:-all}" > "$OUT/ab/table.txt" 2>&1
      cat "$OUT/ab/table.txt" >> "$SUMMARY" ;;
    limits)
      bench_runs limits 120 100 "default|--trace-limits --indirect path --scene builtin:default" \
        "ml1m|--trace-limits --indirect path --scene builtin:many-lights --lights 1000000" \
        "ml3m|--trace-limits --indirect path --scene builtin:many-lights --lights 3400000" ;;
    frame)
      bench_runs frame 120 200 "default_path|--scene builtin:default --indirect path" \
        "default_gi|--scene builtin:default --indirect restir-gi" \
        "default_path_svgf|--scene builtin:default --indirect path --denoise svgf" \
        "default_gi_svgf|--scene builtin:default --indirect restir-gi --denoise svgf" \
        "default_gi_biased_svgf|--scene builtin:default --indirect restir-gi --gi-bias biased --denoise svgf" \
        "ml1m_gi|--scene builtin:many-lights --lights 1000000 --indirect restir-gi" \
        "small_default|--scene builtin:small-lights --indirect path" ;;
    quality:*)
      list=${stage#quality:}
      timeout 560 bench/quality_bench.sh --bin "$BIN" --size 1920x1080 --scenes "$list" --out "$OUT/quality_${list//,/_}" \
        --estimators "${QUALITY_ESTIMATORS:-all}" --heatmaps "${QUALITY_HEATMAPS:-restir-spatiotemporal-biased}" \
        --work /tmp/quality_work > "$OUT/quality_${list//,/_}.log" 2>&1
      mv "$OUT/quality_${list//,/_}.log" "$OUT/quality_${list//,/_}/" 2>/dev/null
      tail -n 64 "$OUT/quality_${list//,/_}/quality_${list//,/_}.log" >> "$SUMMARY" ;;
    gi|gi:*)
      # gi: both --gi-bias modes; gi:biased or gi:unbiased: one.
      biases=${stage#gi}; biases=${biases#:}; [ -n "$biases" ] || biases="unbiased biased"
      for b in $biases; do
        d=gi_$b${GI_TAG:-}
        RESTIR_TEST_VALIDATION=0 timeout 280 bench/gi_quality.sh --bin "$BIN" --tests .gpu/restir_gpu_tests --size 1920x1080 \
          --gi-bias "$b" ${GI_ARGS:-} --out "$OUT/$d" > "$OUT/$d.log" 2>&1
        mv "$OUT/$d.log" "$OUT/$d/" 2>/dev/null
        echo "gi-bias $b ${GI_ARGS:-}:" >> "$SUMMARY"
        tail -n 20 "$OUT/$d/$d.log" >> "$SUMMARY"
      done ;;
    gi-energy)
      # ReSTIR GI's image mean against the path tracer's at 1080p (issue 16's 1 % / 3 %).
      mkdir -p "$OUT/gi_energy"
      timeout 200 bench/gi_energy.sh --bin "$BIN" --gi-args "${GI_ENERGY_ARGS:-}" --out "$OUT/gi_energy" \
        > "$OUT/gi_energy/table.txt" 2>&1
      [ -n "${GI_ENERGY_ARGS:-}" ] && echo "gi-energy with ${GI_ENERGY_ARGS}:" >> "$SUMMARY"
      cat "$OUT/gi_energy/table.txt" >> "$SUMMARY" ;;
    fv|fv:bench)
      # Final-visibility reuse (#13): the DI passes with it off and on, and (fv, not fv:bench) its
      # error in the quality benchmark next to the default estimator's.
      runs=()
      scenes=("ml3m|--scene builtin:many-lights --lights 3400000" "ml1m|--scene builtin:many-lights --lights 1000000")
      [ "$stage" = fv ] && scenes+=("default|--scene builtin:default" "small|--scene builtin:small-lights")
      for c in "${scenes[@]}"; do
        for fv in off on; do runs+=("${c%%|*}_$fv|--indirect off --final-visibility-reuse $fv ${c#*|}"); done
      done
      # Without initial visibility (its shadow ray is at least 3.7 ms at 3.4M lights), alone and
      # with final-visibility reuse, which then learns visibility from shade's rays only.
      runs+=("ml3m_novis|--indirect off --visibility-reuse off ${scenes[0]#*|}"
             "ml3m_novis_fv|--indirect off --visibility-reuse off --final-visibility-reuse ${scenes[0]#*|}")
      bench_runs fv 120 200 "${runs[@]}"
      if [ "$stage" = fv ]; then
        timeout 300 bench/quality_bench.sh --bin "$BIN" --size 1920x1080 --scenes default,small,ml1m \
          --estimators ris,restir-spatiotemporal-biased,restir-spatiotemporal-biased-fv --heatmaps none \
          --out "$OUT/fv/quality" --work /tmp/quality_work_fv > "$OUT/fv/quality.log" 2>&1
        tail -n 14 "$OUT/fv/quality.log" >> "$SUMMARY"
      fi ;;
    mini)
      # The few runs that answer this session's open questions when little device time is left:
      # final-visibility reuse at 3.4M lights, and the default frame with path, unbiased and
      # biased ReSTIR GI (100 frames each).
      bench_runs mini 60 100 "ml3m_fv_off|--scene builtin:many-lights --lights 3400000 --indirect off" \
        "ml3m_fv_on|--scene builtin:many-lights --lights 3400000 --indirect off --final-visibility-reuse" \
        "default_path_svgf|--scene builtin:default --indirect path --denoise svgf" \
        "default_gi_svgf|--scene builtin:default --indirect restir-gi --denoise svgf" \
        "default_gi_biased_svgf|--scene builtin:default --indirect restir-gi --gi-bias biased --denoise svgf" ;;
    env)
      # The environment light's cost in the DI passes (#15): the same frame without an
      # environment, with a constant one and with a high-contrast map (tools/make_environment_map.py).
      bench_runs env 120 200 "none|--indirect off" "constant|--indirect off --environment 0.5" \
        "map|--indirect off --environment .gpu/env/sky_sun.hdr" \
        "ml1m_none|--indirect off --scene builtin:many-lights --lights 1000000" \
        "ml1m_map|--indirect off --scene builtin:many-lights --lights 1000000 --environment .gpu/env/sky_sun.hdr" ;;
    *) echo "unknown stage $stage" >> "$SUMMARY" ;;
  esac
  pack  # after every stage: a call killed at its time limit still returns the finished stages
done
cat "$FINAL/gpu.txt"
cat "$SUMMARY"
