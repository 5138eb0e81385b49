#version 460
// SVGF variance estimation (Schied et al. 2017, Section 4.2): the luminance variance
// mu_2 - mu_1^2 of the temporally integrated moments; while the history is shorter than
// pc.spatialHistory frames, moments and colour are instead estimated over a 7x7 window with
// depth and normal edge-stopping (as the paper's "spatial fallback"). Writes the a-trous input
// (rgb colour, a variance) and the variance AOV (when asked for).
#include "passes/denoise/svgf_common.h"

// Luminance edge-stopping of the spatial estimate: no variance exists yet, so differences are
// measured relative to the centre's luminance (sigma = 10 as in Falcor's SVGF).
const float kSpatialLuminanceSigma = 10.0;

void main() {
  ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  if (!inScreen(pixel)) return;
  Guide guide = loadGuide(pixel);
  vec4 integrated = imageLoad(uIntegrated, pixel);
  vec2 moments = loadMoments(pixel);
  if (!guide.valid) {
    imageStore(uAtrousOut, pixel, toHalfRange(vec4(integrated.xyz, 0.0)));
    storeVarianceAov(pixel, vec4(0.0, 0.0, 0.0, 1.0));
    return;
  }
  float historyLength = integrated.w;
  vec3 color = integrated.xyz;
  float variance;
  if (historyLength < float(pc.spatialHistory)) {
    float l = luminance(color);
    vec3 colorSum = vec3(0.0);
    vec2 momentSum = vec2(0.0);
    float weightSum = 0.0;
    for (int dy = -3; dy <= 3; ++dy) {
      for (int dx = -3; dx <= 3; ++dx) {
        ivec2 offset = ivec2(dx, dy);
        ivec2 q = pixel + offset;
        if (!inScreen(q)) continue;
        float w = geometryWeight(guide, q, offset, pc.normalPower);
        if (w <= 0.0) continue;
        vec3 cq = imageLoad(uIntegrated, q).xyz;
        w *= svgfLuminanceWeight(l, luminance(cq), 1.0, kSpatialLuminanceSigma * max(l, 1e-3));
        colorSum += w * cq;
        momentSum += w * loadMoments(q);
        weightSum += w;
      }
    }
    // The centre tap has weight 1.
    color = colorSum / weightSum;
    momentSum /= weightSum;
    // Falcor's reference implementation boosts the variance of young histories (4 / length) so
    // the a-trous filter smooths them harder.
    variance = varianceFromMoments(momentSum.x, momentSum.y) * float(pc.spatialHistory) / max(historyLength, 1.0);
  } else {
    variance = varianceFromMoments(moments.x, moments.y);
  }
  imageStore(uAtrousOut, pixel, toHalfRange(vec4(color, variance)));
  storeVarianceAov(pixel, vec4(variance, historyLength, 0.0, 1.0));
}
