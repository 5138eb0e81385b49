#version 460
// Composite: colour = primary-hit emission + lighting, then accumulation:
// - mean (still view): the running mean of the frames since the last change, per pixel;
// - reprojected (moving camera or instances): an exponential moving average whose history is
//   last frame's accumulation reprojected through the motion vectors (passes/gbuffer/
//   reprojection.glsl drops taps of other surfaces); the weight of a new frame is 1/n for the
//   n frames of history a pixel has, at least 1 / maxHistory, so it starts as a mean and
//   settles at the history weight.
// The accumulation holds (mean, frames); non-finite values are written as black.
#include "shared/shared_defs.h"
#include "glsl/gbuffer_access.glsl"
#include "passes/composite/composite_io.h"

layout(local_size_x = kCompositeGroupSize, local_size_y = kCompositeGroupSize) in;

layout(set = kSetPass, binding = kCompositeBindingLighting, rgba16f) uniform readonly image2D uLighting;
layout(set = kSetPass, binding = kCompositeBindingAccum, rgba32f) uniform writeonly image2D uAccum;
layout(set = kSetPass, binding = kCompositeBindingHistory, rgba32f) uniform readonly image2D uHistory;

#include "passes/gbuffer/reprojection.glsl"

layout(push_constant, scalar) uniform PushBlock { CompositeConstants pc; };

bool finite3(vec3 v) { return !(any(isnan(v)) || any(isinf(v))); }

void main() {
  ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  if (any(greaterThanEqual(pixel, ivec2(uFrame.resolution)))) return;
  vec3 color = gbufferEmission(pixel) + imageLoad(uLighting, pixel).xyz;
  if (!finite3(color)) color = vec3(0.0);
  if (pc.accumulateMode == kAccumulateMean) {
    float n = float(pc.accumulatedFrames) + 1.0;
    if (pc.accumulatedFrames > 0u) color = mix(imageLoad(uHistory, pixel).xyz, color, 1.0 / n);
    imageStore(uAccum, pixel, vec4(color, n));
  } else if (pc.accumulateMode == kAccumulateReprojected) {
    GBufferSurface s = gbufferSurface(pixel);
    vec3 history = vec3(0.0);
    float n = 0.0;
    if (pc.historyValid != 0u && s.depth > 0.0) {
      ReprojectionTaps taps = reprojectionTaps(pixel, s.position, s.normal, s.instance, gbufferMotionOf(pixel, s.depth, s.instance),
                                               pc.depthTolerance, pc.normalCosTolerance);
      for (int k = 0; k < taps.count; ++k) {
        vec4 h = imageLoad(uHistory, taps.pixel[k]);
        history += taps.weight[k] * h.xyz;
        n += taps.weight[k] * h.w;
      }
    }
    n = min(n + 1.0, pc.maxHistory);
    if (n > 1.0) color = mix(history, color, 1.0 / n);
    imageStore(uAccum, pixel, vec4(color, n));
  }
  imageStore(uColor, pixel, toHalfRange(vec4(color, 1.0)));
}
