// GLSL only: SVGF's set kSetPass (denoise_io.h kSvgfBinding*) and the helpers the svgf_*.comp stages
// share. See svgf_pass.h for the stage order.
#ifndef RESTIR_SVGF_COMMON_H
#define RESTIR_SVGF_COMMON_H
#include "passes/denoise/denoise_common.h"

layout(local_size_x = kDenoiseGroupSize, local_size_y = kDenoiseGroupSize) in;

layout(set = kSetPass, binding = kSvgfBindingLighting, rgba16f) uniform image2D uLighting;
layout(set = kSetPass, binding = kSvgfBindingPrevColor, rgba16f) uniform readonly image2D uPrevColor;
layout(set = kSetPass, binding = kSvgfBindingPrevMoments, rg16f) uniform readonly image2D uPrevMoments;
layout(set = kSetPass, binding = kSvgfBindingMoments, rg16f) uniform image2D uMoments;
layout(set = kSetPass, binding = kSvgfBindingIntegrated, rgba16f) uniform image2D uIntegrated;
layout(set = kSetPass, binding = kSvgfBindingVariance, rgba32f) uniform writeonly image2D uVariance;
layout(set = kSetPass, binding = kSvgfBindingAtrousIn, rgba16f) uniform readonly image2D uAtrousIn;
layout(set = kSetPass, binding = kSvgfBindingAtrousOut, rgba16f) uniform writeonly image2D uAtrousOut;
layout(set = kSetPass, binding = kSvgfBindingColor, rgba16f) uniform writeonly image2D uColorHistory;

layout(push_constant, scalar) uniform PushBlock { SvgfConstants pc; };

// The moment images hold shared/denoise.h's storage form (mu_1, sigma); these give raw moments
// (mu_1, mu_2).
vec2 loadMoments(ivec2 p) { return momentsFromStorage(imageLoad(uMoments, p).xy); }
vec2 loadPrevMoments(ivec2 p) { return momentsFromStorage(imageLoad(uPrevMoments, p).xy); }
void storeMoments(ivec2 p, vec2 mu) { imageStore(uMoments, p, vec4(momentsToStorage(mu), 0.0, 0.0)); }

// The variance AOV image is a 1 x 1 placeholder unless the caller asked for that AOV: it is
// written only inside its own size.
void storeVarianceAov(ivec2 p, vec4 v) {
  if (inImage(p, imageSize(uVariance))) imageStore(uVariance, p, v);
}

// The per-pixel edge-stopping guide: linear depth and shading normal from the G-buffer's surface
// target (one 16-byte load a tap), and at the centre pixel the absolute depth gradient
// (|dz/dx|, |dz/dy|) from its neighbours' depths, rounded to half floats as the guide image that
// held it before did.
struct Guide {
  float depth;
  vec2 slope;
  vec3 normal;
  bool valid;
};

// The one-sided depth difference of smaller magnitude towards +d and -d (0 without neighbours):
// at a depth edge, the side on the same surface.
float depthSlope(ivec2 pixel, float z, ivec2 d) {
  float best = 1e30;
  for (int s = -1; s <= 1; s += 2) {
    ivec2 q = pixel + s * d;
    if (!inScreen(q)) continue;
    float zq = gbufferDepth(q);
    if (zq > 0.0) best = min(best, abs(zq - z));
  }
  return best < 1e30 ? best : 0.0;
}

// Depth and normal of q only (what the taps need).
Guide loadGuideGeometry(ivec2 q) {
  uvec4 g = imageLoad(uGSurface, q);
  Guide r;
  r.depth = gbufferSurfaceDepth(g);
  r.slope = vec2(0.0);
  r.normal = gbufferSurfaceNormal(g);
  r.valid = r.depth > 0.0;
  return r;
}

Guide loadGuide(ivec2 q) {
  Guide r = loadGuideGeometry(q);
  if (r.valid) {
    vec2 slope = vec2(depthSlope(q, r.depth, ivec2(1, 0)), depthSlope(q, r.depth, ivec2(0, 1)));
    r.slope = unpackHalf2x16(packHalf2x16(slope));
  }
  return r;
}

// An upper bound of SVGF's |grad z(p) . (p - q)| (Eq. 3) from the per-pixel absolute depth
// gradient: |dz/dx| |dx| + |dz/dy| |dy|, with `offset` = q - p in pixels.
float depthChangeEstimate(Guide p, ivec2 offset) {
  return p.slope.x * abs(float(offset.x)) + p.slope.y * abs(float(offset.y));
}

// The joint depth x normal weight of SVGF Eqs. 3 and 4 between p and q.
float geometryWeight(Guide p, ivec2 q, ivec2 offset, float normalPower) {
  Guide g = loadGuideGeometry(q);
  if (!g.valid) return 0.0;
  return svgfDepthWeight(p.depth, g.depth, depthChangeEstimate(p, offset), pc.sigmaDepth) *
         normalWeight(p.normal, g.normal, normalPower);
}

#endif
