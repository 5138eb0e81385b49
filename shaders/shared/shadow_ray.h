// Rays leaving a surface, and shadow rays between a surface point and a point on a light, with
// both ends kept off the surfaces they start and end on. Shared so the CPU tests check the exact
// segments the GPU traces.
//
// A shadow ray must start above the receiver (or it hits the receiver) and stop before the
// light's surface (or it hits the emitter it is testing; with a closed emitter such as a box,
// always). Pushing the origin along the receiver's normal moves the start off the surface, but
// the ray must then be aimed from that pushed origin at the target: keeping the unpushed
// direction shifts the whole segment sideways by the push, and where receiver and light face
// each other that carries the far end through the light's plane (a ceiling 0.27 m above an
// emissive slab saw none of it; docs/quality.md). pbrt-v4 (Interaction::SpawnRayTo) does the
// same: offset origin, direction to the target, t_max = 1 - ShadowEpsilon.
#ifndef RESTIR_SHADOW_RAY_H
#define RESTIR_SHADOW_RAY_H
#include "shared_defs.h"

RT_BEGIN_NAMESPACE

// Distance a ray origin is pushed off a surface at p (world units): relative to the size of
// the coordinates, since float spacing grows with them; 1e-4 of them, at least 1e-4.
RT_FN float rayOffsetScale(vec3 p) { return 1e-4f * max(1.0f, max(abs(p.x), max(abs(p.y), abs(p.z)))); }

// Relative shortening of a shadow segment at its light end (pbrt's ShadowEpsilon).
RT_CONST float kShadowEpsilon = 1e-4f;

// The origin of a ray leaving a surface at `position` on the side `geoNormal` points to.
RT_FN vec3 offsetRayOrigin(vec3 position, vec3 geoNormal) { return position + geoNormal * rayOffsetScale(position); }

struct ShadowRay {
  vec3 origin;     // pushed off the receiver along its geometric normal
  float tMax;      // parametric end (direction is unit: world units), short of the target
  vec3 direction;  // unit, from origin towards the target
  float pad;
};

// The shadow segment from a receiver at `position` with geometric normal `geoNormal` (on the
// side the light is) to the light point position + wi * dist. It ends short of the target by
// kShadowEpsilon of its length plus the target's own offset scale, along the segment itself.
// tMax is 0 when the two ends are closer than that (nothing to test).
RT_FN ShadowRay shadowRayTo(vec3 position, vec3 geoNormal, vec3 wi, float dist) {
  ShadowRay r;
  r.origin = offsetRayOrigin(position, geoNormal);
  vec3 target = position + wi * dist;
  vec3 segment = target - r.origin;
  float len = length(segment);
  r.direction = len > 0.0f ? segment / len : wi;
  r.tMax = max(len * (1.0f - kShadowEpsilon) - rayOffsetScale(target), 0.0f);
  r.pad = 0.0f;
  return r;
}

RT_END_NAMESPACE
#endif
