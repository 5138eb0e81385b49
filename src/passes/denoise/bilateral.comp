#version 460
// Joint bilateral filter of the lighting image: for each pixel the weighted mean over a
// (2 radius + 1)^2 window, weight = Gaussian(pixel distance) x Gaussian(world distance) x
// max(0, n . nq)^power, on the lighting demodulated by albedo (denoise.h), modulated back.
#include "passes/denoise/denoise_common.h"

layout(local_size_x = kDenoiseGroupSize, local_size_y = kDenoiseGroupSize) in;

layout(set = kSetPass, binding = kBilateralBindingInput, rgba16f) uniform readonly image2D uInput;
layout(set = kSetPass, binding = kBilateralBindingOutput, rgba16f) uniform writeonly image2D uOutput;

layout(push_constant, scalar) uniform PushBlock { BilateralConstants pc; };

vec3 demodulated(ivec2 q) {
  vec3 c = sanitize(imageLoad(uInput, q).xyz);
  return pc.demodulate != 0u ? c / albedoAt(q) : c;
}

void main() {
  ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  if (!inScreen(pixel)) return;
  float depth = gbufferDepth(pixel);
  if (!(depth > 0.0)) {
    imageStore(uOutput, pixel, toHalfRange(vec4(sanitize(imageLoad(uInput, pixel).xyz), 1.0)));
    return;
  }
  vec3 position = gbufferPosition(pixel);
  vec3 normal = gbufferNormal(pixel);
  float sigmaWorld = pc.sigmaPosition * depth;
  int r = min(pc.radius, int(kBilateralMaxRadius));
  vec3 sum = vec3(0.0);
  float weightSum = 0.0;
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      ivec2 q = pixel + ivec2(dx, dy);
      if (!inScreen(q)) continue;
      uvec4 gq = imageLoad(uGSurface, q);
      float dq = gbufferSurfaceDepth(gq);
      if (!(dq > 0.0)) continue;
      vec3 d = gbufferReconstructPosition(uFrame.camera, gbufferSamplePos(q), uFrame.resolution, dq) - position;
      float w = gaussianWeight(float(dx * dx + dy * dy), pc.sigmaSpatial) * gaussianWeight(dot(d, d), sigmaWorld) *
                normalWeight(normal, gbufferSurfaceNormal(gq), pc.normalPower);
      if (w <= 0.0) continue;
      sum += w * demodulated(q);
      weightSum += w;
    }
  }
  // The centre tap has weight 1, so weightSum >= 1.
  vec3 filtered = sum / weightSum;
  if (pc.demodulate != 0u) filtered *= albedoAt(pixel);
  imageStore(uOutput, pixel, toHalfRange(vec4(filtered, 1.0)));
}
