// GLSL-only glue of the GI reuse and shading stages (gi_temporal.rgen, gi_spatial.rgen,
// gi_shade.rgen): push constants, the reuse tests and visibility rays (the receivers are
// gi_bindings.glsl's). The maths is in shared/restir_gi.h and shared/resampling.h.
#ifndef RESTIR_GI_COMMON_GLSL
#define RESTIR_GI_COMMON_GLSL

#extension GL_EXT_ray_tracing : require
#include "shared/resampling.h"
#include "shared/rng.h"
#include "shared/shadow_ray.h"
#include "shared/camera.h"
#include "glsl/scene_access.glsl"
#include "glsl/ray_counter.glsl"
#include "passes/restir_gi/gi_bindings.glsl"

layout(push_constant, scalar) uniform GiPushBlock { RestirGiConstants pc; };

layout(location = kPayloadShadow) rayPayloadEXT uint shadowVisible;

// The reuse heuristic: b's depth within depthThreshold (relative) of expectedDepth and its
// shading normal within the angle of a's.
bool giSimilarSurface(GiSurface a, float expectedDepth, GiSurface b) {
  if (!giSurfaceValid(b)) return false;
  if (abs(b.depth - expectedDepth) > pc.depthThreshold * expectedDepth) return false;
  return dot(a.r.shading.normal, b.r.shading.normal) >= pc.normalThresholdCos;
}

// Whether a receiver takes part in reuse (gi_bindings.glsl).
bool giReuses(GiSurface s) { return giSurfaceReuses(s, pc.lobes, pc.minReuseRoughness); }

// Whether the sample of r may be shifted between receivers at a and b (both ways).
bool giShiftAllowed(vec3 a, vec3 b, GiReservoir r) {
  return giReservoirHasSample(r) &&
         giShiftValid(a, b, r.position, r.normal, pc.minDistance, pc.minCosine, pc.maxJacobian);
}

// 1 if nothing blocks the segment from receiver q to the sample point (shared/shadow_ray.h:
// both ends kept off their surfaces); alpha-masked geometry is tested by the any-hit shader.
bool giVisible(GiReceiver q, vec3 samplePosition) {
  vec3 d = samplePosition - q.position;
  float dist = length(d);
  if (!(dist > 0.0)) return false;
  ShadowRay ray = shadowRayTo(q.position, q.geoNormal, d / dist, dist);
  shadowVisible = 0u;
  countRay();
  traceRayEXT(uTlas, gl_RayFlagsTerminateOnFirstHitEXT | gl_RayFlagsSkipClosestHitShaderEXT, 0xFF, 0, 0, 0,
              ray.origin, 0.0, ray.direction, ray.tMax, kPayloadShadow);
  return shadowVisible != 0u;
}

// pHat_q(y) in solid angle, times V_q(y) in unbiased mode (whose targets include visibility;
// the biased mode's ignore it and trace nothing).
float giTargetReuse(GiReceiver q, GiReservoir r) {
  float t = giTarget(q, r, pc.lobes);
  if (t > 0.0 && pc.biasMode == kGiUnbiased && !giVisible(q, r.position)) return 0.0;
  return t;
}

#endif
