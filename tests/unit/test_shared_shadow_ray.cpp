// SharedShadowRay.*: shaders/shared/shadow_ray.h, the segments every shadow ray on the GPU
// traces. Checked in double precision on the float results: the start lies above the receiver,
// the end stays on the receiver's side of the light's plane and close to the target.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "shared/sampling.h"
#include "shared/shadow_ray.h"

namespace restir::shared {
namespace {

struct Dvec { double x, y, z; };
Dvec d(vec3 v) { return {v.x, v.y, v.z}; }
double ddot(Dvec a, Dvec b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Dvec dsub(Dvec a, Dvec b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Dvec dend(const ShadowRay& r) {  // origin + direction * tMax
  return {double(r.origin.x) + double(r.direction.x) * r.tMax, double(r.origin.y) + double(r.direction.y) * r.tMax,
          double(r.origin.z) + double(r.direction.z) * r.tMax};
}

vec3 randomUnit(std::mt19937& g) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  float z = 1.0f - 2.0f * u(g), phi = 6.2831853f * u(g), r = std::sqrt(std::max(0.0f, 1.0f - z * z));
  return vec3(r * std::cos(phi), r * std::sin(phi), z);
}

// Random receiver/light pairs facing each other at many scales, distances and angles (both
// cosines at least 0.05, the receiver a few offsets from the light's plane): every segment starts above the receiver, ends in front of the light's
// plane, and ends within its stated shortening of the target.
TEST(SharedShadowRay, EndsStayOffBothSurfaces) {
  std::mt19937 g(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  int tested = 0;
  for (float scale : {1.0f, 5.0f, 100.0f, 3000.0f}) {
    for (int i = 0; i < 20000; ++i) {
      vec3 p = (vec3(u(g), u(g), u(g)) * 2.0f - 1.0f) * scale;
      vec3 ng = randomUnit(g);
      vec3 wi = randomUnit(g);
      if (dot(ng, wi) < 0.05f) continue;
      float dist = scale * std::pow(10.0f, -3.0f + 3.0f * u(g));  // 1e-3 .. 1 of the scene's size
      vec3 target = p + wi * dist;
      vec3 nl = randomUnit(g);
      if (dot(nl, wi) > 0.0f) nl = -nl;  // the light faces the receiver
      if (-dot(nl, wi) < 0.05f) continue;
      // The receiver at least a few pushes from the light's plane (closer, the push itself can
      // cross the plane: surfaces in contact, which no offset separates).
      if (dist * -dot(nl, wi) < 4.0f * (rayOffsetScale(p) + rayOffsetScale(target))) continue;
      ShadowRay r = shadowRayTo(p, ng, wi, dist);
      ASSERT_NEAR(length(r.direction), 1.0f, 1e-6f);
      ASSERT_GT(r.tMax, 0.0f);
      const Dvec end = dend(r);
      // Above the receiver: the origin by most of its push, the end by the light's height.
      EXPECT_GT(ddot(d(ng), dsub(d(r.origin), d(p))), 0.5 * rayOffsetScale(p)) << "scale " << scale << " #" << i;
      EXPECT_GT(ddot(d(ng), dsub(end, d(p))), 0.0) << "scale " << scale << " #" << i;
      // In front of the light's plane (on the receiver's side), not through it.
      EXPECT_GT(ddot(d(nl), dsub(end, d(target))), 0.0) << "scale " << scale << " #" << i;
      // Close to the target: within the shortening (relative + the target's offset) and the push.
      const Dvec gap = dsub(end, d(target));
      const double bound = 2.0 * (kShadowEpsilon * dist + rayOffsetScale(target) + rayOffsetScale(p));
      EXPECT_LT(std::sqrt(ddot(gap, gap)), bound) << "scale " << scale << " #" << i;
      ++tested;
    }
  }
  EXPECT_GT(tested, 20000);
}

// CornellBox's configuration: the ceiling (y = 4.95, normal down) 0.274 m above the top face of
// the emissive slab (y = 4.676, 3 m x 3 m, normal up). Every segment to a point of the face must
// end above the face. The construction this header replaced (origin pushed along the normal,
// direction and length of the unpushed segment) ends below it for most points: the test would
// catch its return.
TEST(SharedShadowRay, CeilingAboveEmissiveSlab) {
  std::mt19937 g(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const vec3 p(0.45f, 4.95f, 0.792f), ng(0.0f, -1.0f, 0.0f);
  const float lightY = 4.676189f;
  int oldThrough = 0;
  const int n = 10000;
  for (int i = 0; i < n; ++i) {
    vec3 target(-1.5f + 3.0f * u(g), lightY, -1.5f + 3.0f * u(g));
    vec3 delta = target - p;
    float dist = length(delta);
    vec3 wi = delta / dist;
    ShadowRay r = shadowRayTo(p, ng, wi, dist);
    EXPECT_GT(dend(r).y, double(lightY)) << "#" << i;
    // The old segment: origin pushed, direction wi, t_max = dist (1 - 1e-4) - push.
    double eps = rayOffsetScale(p);
    double oldEndY = double(p.y) - eps + double(wi.y) * (dist * (1.0 - 1e-4) - eps);
    if (oldEndY <= lightY) ++oldThrough;
  }
  EXPECT_GT(oldThrough, n / 2);
}

// Rays leaving a surface start on the side of the normal, by the offset scale.
TEST(SharedShadowRay, OffsetOriginIsOnTheNormalSide) {
  for (float s : {0.0f, 0.5f, 1.0f, 10.0f, 1e4f}) {
    vec3 p(s, -s, 0.5f * s);
    vec3 n = normalize(vec3(1.0f, 2.0f, -2.0f));
    vec3 o = offsetRayOrigin(p, n);
    EXPECT_NEAR(dot(o - p, n), rayOffsetScale(p), 1e-3f * rayOffsetScale(p) + 1e-6f * s);
    EXPECT_GE(rayOffsetScale(p), 1e-4f);
  }
}

}  // namespace
}  // namespace restir::shared
