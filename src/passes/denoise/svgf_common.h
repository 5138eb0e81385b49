// GLSL only: SVGF's set kSetPass (denoise_io.h kSvgfBinding*) and the helpers the svgf_*.comp stages
// share. See svgf_pass.h for the stage order.
#ifndef RESTIR_SVGF_COMMON_H
#define RESTIR_SVGF_COMMON_H
#include "passes/denoise/denoise_common.h"

layout(local_size_x = kDenoiseGroupSize, local_size_y = kDenoiseGroupSize) in;

layout(set = kSetPass, binding = kSvgfBindingLighting, rgba32f) uniform readonly image2D uLighting;
layout(set = kSetPass, binding = kSvgfBindingPrevColor, rgba16f) uniform readonly image2D uPrevColor;
layout(set = kSetPass, binding = kSvgfBindingPrevMoments, rgba32f) uniform readonly image2D uPrevMoments;
layout(set = kSetPass, binding = kSvgfBindingMoments, rgba32f) uniform image2D uMoments;
layout(set = kSetPass, binding = kSvgfBindingIntegrated, rgba16f) uniform image2D uIntegrated;
layout(set = kSetPass, binding = kSvgfBindingDepth, rgba32ui) uniform uimage2D uGuide;
layout(set = kSetPass, binding = kSvgfBindingVariance, rgba32f) uniform writeonly image2D uVariance;
layout(set = kSetPass, binding = kSvgfBindingAtrousIn, rgba16f) uniform readonly image2D uAtrousIn;
layout(set = kSetPass, binding = kSvgfBindingAtrousOut, rgba16f) uniform writeonly image2D uAtrousOut;
layout(set = kSetPass, binding = kSvgfBindingOutput, rgba32f) uniform writeonly image2D uOutput;

layout(push_constant, scalar) uniform PushBlock { SvgfConstants pc; };

// The colour history and the a-trous levels are rgba16f (half the bandwidth of the 25-tap
// filter): values are clamped to the largest half, 65504, on the way in (demodulated lighting
// that large is a firefly; an infinity would spread over the filter window).
const float kHalfMax = 65504.0;
vec4 toHalfRange(vec4 v) { return min(v, vec4(kHalfMax)); }

// The per-pixel edge-stopping guide the reprojection stage writes for the later stages, one
// rgba32ui texel (16 bytes a tap, half of separate depth and normal images): x linear depth
// (float bits), y the absolute depth gradient (|dz/dx|, |dz/dy|) as half2, z the shading normal
// octahedral-encoded as snorm16 x 2, w 1 where there is a surface.
struct Guide {
  float depth;
  vec2 slope;
  vec3 normal;
  bool valid;
};

uvec4 packGuide(float depth, vec2 slope, vec3 normal) {
  return uvec4(floatBitsToUint(depth), packHalf2x16(slope), packSnorm2x16(octEncode(normal)), 1u);
}

Guide loadGuide(ivec2 q) {
  uvec4 g = imageLoad(uGuide, q);
  Guide r;
  r.depth = uintBitsToFloat(g.x);
  r.slope = unpackHalf2x16(g.y);
  r.normal = octDecode(unpackSnorm2x16(g.z));
  r.valid = g.w != 0u;
  return r;
}

// An upper bound of SVGF's |grad z(p) . (p - q)| (Eq. 3) from the per-pixel absolute depth
// gradient: |dz/dx| |dx| + |dz/dy| |dy|, with `offset` = q - p in pixels.
float depthChangeEstimate(Guide p, ivec2 offset) {
  return p.slope.x * abs(float(offset.x)) + p.slope.y * abs(float(offset.y));
}

// The joint depth x normal weight of SVGF Eqs. 3 and 4 between p and q.
float geometryWeight(Guide p, ivec2 q, ivec2 offset, float normalPower) {
  Guide g = loadGuide(q);
  if (!g.valid) return 0.0;
  return svgfDepthWeight(p.depth, g.depth, depthChangeEstimate(p, offset), pc.sigmaDepth) *
         normalWeight(p.normal, g.normal, normalPower);
}

#endif
