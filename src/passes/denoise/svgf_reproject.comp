#version 460
// SVGF temporal accumulation (Schied et al. 2017, Section 4.1): reprojects last frame's colour
// history and luminance moments through the motion vectors (passes/gbuffer/reprojection.glsl
// rejects taps whose previous surface differs in instance, depth or normal), and blends with
// this frame's demodulated lighting by Eq. 1. Writes the integrated colour with the history
// length in alpha over the lighting image (each pixel reads its own lighting first), and the moments.
#include "passes/denoise/svgf_common.h"
#include "passes/gbuffer/reprojection.glsl"

void main() {
  ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  if (!inScreen(pixel)) return;
  GBufferSurface s = gbufferSurface(pixel);
  vec3 lighting = sanitize(imageLoad(uLighting, pixel).xyz);
  if (!(s.depth > 0.0)) {
    imageStore(uIntegrated, pixel, toHalfRange(vec4(lighting, 0.0)));
    storeMoments(pixel, vec2(0.0));
    return;
  }
  float z = s.depth;

  vec3 color = lighting / albedoAt(pixel);
  float l = luminance(color);
  vec2 moments = vec2(l, l * l);

  vec3 normal = s.normal;
  vec3 prevColor = vec3(0.0);
  float prevLength = 0.0;        // the colour history's alpha
  vec2 prevMoments = vec2(0.0);  // mu_1, mu_2
  bool hasHistory = false;
  if (pc.historyValid != 0u) {
    ReprojectionTaps taps = reprojectionTaps(pixel, s.position, normal, s.instance, gbufferMotionOf(pixel, s.depth, s.instance),
                                             pc.depthTolerance, pc.normalTolerance);
    for (int k = 0; k < taps.count; ++k) {
      vec4 history = imageLoad(uPrevColor, taps.pixel[k]);
      prevColor += taps.weight[k] * history.xyz;
      prevLength += taps.weight[k] * history.w;
      prevMoments += taps.weight[k] * loadPrevMoments(taps.pixel[k]);
    }
    hasHistory = taps.count > 0;
  }
  float historyLength = 1.0;
  if (hasHistory) {
    historyLength = min(prevLength + 1.0, pc.maxHistory);
    // Eq. 1, for the colour and the two moments.
    color = mix(prevColor, color, temporalAlpha(historyLength, pc.temporalAlpha));
    moments = mix(prevMoments, moments, temporalAlpha(historyLength, pc.momentsAlpha));
  }
  imageStore(uIntegrated, pixel, toHalfRange(vec4(color, historyLength)));
  storeMoments(pixel, moments);
}
