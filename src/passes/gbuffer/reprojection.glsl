// GLSL only: finding last frame's pixels that saw the surface a pixel sees now, for the passes
// that keep per-pixel history (SVGF's temporal accumulation, composite's reprojected
// accumulation). Last frame's G-buffer is set kSetPrevGBuffer (glsl/gbuffer_access.glsl).
//
// A tap q of last frame is consistent when it had a surface, of the same instance, at the depth
// the current point had from last frame's camera (relative tolerance), with a similar normal.
// The taps are the bilinear footprint of the reprojected position, renormalised over the
// consistent ones; where none is (thin features, edges), an equal-weight mean of the consistent
// taps of the 3x3 neighbourhood (Schied et al. 2017, Section 4.1; the fallback as in their
// reference implementation).
#ifndef RESTIR_REPROJECTION_GLSL
#define RESTIR_REPROJECTION_GLSL
#include "shared/camera.h"
#include "glsl/gbuffer_access.glsl"

struct ReprojectionTaps {
  ivec2 pixel[9];
  float weight[9];  // sum to 1 over the first `count`
  int count;        // 0: no history for this pixel
};

// Whether last frame's pixel q saw the surface at expectedDepth with this normal and instance.
bool historyConsistent(ivec2 q, float expectedDepth, vec3 normal, uint instance, float depthTolerance,
                       float normalCosTolerance) {
  if (any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, ivec2(uFrame.resolution)))) return false;
  uvec4 prevSurface = imageLoad(uPrevGSurface, q);
  float prevDepth = gbufferSurfaceDepth(prevSurface);
  if (prevDepth <= 0.0) return false;
  if (gbufferPrevInstance(q) != instance) return false;
  if (abs(prevDepth - expectedDepth) > depthTolerance * expectedDepth) return false;
  return dot(normal, gbufferSurfaceNormal(prevSurface)) >= normalCosTolerance;
}

// The history taps of `pixel`, whose surface is at world `position` with shading `normal` on
// `instance`, seen in last frame through motion vector `motion` (pixels; glsl/gbuffer_access.glsl).
ReprojectionTaps reprojectionTaps(ivec2 pixel, vec3 position, vec3 normal, uint instance, vec2 motion,
                                  float depthTolerance, float normalCosTolerance) {
  ReprojectionTaps t;
  t.count = 0;
  // The depth last frame's camera saw this point at (a moving instance's motion undone).
  float expectedDepth = gbufferExpectedPrevDepth(position, instance);
  if (!(expectedDepth > 0.0)) return t;
  // The history holds pixel areas (texel q covers q + [0, 1)^2), so the lookup is where this
  // pixel's centre was: the motion vector is measured from the jittered sample, but over a
  // fraction of a pixel the motion field is smooth, so centre + motion (not sample + motion,
  // which would resample the history at a random sub-pixel offset every frame and blur it).
  vec2 prevPos = vec2(pixel) + vec2(0.5) + motion;
  vec2 f = prevPos - vec2(0.5);
  ivec2 base = ivec2(floor(f));
  vec2 frac = f - vec2(base);
  float sum = 0.0;
  for (int j = 0; j <= 1; ++j) {
    for (int i = 0; i <= 1; ++i) {
      ivec2 q = base + ivec2(i, j);
      float w = (i == 0 ? 1.0 - frac.x : frac.x) * (j == 0 ? 1.0 - frac.y : frac.y);
      if (w <= 0.0 || !historyConsistent(q, expectedDepth, normal, instance, depthTolerance, normalCosTolerance)) continue;
      t.pixel[t.count] = q;
      t.weight[t.count] = w;
      sum += w;
      ++t.count;
    }
  }
  if (sum < 0.01) {
    t.count = 0;
    sum = 0.0;
    ivec2 centre = ivec2(floor(prevPos));
    for (int j = -1; j <= 1; ++j) {
      for (int i = -1; i <= 1; ++i) {
        ivec2 q = centre + ivec2(i, j);
        if (!historyConsistent(q, expectedDepth, normal, instance, depthTolerance, normalCosTolerance)) continue;
        t.pixel[t.count] = q;
        t.weight[t.count] = 1.0;
        sum += 1.0;
        ++t.count;
      }
    }
  }
  for (int k = 0; k < t.count; ++k) t.weight[k] /= sum;
  return t;
}

#endif
