// GLSL-only, ray-tracing stages: counts the rays this shader traces into its pass's slot of the
// ray counters (shared/ray_counters.h) in frames with uFrame.countRays set; a uniform branch
// otherwise. The including raygen shader defines RAY_COUNTER_SLOT first.
#ifndef RESTIR_RAY_COUNTER_GLSL
#define RESTIR_RAY_COUNTER_GLSL
#ifndef RAY_COUNTER_SLOT
#error "define RAY_COUNTER_SLOT (a kRayCounter* of shared/ray_counters.h) before the includes"
#endif
#include "shared/ray_counters.h"
#include "glsl/gbuffer_access.glsl"

layout(set = kSetScene, binding = kSceneBindingRayCounters) buffer RayCounterBuffer { uint count[]; } uRayCounters;

// Called once per traceRayEXT.
void countRay() {
  if (uFrame.countRays != 0u) atomicAdd(uRayCounters.count[RAY_COUNTER_SLOT], 1u);
}

#endif
