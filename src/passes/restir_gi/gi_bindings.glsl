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

// gi-initial's raw sample (shared/restir_gi.h kGiRawSample), in two writes: where the first
// bounce landed and its source pdf, as soon as the path tracer finds it (so none of it stays live
// across the rest of the path's traces), and then L_o(x_s) with the marker.
void storeGiRawHit(uint slice, ivec2 p, vec3 position, vec3 normal, float sourcePdf) {
  uint i = slice * giPixelCount() + giPixelIndex(p);
  uGiReservoirs.r[i].position = position;
  uGiReservoirs.r[i].normal = gbufferPackUnitVector(normal);
  uGiReservoirs.r[i].W = sourcePdf;
}
void storeGiRawRadiance(uint slice, ivec2 p, bool hit, vec3 radiance) {
  uint i = slice * giPixelCount() + giPixelIndex(p);
  uvec2 l = giPackRadianceM(radiance, 1.0);
  uGiReservoirs.r[i].targetPdf = hit ? kGiRawSample : kGiRawNone;
  uGiReservoirs.r[i].radianceRG = l.x;
  uGiReservoirs.r[i].radianceBM = l.y;
}

// ---- Receivers ----------------------------------------------------------------------------------

struct GiSurface {
  GiReceiver r;
  float depth;  // linear depth along its frame's camera (0 = no surface)
};

GiSurface makeGiSurface(GBufferSurface g, vec3 cameraPos) {
  GiSurface s;
  s.r.position = g.position;
  s.depth = g.depth;
  s.r.geoNormal = g.geoNormal;
  s.r.viewDir = normalize(cameraPos - g.position);
  s.r.shading.normal = g.normal;
  s.r.shading.roughness = g.roughness;
  s.r.shading.metalness = g.metalness;
  s.r.shading.baseColor = g.baseColor;
  return s;
}

GiSurface loadGiSurface(ivec2 p) { return makeGiSurface(gbufferSurface(p), uFrame.camera.position); }

GiSurface loadPrevGiSurface(ivec2 p) { return makeGiSurface(gbufferPrevSurface(p), uFrame.prevGBufferCamera.position); }

bool giSurfaceValid(GiSurface s) { return s.depth > 0.0; }

// Whether a receiver takes part in reuse: with the specular lobe on, surfaces smoother than
// minReuseRoughness keep their own sample (their lobe is too narrow for a neighbour's x_s to
// land in it; the pixel's estimate is then the path tracer's).
bool giSurfaceReuses(GiSurface s, uint lobes, float minReuseRoughness) {
  return (lobes & kLobeSpecular) == 0u || s.r.shading.roughness >= minReuseRoughness;
}

#endif
