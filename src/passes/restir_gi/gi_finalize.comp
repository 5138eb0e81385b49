#version 460
// ReSTIR GI initial sampling, second half (traces nothing): gi_initial.rgen's raw sample becomes
// the pixel's one-candidate reservoir, weighed at its receiver (shared/restir_gi.h
// giFinalizeRaw): target pHat = luminance(f |n.w| L_o) of the sample as stored, W = 1 / the
// source pdf. In place, in the slice gi-initial wrote.
#include "passes/restir/restir_io.h"  // kComputeGroupSize
#include "passes/restir_gi/gi_bindings.glsl"

layout(push_constant, scalar) uniform GiPushBlock { RestirGiConstants pc; };

layout(local_size_x = kComputeGroupSize, local_size_y = kComputeGroupSize) in;

void main() {
  ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  if (!inScreen(pixel)) return;
  GiSurface s = loadGiSurface(pixel);
  if (!giSurfaceValid(s)) return;  // gi-initial stored the empty reservoir
  uint i = pc.outputSlice * giPixelCount() + giPixelIndex(pixel);
  uGiReservoirs.r[i] = giReservoirPack(giFinalizeRaw(uGiReservoirs.r[i], s.r, pc.lobes));
}
