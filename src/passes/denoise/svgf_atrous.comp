#version 460
// One level of SVGF's edge-avoiding a-trous wavelet filter (Schied et al. 2017, Section 4.3):
// a 5x5 B3-spline kernel h with taps 2^i pixels apart, weighted by w_z w_n w_l (Eqs. 3-5);
// colour c' = sum h w c / sum h w, variance Var' = sum h^2 w^2 Var / (sum h w)^2 (Eq. 2 and the
// text below it). Level 0 (step 1) also writes next frame's colour history (rgb its output, a the
// history length the reprojection stage left in the integrated image, which is level 0's own
// output image: each pixel reads its alpha before writing). The last level writes its output
// multiplied back by the albedo: the denoised lighting.
#include "passes/denoise/svgf_common.h"

// g_3x3(Var(l(p))): the 3x3 Gaussian of the variance around p, over pixels with a surface.
float prefilteredVariance(ivec2 pixel) {
  float sum = 0.0;
  float weightSum = 0.0;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      ivec2 q = pixel + ivec2(dx, dy);
      if (!inScreen(q) || !(gbufferDepth(q) > 0.0)) continue;
      float w = gaussian3Weight(dx) * gaussian3Weight(dy);
      sum += w * imageLoad(uAtrousIn, q).w;
      weightSum += w;
    }
  }
  return sum / weightSum;
}

void main() {
  ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  if (!inScreen(pixel)) return;
  vec4 centre = imageLoad(uAtrousIn, pixel);
  Guide guide = loadGuide(pixel);
  bool historyLevel = pc.stepSize == 1;
  float historyLength = historyLevel ? imageLoad(uIntegrated, pixel).w : 0.0;
  if (!guide.valid) {
    if (historyLevel) imageStore(uColorHistory, pixel, vec4(centre.xyz, 0.0));
    imageStore(uAtrousOut, pixel, pc.lastIteration != 0u ? vec4(centre.xyz, 1.0) : centre);  // already in half range
    return;
  }
  float l = luminance(centre.xyz);
  float stdDev = sqrt(max(prefilteredVariance(pixel), 0.0));

  vec3 colorSum = vec3(0.0);
  float varianceSum = 0.0;
  float weightSum = 0.0;
  for (int j = -2; j <= 2; ++j) {
    for (int i = -2; i <= 2; ++i) {
      ivec2 offset = ivec2(i, j) * pc.stepSize;
      ivec2 q = pixel + offset;
      if (!inScreen(q)) continue;
      float h = b3SplineWeight(i) * b3SplineWeight(j);
      vec4 cq = (i == 0 && j == 0) ? centre : imageLoad(uAtrousIn, q);
      float w = h * geometryWeight(guide, q, offset, pc.normalPower) *
                svgfLuminanceWeight(l, luminance(cq.xyz), stdDev, pc.sigmaLuminance);
      if (w <= 0.0) continue;
      colorSum += w * cq.xyz;
      varianceSum += w * w * cq.w;
      weightSum += w;
    }
  }
  // The centre tap has w = h(0) > 0.
  vec4 filtered = vec4(colorSum / weightSum, varianceSum / (weightSum * weightSum));
  filtered = toHalfRange(filtered);
  if (historyLevel) imageStore(uColorHistory, pixel, vec4(filtered.xyz, historyLength));
  imageStore(uAtrousOut, pixel, pc.lastIteration != 0u ? toHalfRange(vec4(filtered.xyz * albedoAt(pixel), 1.0)) : filtered);
}
