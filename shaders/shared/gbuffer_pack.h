// The G-buffer's storage formats: how a surface's values are packed into the three integer
// targets of shared/bindings.h (kGBufferBindingSurface, ...Material, ...Shading) and unpacked
// again. The G-buffer pass packs (passes/gbuffer/gbuffer.rgen), every other pass unpacks through
// glsl/gbuffer_access.glsl, and Renderer::readbackTarget decodes the same way on the CPU, so the
// format lives here only. Round-trip error bounds are tested in tests/unit/test_shared_gbuffer.cpp.
//
// Per pixel, 56 bytes (was 96 in rgba32f): surface 16 + material 8 for each of the two frames
// the passes read (this one and the last), shading 8 for this frame only.
//   surface  (rgba32ui) x linear depth (fp32 bits; 0 = no surface)
//                       y shading normal, octahedral, snorm16 x 2
//                       z geometric normal, octahedral, snorm16 x 2
//                       w roughness | metalness << 16 (unorm16 each)
//   material (rg32ui)   x base colour: sqrt-encoded unorm 11 (r) | 11 (g) << 11 | 10 (b) << 22
//                       y instance (gl_InstanceID, 24 bits; kGBufferNoInstance on a miss) |
//                         coverage alpha << 24 (unorm8, rounded up: a kept alpha-MASK texel never
//                         reads below its cutoff)
//   shading  (rg32ui)   x emission r, g (half x 2); y emission b (half) | (material index + 1) << 16
// The world position is not stored: it is rebuilt from the linear depth along the pixel's
// primary ray (gbufferReconstructPosition), to float precision of that ray. Nor is the motion
// vector: it follows from that position, the hit instance's prevWorldFromWorld and last frame's
// camera (gbufferMotionVector).
#ifndef RESTIR_GBUFFER_PACK_H
#define RESTIR_GBUFFER_PACK_H
#include "camera.h"
#include "math_constants.h"
#include "octahedral.h"

RT_BEGIN_NAMESPACE

RT_CONST uint kGBufferNoInstance = 0xFFFFFFu;    // material.y's instance field on a miss
RT_CONST uint kGBufferMaxInstances = 0xFFFFFFu;  // instances a scene may have (ids 0 .. this - 1)
RT_CONST uint kGBufferMaxMaterials = 0xFFFFu;    // materials a scene may have (index + 1 in 16 bits)
RT_CONST float kGBufferHalfMax = kHalfMax;       // largest finite half: emission is clamped to it

// ---- Unit vectors: octahedral (shared/octahedral.h), snorm16 x 2 ----------------------------------
// Largest angular error of the round trip: below 1e-4 rad (6.4e-5 measured; tested).
RT_FN uint gbufferPackUnitVector(vec3 n) {
  if (!(abs(n.x) + abs(n.y) + abs(n.z) > 0.0f)) return packSnorm2x16(vec2(0.0f));  // decodes to +z
  return packSnorm2x16(octEncode(n));
}
RT_FN vec3 gbufferUnpackUnitVector(uint packed) { return octDecode(unpackSnorm2x16(packed)); }

// ---- Base colour: linear [0, 1], stored as sqrt(c) in 11/11/10 bits ---------------------------------
// The square root spends the codes where the eye and the demodulating denoisers need them (dark
// colours); relative error of a channel c: at most 1 / (2^bits - 1) / sqrt(c) (0.16 % at c = 0.25
// with 11 bits), absolute at most 1 / (2^bits - 1).
RT_FN uint gbufferQuantize(float v, float levels) { return uint(clamp(v, 0.0f, 1.0f) * levels + 0.5f); }
RT_FN uint gbufferPackBaseColor(vec3 c) {
  uint r = gbufferQuantize(sqrt(max(c.x, 0.0f)), 2047.0f);
  uint g = gbufferQuantize(sqrt(max(c.y, 0.0f)), 2047.0f);
  uint b = gbufferQuantize(sqrt(max(c.z, 0.0f)), 1023.0f);
  return r | (g << 11u) | (b << 22u);
}
RT_FN vec3 gbufferUnpackBaseColor(uint p) {
  vec3 s = vec3(float(p & 0x7FFu) / 2047.0f, float((p >> 11u) & 0x7FFu) / 2047.0f, float(p >> 22u) / 1023.0f);
  return s * s;
}

// Coverage alpha in 8 bits, rounded up (never below the value it stores, so alpha >= cutoff stays true).
RT_FN uint gbufferPackAlpha(float a) { return min(uint(ceil(clamp(a, 0.0f, 1.0f) * 255.0f)), 255u); }
RT_FN float gbufferUnpackAlpha(uint p) { return float(p) / 255.0f; }

// ---- The targets ------------------------------------------------------------------------------

// Roughness and metalness round half up (gbufferQuantize), not with GLSL's packUnorm2x16, whose
// rounding of ties is left to the implementation: CPU and GPU then agree on every code.
RT_FN uvec4 gbufferPackSurface(float depth, vec3 normal, vec3 geoNormal, float roughness, float metalness) {
  return uvec4(floatBitsToUint(depth), gbufferPackUnitVector(normal), gbufferPackUnitVector(geoNormal),
               gbufferQuantize(roughness, 65535.0f) | (gbufferQuantize(metalness, 65535.0f) << 16u));
}
RT_FN float gbufferSurfaceDepth(uvec4 s) { return uintBitsToFloat(s.x); }
RT_FN vec3 gbufferSurfaceNormal(uvec4 s) { return gbufferUnpackUnitVector(s.y); }
RT_FN vec3 gbufferSurfaceGeoNormal(uvec4 s) { return gbufferUnpackUnitVector(s.z); }
RT_FN float gbufferSurfaceRoughness(uvec4 s) { return unpackUnorm2x16(s.w).x; }
RT_FN float gbufferSurfaceMetalness(uvec4 s) { return unpackUnorm2x16(s.w).y; }
// What a miss writes: depth 0 (no surface), normals +z, no material.
RT_FN uvec4 gbufferEmptySurface() { return uvec4(0u, 0u, 0u, 0u); }

// `instance` is gl_InstanceID (< kGBufferMaxInstances) or kGBufferNoInstance.
RT_FN uvec2 gbufferPackMaterial(vec3 baseColor, float alpha, uint instance) {
  return uvec2(gbufferPackBaseColor(baseColor), (instance & 0xFFFFFFu) | (gbufferPackAlpha(alpha) << 24u));
}
RT_FN vec3 gbufferMaterialBaseColor(uvec2 m) { return gbufferUnpackBaseColor(m.x); }
RT_FN float gbufferMaterialAlpha(uvec2 m) { return gbufferUnpackAlpha(m.y >> 24u); }
RT_FN uint gbufferMaterialInstance(uvec2 m) { return m.y & 0xFFFFFFu; }

// Emission is clamped to [0, kGBufferHalfMax] (no infinity from a firefly or an HDR sun);
// `materialSlot` is material index + 1 (0: no surface), < 65536.
RT_FN uvec2 gbufferPackShading(vec3 emission, uint materialSlot) {
  vec3 e = emission;
  if (isnan(e.x) || isnan(e.y) || isnan(e.z)) e = vec3(0.0f);
  e = clamp(e, vec3(0.0f), vec3(kGBufferHalfMax));
  return uvec2(packHalf2x16(vec2(e.x, e.y)), (packHalf2x16(vec2(e.z, 0.0f)) & 0xFFFFu) | (min(materialSlot, 0xFFFFu) << 16u));
}
RT_FN vec3 gbufferShadingEmission(uvec2 s) {
  vec2 rg = unpackHalf2x16(s.x);
  return vec3(rg.x, rg.y, unpackHalf2x16(s.y & 0xFFFFu).x);
}
RT_FN uint gbufferShadingMaterialSlot(uvec2 s) { return s.y >> 16u; }

// ---- Position from depth ------------------------------------------------------------------------

// The world position of the surface a pixel sees: the point at linear depth `depth` (camera
// units along cam.forward) on the primary ray through sample position `samplePos` (pixels: the
// pixel centre plus that frame's jitter), as gbuffer.rgen traced it. Its error is float rounding
// of the ray (a few ulps of the coordinates and of the distance), far below the ray offset of
// shared/shadow_ray.h (1e-4 of the coordinates), so rays leaving it do not hit its own surface.
RT_FN vec3 gbufferReconstructPosition(CameraData cam, vec2 samplePos, vec2 resolution, float depth) {
  vec3 origin;
  vec3 direction;
  cameraRay(cam, samplePos, resolution, origin, direction);
  float along = dot(direction, cam.forward);  // > 0 for every ray through the image
  return origin + direction * (depth / along);
}

// ---- Motion vectors ------------------------------------------------------------------------------

// Pixel `samplePos`'s motion vector: where its surface point was in last frame's image minus
// where it is now (pixels). `depth` and the position follow gbufferReconstructPosition;
// `prevWorldFromWorld` is the hit instance's (InstanceRecord; the identity for a static one).
// Where no surface was hit (depth 0) the view direction is reprojected at infinity, so only
// the camera's rotation moves it. Points behind last frame's camera give -1e9 (off screen).
RT_FN vec2 gbufferMotionVector(CameraData cam, CameraData prevCam, vec2 samplePos, vec2 resolution, float depth,
                               mat4 prevWorldFromWorld) {
  vec3 prevWorld;
  if (depth > 0.0f) {
    prevWorld = vec3(prevWorldFromWorld * vec4(gbufferReconstructPosition(cam, samplePos, resolution, depth), 1.0f));
  } else {
    vec3 origin;
    vec3 direction;
    cameraRay(cam, samplePos, resolution, origin, direction);
    prevWorld = prevCam.position + direction * 1e6f;
  }
  return cameraProject(prevCam, prevWorld, resolution) - samplePos;
}

RT_END_NAMESPACE
#endif
