#!/usr/bin/env python3
"""Tables of bench/quality_bench.sh (standard library only).

usage: tools/quality_table.py WORK OUT

Reads WORK/<scene>/<estimator>_{still,moving,still_lum}_compare.json (`restir compare --json`;
still_lum: with --luminance, where present),
<estimator>_still_stats.json (`restir render --stats`) and ref_check.json, and writes
OUT/results.json (every number), OUT/table.md (the Markdown table of docs/quality.md) and prints
a short table.

Definitions:
  ms          the sum of the medians of the estimator's direct-lighting passes (presample,
              initial, temporal, spatial, shade) over the still run's frames.
  efficiency  1 / (still relMSE x ms); "vs RIS" divides it by RIS's on the same scene, "vs best
              1-sample" by the larger of uniform's and power's.
"""
import json
import math
import os
import sys

DIRECT_PASSES = ["presample", "initial", "temporal", "spatial", "shade"]
SCENE_NAMES = {
    "ml10k": "many-lights 10k",
    "ml1m": "many-lights 1M",
    "ml3m": "many-lights 3.4M",
    "default": "builtin:default",
    "mlroom": "ManyLightsRoom",
    "small": "small-lights",
}


def load(path):
    with open(path) as f:
        return json.load(f)


def direct_ms(stats):
    total = 0.0
    for name in DIRECT_PASSES:
        p = stats["passes"].get(name)
        if p and p.get("median_ms") is not None:
            total += p["median_ms"]
    return total


def efficiency(rel, ms):
    if rel is None or ms is None or rel <= 0.0 or ms <= 0.0:
        return None
    return 1.0 / (rel * ms)


def fmt(v, digits=3):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    if v == 0:
        return "0"
    if abs(v) >= 1000 or abs(v) < 0.001:
        return f"{v:.{digits - 1}e}"
    return f"{v:.{digits}g}"


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: tools/quality_table.py WORK OUT")
    work, out = sys.argv[1], sys.argv[2]
    config_path = os.path.join(out, "config.json")
    config = load(config_path) if os.path.exists(config_path) else {}
    results = {"config": config, "scenes": {}}
    device = None
    for sid in SCENE_NAMES:
        d = os.path.join(work, sid)
        if not os.path.isdir(d):
            continue
        scene = {"name": SCENE_NAMES[sid], "estimators": {}}
        kind_path = os.path.join(d, "reference_kind.txt")
        scene["reference_kind"] = open(kind_path).read().strip() if os.path.exists(kind_path) else None
        check_path = os.path.join(d, "ref_check.json")
        if os.path.exists(check_path):
            scene["reference_error"] = load(check_path)["rel_mse"]
        # Rows in the benchmark's own estimator order (config.json "estimators"), then any
        # other it wrote, by name (work folders from before it recorded its order).
        order = config.get("estimators", [])
        found = sorted(f[:-len("_still_compare.json")] for f in os.listdir(d) if f.endswith("_still_compare.json"))
        for eid in order + [e for e in found if e not in order]:
            still_path = os.path.join(d, f"{eid}_still_compare.json")
            if not os.path.exists(still_path):
                continue
            still = load(still_path)
            moving_path = os.path.join(d, f"{eid}_moving_compare.json")
            moving = load(moving_path) if os.path.exists(moving_path) else None
            lum_path = os.path.join(d, f"{eid}_still_lum_compare.json")
            lum = load(lum_path) if os.path.exists(lum_path) else None
            stats = load(os.path.join(d, f"{eid}_still_stats.json"))
            device = device or stats["meta"].get("device")
            ms = direct_ms(stats)
            scene["estimators"][eid] = {
                "still": still,
                "moving": moving,
                "still_luminance": lum,
                "ms": ms,
                "passes_median_ms": {k: v["median_ms"] for k, v in stats["passes"].items()},
                "efficiency": efficiency(still["rel_mse"], ms),
            }
        est = scene["estimators"]
        ris_eff = est.get("ris", {}).get("efficiency")
        single = [est[e]["efficiency"] for e in ("uniform", "power") if e in est and est[e]["efficiency"]]
        best_single = max(single) if single else None
        for e in est.values():
            e["efficiency_vs_ris"] = e["efficiency"] / ris_eff if e["efficiency"] and ris_eff else None
            e["efficiency_vs_best_single"] = e["efficiency"] / best_single if e["efficiency"] and best_single else None
        rels = [e["still"]["rel_mse"] for e in est.values() if e["still"]["rel_mse"]]
        if rels and scene.get("reference_error") is not None:
            scene["reference_error_vs_best_estimator"] = scene["reference_error"] / min(rels)
        results["scenes"][sid] = scene
    results["device"] = device
    with open(os.path.join(out, "results.json"), "w") as f:
        json.dump(results, f, indent=1)

    lines = []
    cpu = device is not None and ("llvmpipe" in device.lower() or "lavapipe" in device.lower())
    size = f"{config.get('width', '?')}x{config.get('height', '?')}"
    lines.append(f"Device: {device or '?'}, {size}, still camera: the last of {config.get('warmup_frames', '?')} frames; "
                 f"moving camera: frame {config.get('moving_frame', '?')} of --camera-path orbit; commit {config.get('commit', '?')}, "
                 f"{config.get('date', '?')}.")
    if cpu:
        lines.append("ms are lavapipe CPU times of the passes (timestamps on a CPU device, on a shared machine): "
                     "compare them only as ratios within this run.")
    lines.append("")
    lines.append("| scene | estimator | still relMSE | still, luminance | moving relMSE | worst-1% share | ms "
                 "| efficiency vs RIS | vs best of uniform/power | image mean / reference |")
    lines.append("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for sid, scene in results["scenes"].items():
        for eid, e in scene["estimators"].items():
            s, m = e["still"], e["moving"]
            lum = e["still_luminance"]
            lines.append("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |".format(
                scene["name"], eid, fmt(s["rel_mse"]), fmt(lum["rel_mse"]) if lum else "-", fmt(m["rel_mse"]) if m else "-",
                fmt(s["worst_1pct_share"], 2), fmt(e["ms"]), fmt(e["efficiency_vs_ris"]),
                fmt(e["efficiency_vs_best_single"]), fmt(s["mean_ratio"], 4)))
    lines.append("")
    lines.append("| scene | reference | its own relMSE (against its first half) | / smallest estimator relMSE |")
    lines.append("|---|---|---:|---:|")
    for sid, scene in results["scenes"].items():
        frames = config.get("ref_frames") if scene.get("reference_kind") == "ris" else config.get("ref_spp")
        kind = {"ris": f"RIS accumulated over {frames} frames (pixel centres)",
                "path": f"path tracer, {frames} spp (pixel area)"}.get(scene.get("reference_kind"), "?")
        lines.append(f"| {scene['name']} | {kind} | {fmt(scene.get('reference_error'))} | "
                     f"{fmt(scene.get('reference_error_vs_best_estimator'))} |")
    with open(os.path.join(out, "table.md"), "w") as f:
        f.write("\n".join(lines) + "\n")

    # The short table, last.
    print(lines[0])
    if cpu:
        print(lines[1])
    print(f"{'scene':16s} {'estimator':37s} {'still':>9s} {'lum':>9s} {'moving':>9s} {'worst1%':>7s} {'ms':>9s} {'eff/RIS':>8s} {'mean':>6s}")
    for sid, scene in results["scenes"].items():
        for eid, e in scene["estimators"].items():
            s, m = e["still"], e["moving"]
            lum = fmt(e["still_luminance"]["rel_mse"]) if e["still_luminance"] else "-"
            print(f"{scene['name']:16s} {eid:37s} {fmt(s['rel_mse']):>9s} {lum:>9s} {fmt(m['rel_mse']) if m else '-':>9s} "
                  f"{fmt(s['worst_1pct_share'], 2):>7s} {fmt(e['ms']):>9s} {fmt(e['efficiency_vs_ris']):>8s} "
                  f"{fmt(s['mean_ratio'], 3):>6s}")
        print(f"{scene['name']:16s} reference ({scene.get('reference_kind')}): own relMSE {fmt(scene.get('reference_error'))}")


if __name__ == "__main__":
    main()
