#version 460
// ReSTIR GI boiling filter (RTXDI's RTXDI_BoilingFilter on GI reservoirs), in place on the
// temporal output: each 16 x 16 pixel group averages the non-zero weights pHat(Y) W of its
// reservoirs (glsl/boiling_filter.glsl), and a reservoir whose weight exceeds that mean x
// boilingFilterMultiplier(boilingFilterStrength) (shared/resampling.h) is emptied, M included.
// The rare sample whose cached L_o(x_s) is far above its neighbourhood's (a path into a small,
// bright, inter-reflecting gap) then neither enters spatial reuse nor the next frame's history;
// spatial reuse fills the pixel from its neighbours (their pairwise weights sum to one against
// an empty canonical input). Biased: that light is lost wherever it is that rare.
#include "passes/restir/restir_io.h"
#include "passes/restir_gi/gi_bindings.glsl"
#include "glsl/boiling_filter.glsl"

layout(push_constant, scalar) uniform GiPushBlock { RestirGiConstants pc; };

layout(local_size_x = kBoilingFilterGroupSize, local_size_y = kBoilingFilterGroupSize) in;

void main() {
  ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  bool inside = inScreen(pixel);
  // Receivers that keep their own path sample (gi_bindings.glsl giSurfaceReuses) take no part:
  // nothing would fill them.
  bool reuses = inside && giSurfaceReuses(loadGiSurface(pixel), pc.lobes, pc.minReuseRoughness);
  float weight = reuses ? giReservoirBoilingWeight(loadGiReservoir(pc.inputSlice, pixel)) : 0.0;
  if (boilingFilterRejects(weight, pc.boilingFilterStrength) && reuses) {
    storeGiReservoir(pc.outputSlice, pixel, giReservoirEmpty());
  }
}
