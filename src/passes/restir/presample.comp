#version 460
// Light presampling: fills lightTileCount x lightTileSize tile entries with independent draws
// from the source distribution, each with a copy of its compact light record (see restir_io.h).
#define RESTIR_COMPUTE
#include "passes/restir/restir_common.glsl"

layout(local_size_x = kPresampleGroupSize) in;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= pc.lightTileCount * pc.lightTileSize) return;
  Rng rng = rngInit(uvec2(i, 0u), pc.frameIndex, pc.passSeed);
  float pdf;
  uint light = sampleSourceLightWithPdf(rng, pdf);
  uTiles.entries[i].light = uCompactLights.lights[light];
  uTiles.entries[i].lightIndex = light;
  uTiles.entries[i].sourcePdf = pdf;
}
