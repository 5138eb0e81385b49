#version 460
// SVGF temporal accumulation (Schied et al. 2017, Section 4.1): reprojects last frame's colour
// history and luminance moments through the motion vectors (passes/gbuffer/reprojection.glsl
// rejects taps whose previous surface differs in instance, depth or normal), and blends with
// this frame's demodulated lighting by Eq. 1. Also writes the edge-stopping guide
// (depth, depth gradient, normal; svgf_common.h) the later stages read.
#include "passes/denoise/svgf_common.h"
#include "passes/gbuffer/reprojection.glsl"

// The one-sided depth difference of smaller magnitude towards +d and -d (0 without neighbours):
// at a depth edge, the side on the same surface.
float depthSlope(ivec2 pixel, float z, ivec2 d) {
  float best = 1e30;
  for (int s = -1; s <= 1; s += 2) {
    ivec2 q = pixel + s * d;
    if (!inScreen(q)) continue;
    vec4 pq = imageLoad(uPosition, q);
    if (hasSurface(pq)) best = min(best, abs(pq.w - z));
  }
  return best < 1e30 ? best : 0.0;
}

void main() {
  ivec2 pixel = ivec2(gl_GlobalInvocationID.xy);
  if (!inScreen(pixel)) return;
  vec4 position = imageLoad(uPosition, pixel);
  vec3 lighting = sanitize(imageLoad(uLighting, pixel).xyz);
  if (!hasSurface(position)) {
    imageStore(uGuide, pixel, uvec4(0u));
    imageStore(uIntegrated, pixel, toHalfRange(vec4(lighting, 1.0)));
    imageStore(uMoments, pixel, vec4(0.0));
    return;
  }
  float z = position.w;

  vec3 color = lighting / albedoAt(pixel);
  float l = luminance(color);
  vec2 moments = vec2(l, l * l);

  vec3 normal = imageLoad(uNormal, pixel).xyz;
  imageStore(uGuide, pixel, packGuide(z, vec2(depthSlope(pixel, z, ivec2(1, 0)), depthSlope(pixel, z, ivec2(0, 1))), normal));
  vec4 motion = imageLoad(uMotion, pixel);
  vec3 prevColor = vec3(0.0);
  vec3 prevMoments = vec3(0.0);  // mu_1, mu_2, history length
  bool hasHistory = false;
  if (pc.historyValid != 0u) {
    ReprojectionTaps taps = reprojectionTaps(pixel, position.xyz, normal, motion, pc.depthTolerance, pc.normalTolerance);
    for (int k = 0; k < taps.count; ++k) {
      prevColor += taps.weight[k] * imageLoad(uPrevColor, taps.pixel[k]).xyz;
      prevMoments += taps.weight[k] * imageLoad(uPrevMoments, taps.pixel[k]).xyz;
    }
    hasHistory = taps.count > 0;
  }
  float historyLength = 1.0;
  if (hasHistory) {
    historyLength = min(prevMoments.z + 1.0, pc.maxHistory);
    // Eq. 1, for the colour and the two moments.
    color = mix(prevColor, color, temporalAlpha(historyLength, pc.temporalAlpha));
    moments = mix(prevMoments.xy, moments, temporalAlpha(historyLength, pc.momentsAlpha));
  }
  imageStore(uIntegrated, pixel, toHalfRange(vec4(color, 1.0)));
  imageStore(uMoments, pixel, vec4(moments, historyLength, 0.0));
}
