// GLSL-only: the ReSTIR GI pass's own set (restir_gi_io.h) and reservoir storage, for every GI
// stage (gi_initial.rgen includes it beside the path tracer; the others through gi_common.glsl).
#ifndef RESTIR_GI_BINDINGS_GLSL
#define RESTIR_GI_BINDINGS_GLSL

#include "shared/shared_defs.h"
#include "shared/restir_gi.h"
#include "glsl/gbuffer_access.glsl"
#include "passes/restir_gi/restir_gi_io.h"

layout(set = kSetPass, binding = kGiBindingReservoirs, scalar) buffer GiReservoirBuffer { PackedGiReservoir r[]; } uGiReservoirs;
layout(set = kSetPass, binding = kGiBindingLighting, rgba16f) uniform image2D uGiLighting;
layout(set = kSetPass, binding = kGiBindingIndirect, rgba16f) uniform writeonly image2D uGiIndirect;
layout(set = kSetPass, binding = kGiBindingDirect, rgba16f) uniform image2D uGiDirect;
layout(set = kSetPass, binding = kGiBindingDebug, rgba32f) uniform writeonly image2D uGiDebug;

uint giPixelIndex(ivec2 p) { return uint(p.y) * uint(uFrame.resolution.x) + uint(p.x); }
uint giPixelCount() { return uint(uFrame.resolution.x) * uint(uFrame.resolution.y); }

GiReservoir loadGiReservoir(uint slice, ivec2 p) {
  return giReservoirUnpack(uGiReservoirs.r[slice * giPixelCount() + giPixelIndex(p)]);
}

// The confidence alone (spatial reuse sums the neighbours' before it streams them).
float loadGiReservoirM(uint slice, ivec2 p) {
  float m = unpackHalf2x16(uGiReservoirs.r[slice * giPixelCount() + giPixelIndex(p)].radianceBM >> 16u).x;
  return isFiniteFloat(m) && m > 0.0 ? m : 0.0;
}

void storeGiReservoir(uint slice, ivec2 p, GiReservoir r) {
  uGiReservoirs.r[slice * giPixelCount() + giPixelIndex(p)] = giReservoirPack(r);
}

#endif
