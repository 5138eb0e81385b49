#version 460
// Boiling filter (RTXDI's RTXDI_BoilingFilter), in place on one reservoir slice: each 16 x 16
// pixel group averages the non-zero weights pHat(Y) W of its reservoirs in shared memory, and a
// reservoir whose weight exceeds that mean x boilingFilterMultiplier(boilingFilterStrength)
// (shared/resampling.h) is replaced by the pixel's initial reservoir of this frame: the rare
// high-weight sample goes, so it cannot spread through the history and spatial reuse, and the
// pixel keeps this frame's own RIS sample and confidence. Runs on the temporal output (the
// next frame's history) when the strength is > 0.
#define RESTIR_COMPUTE
#include "passes/restir/restir_common.glsl"
#include "glsl/boiling_filter.glsl"

layout(local_size_x = kBoilingFilterGroupSize, local_size_y = kBoilingFilterGroupSize) in;

void main() {
  ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  bool inside = inScreen(pixel);
  float weight = inside ? reservoirBoilingWeight(loadReservoir(pc.inputSlice, pixel)) : 0.0;
  if (boilingFilterRejects(weight, pc.boilingFilterStrength) && inside) {
    storeReservoir(pc.outputSlice, pixel, loadReservoir(pc.initialSlice, pixel));
  }
}
