// The G-buffer's packed formats (shared/gbuffer_pack.h) on the CPU: round-trip error bounds of
// every field, exact values where the format promises them, the clamps, and the world position
// rebuilt from depth against a double-precision ray cast, including how far it lies from the
// true surface compared with the shadow-ray offset (no self-shadowing acne), and the motion
// vector rebuilt from depth against a double-precision reprojection.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "shared/gbuffer_pack.h"
#include "shared/shadow_ray.h"

namespace restir::shared {
namespace {

std::mt19937 gen(20240613);
float uniform(float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(gen); }
vec3 randomUnit() {
  for (;;) {
    vec3 v(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    const float l = length(v);
    if (l > 0.1f && l <= 1.0f) return v / l;
  }
}

// Octahedral snorm16: the angle between a unit vector and its decoded form is below 1e-4 rad
// everywhere on the sphere (the grid is 2 / 65534 = 3e-5 wide; the octahedral map stretches it
// about 2x: 6.4e-5 measured), the result is unit length, and the axes come back exactly.
TEST(SharedGBuffer, UnitVectorsRoundTripWithin1e4Radians) {
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const vec3 n = randomUnit();
    const vec3 d = gbufferUnpackUnitVector(gbufferPackUnitVector(n));
    ASSERT_NEAR(length(d), 1.0f, 1e-6f);
    // In double: acos of a float dot product near 1 cannot resolve angles below ~1e-3.
    const glm::dvec3 nd(n), dd(d);
    worst = std::max(worst, std::atan2(glm::length(glm::cross(nd, dd)), glm::dot(nd, dd)));
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(worst, 1e-6) << "16 bits cannot be exact everywhere: the test would not see a coarser format";
  for (const vec3 axis : {vec3(0, 0, 1), vec3(0, 0, -1), vec3(1, 0, 0), vec3(-1, 0, 0), vec3(0, 1, 0), vec3(0, -1, 0)}) {
    EXPECT_EQ(gbufferUnpackUnitVector(gbufferPackUnitVector(axis)), axis);
  }
}

// Base colour: sqrt-encoded 11/11/10 bits. The absolute error of a channel is at most half a
// code of the square root: |c' - c| <= (sqrt c + 1/(2L)) / L with L = 2^bits - 1; 0 and 1 are exact.
TEST(SharedGBuffer, BaseColorRoundTripWithinHalfASqrtCode) {
  for (int i = 0; i < 100000; ++i) {
    const vec3 c(uniform(0, 1), uniform(0, 1), uniform(0, 1));
    const vec3 d = gbufferUnpackBaseColor(gbufferPackBaseColor(c));
    const float levels[3] = {2047.0f, 2047.0f, 1023.0f};
    for (int k = 0; k < 3; ++k) {
      const float bound = (std::sqrt(c[k]) + 0.5f / levels[k]) / levels[k] + 1e-7f;
      ASSERT_LE(std::abs(d[k] - c[k]), bound) << "channel " << k << " value " << c[k];
    }
  }
  EXPECT_EQ(gbufferUnpackBaseColor(gbufferPackBaseColor(vec3(0.0f))), vec3(0.0f));
  EXPECT_EQ(gbufferUnpackBaseColor(gbufferPackBaseColor(vec3(1.0f))), vec3(1.0f));
  EXPECT_EQ(gbufferUnpackBaseColor(gbufferPackBaseColor(vec3(-1.0f, 2.0f, 0.5f))).x, 0.0f) << "clamped to [0, 1]";
  // Relative error at a mid-grey albedo: 0.16 % or less.
  const float grey = 0.18f;
  EXPECT_LT(std::abs(gbufferUnpackBaseColor(gbufferPackBaseColor(vec3(grey))).x - grey) / grey, 1.6e-3f);
}

// Alpha rounds up to 8 bits: never below the value, less than 1/255 above it.
TEST(SharedGBuffer, AlphaRoundsUpToEightBits) {
  for (int i = 0; i <= 100000; ++i) {
    const float a = float(i) / 100000.0f;
    const float d = gbufferMaterialAlpha(gbufferPackMaterial(vec3(0.5f), a, 7u));
    ASSERT_GE(d, a);
    ASSERT_LT(d - a, 1.0f / 255.0f + 1e-6f);
  }
}

// Surface: depth bit-exact, roughness and metalness within half a unorm16 code, the instance
// field keeps 24 bits next to alpha, and the shading target keeps the material slot exactly.
TEST(SharedGBuffer, SurfaceMaterialAndShadingFieldsRoundTrip) {
  for (int i = 0; i < 10000; ++i) {
    const float depth = std::ldexp(uniform(1.0f, 2.0f), int(gen() % 40) - 20);
    const float rough = uniform(0, 1), metal = uniform(0, 1);
    const uvec4 s = gbufferPackSurface(depth, randomUnit(), randomUnit(), rough, metal);
    ASSERT_EQ(gbufferSurfaceDepth(s), depth);
    ASSERT_LE(std::abs(gbufferSurfaceRoughness(s) - rough), 0.5f / 65535.0f + 1e-7f);
    ASSERT_LE(std::abs(gbufferSurfaceMetalness(s) - metal), 0.5f / 65535.0f + 1e-7f);
    const uint instance = uint(gen()) % kGBufferMaxInstances;
    const float alpha = uniform(0, 1);
    const uvec2 m = gbufferPackMaterial(vec3(0.25f), alpha, instance);
    ASSERT_EQ(gbufferMaterialInstance(m), instance);
    ASSERT_GE(gbufferMaterialAlpha(m), alpha);
    const uint slot = uint(gen()) % 65536u;
    const uvec2 t = gbufferPackShading(vec3(1.0f), slot);
    ASSERT_EQ(gbufferShadingMaterialSlot(t), slot);
    ASSERT_EQ(gbufferShadingEmission(t), vec3(1.0f));
  }
  EXPECT_EQ(gbufferMaterialInstance(gbufferPackMaterial(vec3(0.0f), 1.0f, kGBufferNoInstance)), kGBufferNoInstance);
  EXPECT_EQ(gbufferSurfaceDepth(gbufferEmptySurface()), 0.0f) << "a miss reads as no surface";
}

// Emission as half floats: relative error at most 2^-11 in the normal range, clamped to 65504
// (no infinity from a firefly or a sun), NaN stored as 0.
TEST(SharedGBuffer, EmissionIsHalfFloatClampedToTheHalfRange) {
  for (int i = 0; i < 100000; ++i) {
    const vec3 e(std::ldexp(uniform(1, 2), int(gen() % 28) - 14), uniform(0.001f, 60000.0f), uniform(0.5f, 1.0f));
    const vec3 d = gbufferShadingEmission(gbufferPackShading(e, 1u));
    for (int k = 0; k < 3; ++k) ASSERT_LE(std::abs(d[k] - e[k]), e[k] * std::ldexp(1.0f, -11)) << k;
  }
  const float inf = std::numeric_limits<float>::infinity();
  const vec3 big = gbufferShadingEmission(gbufferPackShading(vec3(1e6f, inf, 3.0f), 1u));
  EXPECT_EQ(big.x, kGBufferHalfMax);
  EXPECT_EQ(big.y, kGBufferHalfMax);
  EXPECT_EQ(big.z, 3.0f);
  EXPECT_EQ(gbufferShadingEmission(gbufferPackShading(vec3(std::nanf(""), 1.0f, 1.0f), 1u)), vec3(0.0f));
}

// A perspective camera at `eye` looking at `target` (the conventions of shared/camera.h).
CameraData lookAtCamera(vec3 eye, vec3 target, float fovY, float aspect) {
  CameraData c{};
  c.position = eye;
  c.forward = normalize(target - eye);
  c.right = normalize(cross(c.forward, vec3(0, 1, 0)));
  c.up = cross(c.right, c.forward);
  c.tanHalfFovY = std::tan(0.5f * fovY);
  c.aspect = aspect;
  c.orthographic = 0u;
  return c;
}

// A uniformly random sample position and where its primary ray meets the plane through p0
// with normal n, in double precision; false if the ray is within minCos of parallel to the
// plane or the plane is behind the camera.
bool randomPlaneHit(const CameraData& cam, vec2 resolution, glm::dvec3 n, glm::dvec3 p0, double minCos, vec2& samplePos,
                    glm::dvec3& hit) {
  samplePos = vec2(uniform(0, resolution.x), uniform(0, resolution.y));
  vec3 origin, direction;
  cameraRay(cam, samplePos, resolution, origin, direction);
  const glm::dvec3 o(origin), d(direction);
  const double denom = glm::dot(n, d);
  if (std::abs(denom) < minCos) return false;
  const double t = glm::dot(n, p0 - o) / denom;
  if (t <= 0.0) return false;
  hit = o + d * t;
  return true;
}

// Position from depth: for random cameras (near the origin and 1000 units away) and planes, the
// rebuilt point of every pixel lies within 1e-6 x its coordinates' size of the double-precision
// ray-plane intersection, so at most 1/100 of the ray offset scale (rayOffsetScale: 1e-4 of the
// coordinates) off the plane: an offset shadow ray from it starts on the lit side, even at
// grazing angles. The stored depth is what gbuffer.rgen writes (cameraLinearDepth of the hit).
TEST(SharedGBuffer, PositionFromDepthStaysFarInsideTheRayOffset) {
  const vec2 resolution(1920.0f, 1080.0f);
  double worstRelative = 0.0, worstOffsetFraction = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    const float scale = trial % 2 ? 1000.0f : 1.0f;
    const vec3 eye = scale * vec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
    const vec3 target = eye + vec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)) * scale + vec3(0, 0, 1e-3f);
    const CameraData cam = lookAtCamera(eye, target, uniform(0.3f, 1.5f), resolution.x / resolution.y);
    // A plane through a point in front of the camera, at a random (possibly grazing) angle.
    const glm::dvec3 n = glm::dvec3(randomUnit());
    const glm::dvec3 p0 = glm::dvec3(eye) + glm::dvec3(cam.forward) * double(uniform(0.5f, 20.0f) * scale);
    for (int k = 0; k < 200; ++k) {
      vec2 samplePos;
      glm::dvec3 hit;
      // Nearly parallel rays have no stable hit to compare with.
      if (!randomPlaneHit(cam, resolution, n, p0, 0.05, samplePos, hit)) continue;
      const float depth = cameraLinearDepth(cam, vec3(hit));
      const vec3 rebuilt = gbufferReconstructPosition(cam, samplePos, resolution, depth);
      const double size = std::max({1.0, std::abs(hit.x), std::abs(hit.y), std::abs(hit.z)});
      worstRelative = std::max(worstRelative, glm::length(glm::dvec3(rebuilt) - hit) / size);
      const double offPlane = std::abs(glm::dot(glm::dvec3(rebuilt) - hit, n));
      worstOffsetFraction = std::max(worstOffsetFraction, offPlane / double(rayOffsetScale(rebuilt)));
    }
  }
  EXPECT_LT(worstRelative, 1e-6);
  EXPECT_LT(worstOffsetFraction, 0.01) << "the rebuilt point must stay far inside the shadow-ray offset";
}

// Where a world point lands in a camera's image, in double precision (cameraProject's formula).
glm::dvec2 projectDouble(const CameraData& cam, glm::dvec3 world, glm::dvec2 resolution) {
  const glm::dvec3 v = world - glm::dvec3(cam.position);
  const double z = glm::dot(v, glm::dvec3(cam.forward));
  const double ndcX = glm::dot(v, glm::dvec3(cam.right)) / (z * cam.tanHalfFovY * cam.aspect);
  const double ndcY = -glm::dot(v, glm::dvec3(cam.up)) / (z * cam.tanHalfFovY);
  return {(ndcX + 1.0) * 0.5 * resolution.x, (ndcY + 1.0) * 0.5 * resolution.y};
}

// Motion vectors rebuilt from depth (gbufferMotionVector, what every pass and the Motion AOV
// use): for random camera moves and instance motions (prevWorldFromWorld built in double, as
// GpuScene does), each pixel's motion agrees with the double-precision reprojection of its
// true hit point within 0.01 px at 1920 x 1080; a static instance (the identity) moves with the
// camera alone; and a pixel without a surface moves with the camera's rotation only.
TEST(SharedGBuffer, MotionVectorFromDepthMatchesADoubleReprojection) {
  const vec2 resolution(1920.0f, 1080.0f);
  const glm::dvec2 res(resolution);
  double worst = 0.0, largest = 0.0;
  int compared = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const vec3 eye(uniform(-2, 2), uniform(-2, 2), uniform(4, 8));
    const CameraData cam = lookAtCamera(eye, vec3(uniform(-1, 1), uniform(-1, 1), 0), 0.8f, resolution.x / resolution.y);
    const vec3 prevEye = eye + vec3(uniform(-0.3f, 0.3f), uniform(-0.3f, 0.3f), uniform(-0.3f, 0.3f));
    const CameraData prev = lookAtCamera(prevEye, vec3(uniform(-1, 1), uniform(-1, 1), 0), 0.8f, resolution.x / resolution.y);
    // The instance: a plane z = 0 in object space; this frame's and last frame's placements.
    const bool still = trial % 4 == 0;
    const glm::dmat4 world = glm::translate(glm::dmat4(1.0), glm::dvec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1))) *
                             glm::rotate(glm::dmat4(1.0), double(uniform(-0.5f, 0.5f)), glm::dvec3(randomUnit()));
    const glm::dmat4 prevWorld =
        still ? world
              : glm::translate(glm::dmat4(1.0), glm::dvec3(uniform(-0.2f, 0.2f), uniform(-0.2f, 0.2f), uniform(-0.2f, 0.2f))) *
                    world * glm::rotate(glm::dmat4(1.0), double(uniform(-0.1f, 0.1f)), glm::dvec3(randomUnit()));
    const mat4 prevWorldFromWorld = still ? mat4(1.0f) : mat4(prevWorld * glm::inverse(world));
    const glm::dvec3 n = glm::normalize(glm::dvec3(glm::transpose(glm::inverse(world)) * glm::dvec4(0, 0, 1, 0)));
    const glm::dvec3 p0 = glm::dvec3(world * glm::dvec4(0, 0, 0, 1));
    for (int k = 0; k < 200; ++k) {
      vec2 samplePos;
      glm::dvec3 hit;
      if (!randomPlaneHit(cam, resolution, n, p0, 0.2, samplePos, hit)) continue;
      const glm::dvec3 prevHit = glm::dvec3(prevWorld * glm::inverse(world) * glm::dvec4(hit, 1.0));
      if (glm::dot(prevHit - glm::dvec3(prev.position), glm::dvec3(prev.forward)) < 0.5) continue;
      const glm::dvec2 expected = projectDouble(prev, prevHit, res) - glm::dvec2(samplePos);
      const vec2 m = gbufferMotionVector(cam, prev, samplePos, resolution, cameraLinearDepth(cam, vec3(hit)),
                                         prevWorldFromWorld);
      worst = std::max(worst, glm::length(glm::dvec2(m) - expected));
      largest = std::max(largest, glm::length(expected));
      ++compared;
    }
  }
  EXPECT_GT(compared, 10000);
  EXPECT_GT(largest, 50.0) << "the motions must be large enough to matter";
  EXPECT_LT(worst, 0.01) << "largest motion-vector error (pixels)";

  // No surface: the direction at infinity. A pure translation leaves it in place; a rotation
  // moves it as the double-precision projection of the same direction does.
  const CameraData cam = lookAtCamera(vec3(0, 0, 5), vec3(0, 0, 0), 0.8f, resolution.x / resolution.y);
  CameraData moved = cam;
  moved.position += vec3(0.5f, -0.2f, 0.3f);
  const vec2 centre(960.0f, 540.0f);  // the ray along forward, (0, 0, -1)
  const vec2 still = gbufferMotionVector(cam, moved, centre, resolution, 0.0f, mat4(1.0f));
  EXPECT_LT(glm::length(still), 1e-3f);
  const CameraData turned = lookAtCamera(vec3(0, 0, 5), vec3(0.3f, 0.1f, 0), 0.8f, resolution.x / resolution.y);
  const glm::dvec3 dir = glm::dvec3(0, 0, -1);
  const glm::dvec2 expected = projectDouble(turned, glm::dvec3(turned.position) + dir * 1e6, res) - glm::dvec2(centre);
  EXPECT_LT(glm::length(glm::dvec2(gbufferMotionVector(cam, turned, centre, resolution, 0.0f, mat4(1.0f))) - expected), 0.01);
  EXPECT_GT(glm::length(expected), 50.0);
}

}  // namespace
}  // namespace restir::shared
