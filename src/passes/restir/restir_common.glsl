// GLSL-only glue of the direct-lighting stages: the pass's bindings, G-buffer surfaces (current and
// previous frame), light selection from the source distribution, the target function pHat,
// reservoir storage and (in ray-tracing stages) shadow rays. The maths lives in shared/*.h.
#ifndef RESTIR_COMMON_GLSL
#define RESTIR_COMMON_GLSL

#include "shared/shared_defs.h"
#include "shared/alias_table.h"
#include "shared/shadow_ray.h"
#include "shared/brdf.h"
#include "shared/bsdf_sampling.h"
#include "shared/reservoir.h"
#include "shared/rng.h"
#include "glsl/gbuffer_access.glsl"
#include "glsl/scene_access.glsl"
#include "passes/restir/restir_io.h"

layout(set = kSetPass, binding = kLightBindingReservoirs, scalar) buffer ReservoirBuffer { PackedReservoir r[]; } uReservoirs;
layout(set = kSetPass, binding = kLightBindingLighting, rgba16f) uniform writeonly image2D uLighting;
layout(set = kSetPass, binding = kLightBindingDebug, rgba32f) uniform writeonly image2D uDebug;
layout(set = kSetPass, binding = kLightBindingDirect, rgba16f) uniform writeonly image2D uDirect;
layout(set = kSetPass, binding = kLightBindingTiles, scalar) buffer TileBuffer { PresampledLight entries[]; } uTiles;
layout(set = kSetPass, binding = kLightBindingCompactLights, scalar) readonly buffer CompactLightBuffer { CompactLight lights[]; } uCompactLights;

layout(push_constant, scalar) uniform PushBlock { DirectLightingConstants pc; };

// ---- Surfaces ---------------------------------------------------------------------------------

struct GSurface {
  vec3 position;  // world
  float depth;    // linear depth along its frame's camera (0 = no surface)
  vec3 geoNormal;
  vec3 viewDir;   // unit, surface to that frame's camera
  ShadingSurface shading;
};

bool surfaceValid(GSurface s) { return s.depth > 0.0; }

GSurface makeSurface(GBufferSurface g, vec3 cameraPos) {
  GSurface s;
  s.position = g.position;
  s.depth = g.depth;
  s.geoNormal = g.geoNormal;
  s.viewDir = normalize(cameraPos - g.position);
  s.shading.normal = g.normal;
  s.shading.roughness = g.roughness;
  s.shading.metalness = g.metalness;
  s.shading.baseColor = g.baseColor;
  return s;
}

GSurface loadSurface(ivec2 p) { return makeSurface(gbufferSurface(p), uFrame.camera.position); }

GSurface loadPrevSurface(ivec2 p) { return makeSurface(gbufferPrevSurface(p), uFrame.prevGBufferCamera.position); }

// The reuse heuristic: a neighbour's surface is "the same kind of surface" when its depth is
// within depthThreshold (relative) of `expectedDepth` and its normal within the angle.
bool similarSurface(GSurface a, float expectedDepth, GSurface b) {
  if (!surfaceValid(b)) return false;
  if (abs(b.depth - expectedDepth) > pc.depthThreshold * expectedDepth) return false;
  return dot(a.shading.normal, b.shading.normal) >= pc.normalThresholdCos;
}

// ---- Lights -----------------------------------------------------------------------------------

// sourceLightPdf, sampleSourceLight, evaluateLightAt: the candidate source distribution and
// the evaluation of a light sample.
#include "glsl/light_source.glsl"

// The light sample (record l, uv) at surface s: the unshadowed contribution.
LightEval evaluateLightRecord(GSurface s, LightRecord l, vec2 uv) {
  if (!surfaceValid(s)) return noLightEval();
  return evaluateLightAt(s.position, s.geoNormal, s.shading, s.viewDir, l, uv);
}

// The target pHat_s(y) of light sample (lightIndex, uv) at surface s, with what it needs: the
// light's compact record (shared/light_packing.h), i.e. its exact geometry, its emission
// rounded to fp16 and no emissive texture. Every stage that evaluates pHat for resampling
// weights, W and MIS weights (initial, temporal, spatial, their visibility variants) calls this
// one function, so they agree on pHat; the contribution f that shade multiplies by W is
// evaluateLightExact's. It is a valid target: wherever f > 0 (the textured emission > 0 in
// some channel) the untextured factor is > 0 there, fp16 keeps it > 0, and the geometry is the
// same, so pHat > 0. pHat is rounded to the grid the packed reservoir stores
// (shared/reservoir.h reservoirRoundTargetPdf, which keeps positive values positive): the
// cached pHat a later stage unpacks is then exactly the one its weights were computed with.
LightEval evaluateLight(GSurface s, uint lightIndex, vec2 uv) {
  if (lightIndex >= pc.lightCount) return noLightEval();
  LightEval e = evaluateLightRecord(s, compactLightExpand(uCompactLights.lights[lightIndex]), uv);
  e.targetPdf = reservoirRoundTargetPdf(e.targetPdf);
  return e;
}

// The exact contribution f_s(y) (without visibility) of light sample (lightIndex, uv): the full
// record, emissive texture included. Only shade uses it.
LightEval evaluateLightExact(GSurface s, uint lightIndex, vec2 uv) {
  if (lightIndex >= pc.lightCount) return noLightEval();
  return evaluateLightRecord(s, uLights.lights[lightIndex], uv);
}

// ---- Reservoir storage ------------------------------------------------------------------------

uint pixelIndex(ivec2 p) { return uint(p.y) * uint(uFrame.resolution.x) + uint(p.x); }
uint pixelCount() { return uint(uFrame.resolution.x) * uint(uFrame.resolution.y); }

Reservoir loadReservoir(uint slice, ivec2 p) {
  return reservoirUnpack(uReservoirs.r[slice * pixelCount() + pixelIndex(p)]);
}

void storeReservoir(uint slice, ivec2 p, Reservoir r) {
  uReservoirs.r[slice * pixelCount() + pixelIndex(p)] = reservoirPack(r);
}

// ---- Shadow rays (ray-tracing stages only) ----------------------------------------------------

#ifndef RESTIR_COMPUTE
#include "glsl/ray_counter.glsl"
layout(location = kPayloadShadow) rayPayloadEXT uint shadowVisible;

// 1 if nothing blocks the segment from the surface at `position` to the light point
// position + wi * dist (shared/shadow_ray.h: both ends kept off their surfaces). Alpha-masked
// geometry is tested by the any-hit shader.
bool traceVisibility(vec3 position, vec3 geoNormal, vec3 wi, float dist) {
  ShadowRay ray = shadowRayTo(position, geoNormal, wi, dist);
  shadowVisible = 0u;
  countRay();
  traceRayEXT(uTlas, gl_RayFlagsTerminateOnFirstHitEXT | gl_RayFlagsSkipClosestHitShaderEXT, 0xFF, 0, 0, 0,
              ray.origin, 0.0, ray.direction, ray.tMax, kPayloadShadow);
  return shadowVisible != 0u;
}
#endif

#endif
