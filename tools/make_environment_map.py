#!/usr/bin/env python3
"""Writes a high-contrast test environment: a sky gradient, a darker ground and a small bright sun
disc, as an equirectangular Radiance .hdr in restir's convention (docs/environment.md: row 0 is the
zenith, the centre column looks down glTF -Z, u = 3/4 along +X). bench/cycles_environment.sh lights
the same scene with it in restir and in Cycles.

  python3 tools/make_environment_map.py OUT.hdr [--size WxH] [--sun-azimuth DEG]
      [--sun-elevation DEG] [--sun-radius DEG] [--sun-radiance L]

The sun's azimuth is the map's phi = 2 pi (u - 1/2): 0 is the centre column (-Z at rotation 0), 90
is u = 3/4 (+X). Radiance values (linear, per steradian, restir's units = Cycles' units):
  sky     from (0.25, 0.35, 0.6) at the zenith to (0.8, 0.85, 0.9) at the horizon
  ground  (0.15, 0.12, 0.1) below the horizon
  sun     sun-radiance x (1, 0.9, 0.75) within sun-radius of its direction (texel centres)
With the defaults (512 x 256, 2.5 degree radius, radiance 2000) the disc covers 0.006 sr (0.1 % of
a hemisphere, about 45 texels) at 2500 to 8000 times the sky's radiance and brings about 5 times
the sky's irradiance to a surface facing it: one small source dominates, as under a real sun.

Pure Python (no NumPy): flat RGBE scanlines, which restir's reader and Blender's both accept.
"""

import math
import sys


def parse(argv):
    opts = {"out": None, "size": (512, 256), "azimuth": 0.0, "elevation": 30.0, "radius": 2.5, "radiance": 2000.0}
    i = 0
    while i < len(argv):
        a = argv[i]
        nxt = argv[i + 1] if i + 1 < len(argv) else None
        if a in ("--size", "--sun-azimuth", "--sun-elevation", "--sun-radius", "--sun-radiance") and nxt is None:
            raise SystemExit("%s needs a value" % a)
        try:
            if a == "--size":
                w, h = nxt.lower().split("x")
                opts["size"] = (int(w), int(h)); i += 1
            elif a == "--sun-azimuth":
                opts["azimuth"] = float(nxt); i += 1
            elif a == "--sun-elevation":
                opts["elevation"] = float(nxt); i += 1
            elif a == "--sun-radius":
                opts["radius"] = float(nxt); i += 1
            elif a == "--sun-radiance":
                opts["radiance"] = float(nxt); i += 1
            elif a.startswith("--"):
                raise SystemExit("unknown option %s" % a)
            else:
                opts["out"] = a
        except ValueError:
            raise SystemExit("%s: bad value %r" % (a, nxt))
        i += 1
    if not opts["out"]:
        raise SystemExit(__doc__)
    w, h = opts["size"]
    if not (1 <= w <= 16384 and 1 <= h <= 8192):
        raise SystemExit("--size: 1..16384 x 1..8192, got %dx%d" % (w, h))
    if not (opts["radius"] > 0.0 and opts["radiance"] >= 0.0):
        raise SystemExit("--sun-radius must be > 0 and --sun-radiance >= 0")
    return opts


def direction(u, v):
    """restir's map direction of (u, v) (docs/environment.md, rotation 0), glTF axes, +Y up."""
    theta = math.pi * v
    phi = 2.0 * math.pi * (u - 0.5)
    return (math.sin(phi) * math.sin(theta), math.cos(theta), -math.cos(phi) * math.sin(theta))


def rgbe(r, g, b):
    """Radiance's float-to-RGBE: the largest component's exponent, mantissas truncated."""
    m = max(r, g, b)
    if m < 1e-32:
        return bytes((0, 0, 0, 0))
    f, e = math.frexp(m)  # m = f 2^e, f in [0.5, 1)
    scale = f * 256.0 / m
    return bytes((int(r * scale), int(g * scale), int(b * scale), e + 128))


def main():
    opts = parse(sys.argv[1:])
    w, h = opts["size"]
    az, el = math.radians(opts["azimuth"]), math.radians(opts["elevation"])
    sun = direction(0.5 + az / (2.0 * math.pi), 0.5 - el / math.pi)
    cos_radius = math.cos(math.radians(opts["radius"]))
    sun_rgb = tuple(opts["radiance"] * c for c in (1.0, 0.9, 0.75))
    zenith, horizon, ground = (0.25, 0.35, 0.6), (0.8, 0.85, 0.9), (0.15, 0.12, 0.1)
    rows = []
    for y in range(h):
        v = (y + 0.5) / h
        row = bytearray()
        for x in range(w):
            d = direction((x + 0.5) / w, v)
            if d[0] * sun[0] + d[1] * sun[1] + d[2] * sun[2] >= cos_radius:
                c = sun_rgb
            elif d[1] >= 0.0:
                t = d[1]  # sin(elevation): 0 at the horizon, 1 at the zenith
                c = tuple(horizon[k] + (zenith[k] - horizon[k]) * t for k in range(3))
            else:
                c = ground
            row += rgbe(*c)
        rows.append(bytes(row))
    header = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\nSOFTWARE=restir tools/make_environment_map.py\n\n-Y %d +X %d\n" % (h, w)
    with open(opts["out"], "wb") as f:
        f.write(header.encode("ascii"))
        for row in rows:
            f.write(row)
    print("wrote %s: %dx%d, sun at azimuth %.1f, elevation %.1f deg, radius %.2f deg, radiance %g" %
          (opts["out"], w, h, opts["azimuth"], opts["elevation"], opts["radius"], opts["radiance"]))


if __name__ == "__main__":
    main()
