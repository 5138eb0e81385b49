// Compact light records: the 48 bytes of a LightRecord (shared/lights.h, 112 bytes) that ReSTIR
// DI's target function pHat needs, read by every candidate of the initial pass, by the reuse
// stages and copied into the light tiles (passes/restir). Built on the CPU by render::GpuLights;
// docs/restir.md, "Compact light records", says why pHat may use them and shade may not.
#ifndef RESTIR_LIGHT_PACKING_H
#define RESTIR_LIGHT_PACKING_H
#include "lights.h"
#include "scene_types.h"

#ifdef __cplusplus
RT_BEGIN_NAMESPACE
using std::ldexp;
using std::log2;
RT_END_NAMESPACE
#endif

RT_BEGIN_NAMESPACE

// 48 bytes (scalar layout): the geometry and the scalars of the full record bit for bit (fp32),
// the emission as three fp16 with a shared power-of-two scale. Not kept: the emissive texture's
// index and the vertices' texture coordinates (pHat uses the untextured emission factor).
struct CompactLight {
  vec3 p0;             // as LightRecord::p0: triangle vertex 0; point, spot: position (world)
  float scalar;        // triangle: area (m^2); point, spot: glTF range (0 = infinite)
  vec3 p1;             // as LightRecord::p1: triangle vertex 1; spot, directional: unit direction the light travels
  uint emissionRG;     // emission red (bits 0-15) and green (16-31) as fp16, times 2^exponent
  vec3 p2;             // triangle: vertex 2; spot: (cosOuter, cosInner, 0); environment: LightRecord::p2 (rotation)
  uint emissionBFlags; // bits 0-15: emission blue as fp16; 16-18: type (kLight*); 19: double-sided;
                       // 20: has an emissive texture; 24-31: exponent + 128
};

RT_CONST uint kCompactLightTypeShift = 16u;
RT_CONST uint kCompactLightTypeMask = 7u;
RT_CONST uint kCompactLightDoubleSided = 1u << 19u;
RT_CONST uint kCompactLightTextured = 1u << 20u;
RT_CONST uint kCompactLightExponentShift = 24u;
RT_CONST int kCompactLightExponentBias = 128;

// One fp16 of `v` (>= 0) in the low 16 bits, rounded to nearest, with a positive value never
// rounded to zero (it becomes the smallest fp16 subnormal, 2^-24): pHat keeps the support of
// the emission. NaN and negative values give 0.
RT_FN uint packPositiveHalf(float v) {
  if (!(v > 0.0f)) return 0u;
  uint h = packHalf2x16(vec2(v, 0.0f)) & 0xFFFFu;
  return h == 0u ? 1u : h;
}

// The shared exponent e of an emission whose largest channel is m: m x 2^-e lies in [0.5, 1),
// [0.25, 2) allowing for log2's rounding and the clamp near the largest float, inside fp16's
// normal range, so no channel overflows and the largest keeps 11 significant bits. Round trip
// (SharedLightPacking.EmissionRoundTripIsWithinItsBoundOverAllScales), for m >= 2^-126: a channel
// c >= 2^-12 m within 2^-11 c, a smaller one within 2^-22 m; zero stays zero, positive positive.
RT_FN int compactEmissionExponent(float m) {
  if (!(m > 0.0f)) return 0;
  int e = int(floor(log2(m))) + 1;
  return clamp(e, -kCompactLightExponentBias + 1, 127);
}

// Packs emission (linear RGB, >= 0) into the two emission words (flags in `bFlags` are kept).
RT_FN void packCompactEmission(vec3 emission, RT_INOUT(uint) rg, RT_INOUT(uint) bFlags) {
  float m = max(emission.x, max(emission.y, emission.z));
  int e = compactEmissionExponent(m);
  rg = packPositiveHalf(ldexp(emission.x, -e)) | (packPositiveHalf(ldexp(emission.y, -e)) << 16u);
  bFlags = (bFlags & 0x00FF0000u) | packPositiveHalf(ldexp(emission.z, -e)) |
           (uint(e + kCompactLightExponentBias) << kCompactLightExponentShift);
}

// The emission of a compact record (the packed form, so every stage sees the same value).
RT_FN vec3 compactLightEmission(CompactLight c) {
  int e = int(c.emissionBFlags >> kCompactLightExponentShift) - kCompactLightExponentBias;
  vec2 rg = unpackHalf2x16(c.emissionRG);
  float b = unpackHalf2x16(c.emissionBFlags & 0xFFFFu).x;
  return vec3(ldexp(rg.x, e), ldexp(rg.y, e), ldexp(b, e));
}

RT_FN uint compactLightType(CompactLight c) {
  return (c.emissionBFlags >> kCompactLightTypeShift) & kCompactLightTypeMask;
}

// The compact form of a full record (CPU: GpuLights; the inverse of compactLightExpand up to
// the emission's rounding and the texture).
RT_FN CompactLight compactLightFromRecord(LightRecord l) {
  CompactLight c;
  c.p0 = l.p0;
  c.p1 = l.p1;
  c.p2 = l.p2;
  c.scalar = 0.0f;
  if (l.type == kLightTriangle) c.scalar = l.area;
  if (l.type == kLightPoint || l.type == kLightSpot) c.scalar = l.range;
  if (l.type == kLightSpot) c.p2 = vec3(l.cosOuter, l.cosInner, 0.0f);
  uint flags = (l.type & kCompactLightTypeMask) << kCompactLightTypeShift;
  if (l.doubleSided != 0u) flags |= kCompactLightDoubleSided;
  if (l.type == kLightTriangle && l.emissiveTexture >= 0) flags |= kCompactLightTextured;
  c.emissionRG = 0u;
  c.emissionBFlags = flags;
  packCompactEmission(l.emission, c.emissionRG, c.emissionBFlags);
  return c;
}

// The light as pHat sees it: a full record with the compact one's geometry and scalars (equal
// to the full record's), its packed emission, and no emissive texture (emissiveTexture =
// kNoTexture, texture coordinates 0), so lightPointFromRandom places the same point and
// evaluateLightAt (glsl/light_source.glsl) evaluates the untextured emission factor.
RT_FN LightRecord compactLightExpand(CompactLight c) {
  LightRecord l;
  l.type = compactLightType(c);
  l.p0 = c.p0;
  l.p1 = c.p1;
  l.p2 = c.p2;
  l.cosOuter = 0.0f;
  l.cosInner = 0.0f;
  l.area = 0.0f;
  l.range = 0.0f;
  if (l.type == kLightTriangle) l.area = c.scalar;
  if (l.type == kLightPoint || l.type == kLightSpot) l.range = c.scalar;
  if (l.type == kLightSpot) {
    l.cosOuter = c.p2.x;
    l.cosInner = c.p2.y;
    l.p2 = vec3(0.0f);
  }
  l.emission = compactLightEmission(c);
  l.uv0 = vec2(0.0f);
  l.uv1 = vec2(0.0f);
  l.uv2 = vec2(0.0f);
  l.emissiveTexture = kNoTexture;
  l.doubleSided = (c.emissionBFlags & kCompactLightDoubleSided) != 0u ? 1u : 0u;
  l.pad0 = 0u;
  l.pad1 = 0u;
  l.pad2 = 0u;
  return l;
}

RT_END_NAMESPACE
#endif
