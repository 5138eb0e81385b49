// SharedLights.*: shaders/shared/lights.h on hand-built LightRecords (point, spot, range,
// directional, triangle), area sampling of triangles, the irradiance from an emissive square
// against its closed form, and scene::buildLightList on a small hand-made scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "common/test_stats.h"
#include "scene/light_list.h"
#include "shared/lights.h"
#include "shared/rng.h"

namespace restir::shared {
namespace {

using restir::test::chiSquaredCritical1e4;

constexpr double kPiD = 3.14159265358979323846;

void expectVecNear(vec3 a, vec3 b, float relTol, const char* what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], relTol * std::max(std::abs(b[c]), 1e-30f) + 1e-30f) << what << " [" << c << "]";
}

LightRecord pointLight(vec3 position, vec3 intensity, float range = 0.0f) {
  LightRecord l{};
  l.type = kLightPoint;
  l.p0 = position;
  l.emission = intensity;
  l.range = range;
  l.emissiveTexture = -1;
  return l;
}

LightRecord triangleLight(vec3 p0, vec3 p1, vec3 p2, vec3 Le, bool doubleSided) {
  LightRecord l{};
  l.type = kLightTriangle;
  l.p0 = p0;
  l.p1 = p1;
  l.p2 = p2;
  l.emission = Le;
  l.area = 0.5f * length(cross(p1 - p0, p2 - p0));
  l.uv0 = vec2(0.0f, 0.0f);
  l.uv1 = vec2(1.0f, 0.0f);
  l.uv2 = vec2(0.0f, 1.0f);
  l.emissiveTexture = -1;
  l.doubleSided = doubleSided ? 1u : 0u;
  return l;
}

TEST(SharedLights, PointLightGivesIntensityOverDistanceSquared) {
  const vec3 x(0.5f, -1.0f, 2.0f);
  const vec3 I(10.0f, 20.0f, 30.0f);
  for (float d : {0.1f, 1.0f, 3.0f, 50.0f}) {
    const LightRecord l = pointLight(x + vec3(0.0f, d, 0.0f), I);
    const LightPoint p = lightPointFromRandom(l, vec2(0.3f, 0.7f));
    EXPECT_EQ(p.position, l.p0);
    EXPECT_EQ(p.normal, vec3(0.0f));
    vec3 wi;
    float dist;
    const vec3 e = lightIncident(l, p, l.emission, x, wi, dist);
    expectVecNear(e, I / (d * d), 1e-5f, "point I/d^2");
    expectVecNear(wi, vec3(0.0f, 1.0f, 0.0f), 1e-6f, "point wi");
    EXPECT_NEAR(dist, d, 1e-6f * d);
    EXPECT_EQ(lightPointPdf(l, 0.25f), 0.25f);
  }
}

TEST(SharedLights, SpotMatchesPointInsideInnerConeZeroOutsideOuterSmoothBetween) {
  LightRecord spot{};
  spot.type = kLightSpot;
  spot.p0 = vec3(0.0f, 2.0f, 0.0f);
  spot.p1 = vec3(0.0f, -1.0f, 0.0f);
  const double inner = 0.3, outer = 0.6;
  spot.cosInner = float(std::cos(inner));
  spot.cosOuter = float(std::cos(outer));
  spot.emission = vec3(5.0f, 4.0f, 3.0f);
  LightRecord point = pointLight(spot.p0, spot.emission);
  int between = 0;
  for (int i = 0; i <= 200; ++i) {
    const double theta = 0.9 * i / 200.0;  // angle off the spot axis, up to 0.9 rad
    const vec3 x(float(2.0 * std::tan(theta)), 0.0f, 0.0f);
    vec3 wiS, wiP;
    float dS, dP;
    const vec3 es = lightIncident(spot, lightPointFromRandom(spot, vec2(0.5f)), spot.emission, x, wiS, dS);
    const vec3 ep = lightIncident(point, lightPointFromRandom(point, vec2(0.5f)), point.emission, x, wiP, dP);
    EXPECT_EQ(wiS, wiP);
    // KHR_lights_punctual reference: t = clamp((cos - cosOuter) / (cosInner - cosOuter), 0, 1),
    // attenuation t^2, computed here in double from the angle.
    const double cosT = std::cos(theta);
    const double t = std::clamp((cosT - std::cos(outer)) / (std::cos(inner) - std::cos(outer)), 0.0, 1.0);
    if (theta < inner - 1e-4) {
      expectVecNear(es, ep, 1e-6f, "inside the inner cone");
    } else if (theta > outer + 1e-4) {
      EXPECT_EQ(es, vec3(0.0f)) << "outside the outer cone, theta " << theta;
    } else {
      ++between;
      // Float cos of an angle near the cone has error ~1e-7; d(t^2)/dcos <= 2 / (cosI - cosO)
      // ~ 16, so 1e-5 absolute on the factor covers it.
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(es[c], ep[c] * t * t, 1e-5 * ep[c] + 1e-7) << "theta " << theta;
    }
  }
  EXPECT_GT(between, 50);
}

TEST(SharedLights, RangeWindowFollowsKhrFormula) {
  const vec3 I(1.0f, 2.0f, 3.0f);
  for (float range : {0.0f, 5.0f}) {
    for (float d : {0.5f, 2.5f, 4.9f, 5.0f, 6.0f, 100.0f}) {
      const LightRecord l = pointLight(vec3(0.0f, d, 0.0f), I, range);
      vec3 wi;
      float dist;
      const vec3 e = lightIncident(l, lightPointFromRandom(l, vec2(0.0f)), l.emission, vec3(0.0f), wi, dist);
      double window = 1.0;
      if (range > 0.0f) {
        const double r = double(d) / range;
        const double w = std::clamp(1.0 - r * r * r * r, 0.0, 1.0);
        window = w * w;
      }
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(e[c], I[c] * window / (double(d) * d), 1e-5 * I[c] / (double(d) * d)) << "range " << range << " d " << d;
      }
      if (range > 0.0f && d >= range) {
        EXPECT_EQ(e, vec3(0.0f));
      }
    }
  }
  EXPECT_EQ(rangeWindow(0.0f, 1e9f), 1.0f);
}

TEST(SharedLights, DirectionalGivesIlluminanceFromReverseDirection) {
  LightRecord l{};
  l.type = kLightDirectional;
  l.p1 = normalize(vec3(1.0f, -2.0f, 0.5f));
  l.emission = vec3(3.0f, 2.0f, 1.0f);
  const LightPoint p = lightPointFromRandom(l, vec2(0.1f, 0.9f));
  expectVecNear(p.position, -l.p1 * kDirectionalDistance, 1e-6f, "directional position");
  for (vec3 x : {vec3(0.0f), vec3(100.0f, -3.0f, 7.0f)}) {
    vec3 wi;
    float dist;
    const vec3 e = lightIncident(l, p, l.emission, x, wi, dist);
    EXPECT_EQ(e, l.emission);
    EXPECT_EQ(wi, -l.p1);
    EXPECT_EQ(dist, kDirectionalDistance);
  }
  EXPECT_EQ(lightPointPdf(l, 0.5f), 0.5f);
}

// The environment: the sample's uv are map coordinates (drawn by the map's alias table on the
// GPU), the direction is the map's (shared/environment.h) turned by the record's rotation
// p2 = (cos, 0, sin); radiance L arrives whatever the receiver; a constant (1x1) map's density is
// pLight / 4 pi per steradian; not a delta light; power pi L x the cross-section.
TEST(SharedLights, EnvironmentSampleIsTheMapDirectionOfItsUv) {
  LightRecord l{};
  l.type = kLightEnvironment;
  l.emission = vec3(2.0f, 1.0f, 0.5f);
  const float degrees = 90.0f;
  const float radians = degrees * float(kPiD) / 180.0f;
  l.p2 = vec3(std::cos(radians), 0.0f, std::sin(radians));
  EnvironmentMapInfo info{};
  info.width = 8;
  info.height = 4;
  info.intensity = 1.0f;
  info.rotationCos = l.p2.x;
  info.rotationSin = l.p2.z;
  Rng rng = rngInit(uvec2(3, 4), 5, 6);
  for (int i = 0; i < 1000; ++i) {
    const vec2 u(rngNext(rng), rngNext(rng));
    const LightPoint p = lightPointFromRandom(l, u);
    vec3 wi;
    float dist;
    const vec3 x = i % 2 ? vec3(0.0f) : vec3(10.0f, -3.0f, 2.0f);
    const vec3 e = lightIncident(l, p, l.emission, x, wi, dist);
    ASSERT_EQ(e, l.emission);
    ASSERT_EQ(dist, kDirectionalDistance);
    const vec3 expected = environmentDirectionFromUv(info, u);
    ASSERT_NEAR(wi.x, expected.x, 1e-5f);
    ASSERT_NEAR(wi.y, expected.y, 1e-5f);
    ASSERT_NEAR(wi.z, expected.z, 1e-5f);
  }
  // At +90 degrees the map's centre column (u = 1/2) on the horizon looks along -X.
  const vec3 centre = lightPointFromRandom(l, vec2(0.5f, 0.5f)).position * (1.0f / kDirectionalDistance);
  EXPECT_NEAR(centre.x, -1.0f, 1e-5f);
  EXPECT_NEAR(centre.y, 0.0f, 1e-5f);
  EXPECT_NEAR(centre.z, 0.0f, 1e-5f);
  EXPECT_FLOAT_EQ(lightPointPdf(l, 0.5f), float(0.5 / (4.0 * kPiD)));
  EXPECT_FALSE(lightIsDelta(l));
  EXPECT_FLOAT_EQ(lightPower(l, 3.0f), luminance(l.emission) * float(kPiD) * 3.0f);
}

TEST(SharedLights, TriangleGivesRadianceTimesCosineOverDistanceSquaredFromTheFront) {
  // In the plane y = 1, counter-clockwise seen from below: normal -y (faces down).
  const vec3 a(0.0f, 1.0f, 0.0f), b(1.0f, 1.0f, 0.0f), c(0.0f, 1.0f, 1.0f);
  const vec3 Le(2.0f, 1.0f, 0.5f);
  const LightRecord single = triangleLight(a, b, c, Le, false);
  const LightRecord twoSided = triangleLight(a, b, c, Le, true);
  Rng rng = rngInit(uvec2(3, 4), 0, 0);
  for (int i = 0; i < 1000; ++i) {
    const vec2 u(rngNext(rng), rngNext(rng));
    const LightPoint p = lightPointFromRandom(single, u);
    EXPECT_NEAR(p.normal.y, -1.0f, 1e-6f);
    // A receiver below (front side) and one above (back side), anywhere in a 4 m box.
    const vec3 below(4.0f * rngNext(rng) - 2.0f, -2.0f * rngNext(rng), 4.0f * rngNext(rng) - 2.0f);
    const vec3 above = below + vec3(0.0f, 3.0f, 0.0f);
    for (vec3 x : {below, above}) {
      const vec3 dv = p.position - x;
      const double d2 = double(dot(dv, dv));
      const double cosY = std::abs(double(dv.y)) / std::sqrt(d2);  // |n . wi| with n = -y
      vec3 wi;
      float dist;
      const vec3 eS = lightIncident(single, p, Le, x, wi, dist);
      expectVecNear(wi, normalize(dv), 1e-5f, "triangle wi");
      EXPECT_NEAR(dist, std::sqrt(d2), 1e-5 * std::sqrt(d2));
      const vec3 eD = lightIncident(twoSided, p, Le, x, wi, dist);
      for (int k = 0; k < 3; ++k) {
        const double expected = Le[k] * cosY / d2;
        EXPECT_NEAR(eD[k], expected, 1e-4 * expected + 1e-9) << "double-sided";
        if (x.y < 1.0f) {
          EXPECT_NEAR(eS[k], expected, 1e-4 * expected + 1e-9) << "front";
        } else {
          EXPECT_EQ(eS[k], 0.0f) << "back of a single-sided triangle";
        }
      }
    }
  }
  EXPECT_FLOAT_EQ(lightPointPdf(single, 0.25f), 0.25f / 0.5f);
}

TEST(SharedLights, TrianglePointsAreUniformByArea) {
  // An oblique triangle; uv0..2 = (0,0), (1,0), (0,1), so texcoord = (b1, b2).
  const vec3 p0(0.3f, -1.0f, 2.0f), p1(2.0f, 0.5f, 1.0f), p2(-0.5f, 1.5f, 3.0f);
  const LightRecord l = triangleLight(p0, p1, p2, vec3(1.0f), false);
  const vec3 n = normalize(cross(p1 - p0, p2 - p0));
  const int samples = 160000;
  const int N = 4;  // N^2 = 16 congruent sub-triangles of the barycentric grid, each 1/16
  std::vector<double> cells(2 * N * N, 0.0);
  double sb[3] = {0, 0, 0}, sb2[3] = {0, 0, 0}, sb4[3] = {0, 0, 0};
  Rng rng = rngInit(uvec2(17, 23), 5, 1);
  for (int i = 0; i < samples; ++i) {
    const vec2 u(rngNext(rng), rngNext(rng));
    const LightPoint p = lightPointFromRandom(l, u);
    const double b1 = p.texcoord.x, b2 = p.texcoord.y, b0 = 1.0 - b1 - b2;
    ASSERT_GE(b1, 0.0);
    ASSERT_GE(b2, 0.0);
    ASSERT_GE(b0, -1e-6);
    ASSERT_LT(length(p.position - (p0 + float(b1) * (p1 - p0) + float(b2) * (p2 - p0))), 1e-5f);
    ASSERT_LT(length(p.normal - n), 1e-6f);
    const double bs[3] = {b0, b1, b2};
    for (int k = 0; k < 3; ++k) sb[k] += bs[k], sb2[k] += bs[k] * bs[k], sb4[k] += bs[k] * bs[k] * bs[k] * bs[k];
    // Sub-triangle of the N x N barycentric grid: cell (i1, i2) holds a lower triangle when
    // i1 + i2 <= N - 1 and an upper one when i1 + i2 <= N - 2 (N(N+1)/2 + N(N-1)/2 = N^2).
    const int i1 = std::min(N - 1, int(b1 * N)), i2 = std::min(N - 1, int(b2 * N));
    const bool upper = i1 + i2 <= N - 2 && (b1 * N - i1) + (b2 * N - i2) >= 1.0;
    ASSERT_LE(i1 + i2, N - 1) << b1 << " " << b2;
    const int slot = (upper ? N * N : 0) + i1 * N + i2;
    cells[size_t(slot)] += 1;
  }
  double chi2 = 0;
  const double expected = double(samples) / (N * N);
  int nonEmpty = 0;
  for (int i1 = 0; i1 < N; ++i1) {
    for (int i2 = 0; i2 < N; ++i2) {
      for (int upper = 0; upper < 2; ++upper) {
        const double c = cells[size_t((upper ? N * N : 0) + i1 * N + i2)];
        if (i1 + i2 > N - 1 - upper) continue;
        chi2 += (c - expected) * (c - expected) / expected;
        ++nonEmpty;
      }
    }
  }
  ASSERT_EQ(nonEmpty, N * N);
  EXPECT_LT(chi2, chiSquaredCritical1e4(N * N - 1));
  for (int k = 0; k < 3; ++k) {
    const double mean = sb[k] / samples;
    const double var = (sb2[k] - samples * mean * mean) / (samples - 1);
    EXPECT_NEAR(mean, 1.0 / 3.0, 5 * std::sqrt(var / samples)) << "E[b" << k << "]";
    // Each b_k ~ Beta(1, 2) under uniform area sampling: E[b^2] = 1/6.
    const double mean2 = sb2[k] / samples;
    const double var2 = (sb4[k] - samples * mean2 * mean2) / (samples - 1);
    EXPECT_NEAR(mean2, 1.0 / 6.0, 5 * std::sqrt(var2 / samples)) << "E[b" << k << "^2]";
  }
  EXPECT_FLOAT_EQ(lightPointPdf(l, 0.5f), 0.5f / l.area);
}

// Irradiance on the axis of an a x b rectangle at height h, from its centre below, radiance Le:
// four corner rectangles (a/2 x b/2) each with the form factor
// F = 1/(2 pi) [X/sqrt(1+X^2) atan(Y/sqrt(1+X^2)) + Y/sqrt(1+Y^2) atan(X/sqrt(1+Y^2))],
// X = a/(2h), Y = b/(2h); E = pi Le x 4 F.
double rectangleIrradiance(double Le, double a, double b, double h) {
  const double X = a / (2 * h), Y = b / (2 * h);
  const double sx = std::sqrt(1 + X * X), sy = std::sqrt(1 + Y * Y);
  return Le * 2.0 * (X / sx * std::atan(Y / sx) + Y / sy * std::atan(X / sy));
}

TEST(SharedLights, RectangleIrradianceFormulaMatchesQuadrature) {
  // E = integral over the rectangle of Le cos_x cos_y / r^2 dA = Le h^2 / (x^2 + y^2 + h^2)^2;
  // 2000 x 2000 midpoint cells: error ~ cell^2 / 24 x |f''| ~ 1e-8.
  for (double h : {1.0, 0.5, 2.0}) {
    const int n = 2000;
    double sum = 0;
    for (int i = 0; i < n; ++i) {
      const double x = -0.5 + (i + 0.5) / n;
      for (int j = 0; j < n; ++j) {
        const double y = -0.5 + (j + 0.5) / n;
        const double r2 = x * x + y * y + h * h;
        sum += h * h / (r2 * r2);
      }
    }
    EXPECT_NEAR(sum / (double(n) * n), rectangleIrradiance(1.0, 1.0, 1.0, h), 1e-6) << "h " << h;
  }
  // The value the analytic scene AnalyticLightTests/EmissiveSquareOverPlane checks: L = E / pi.
  EXPECT_NEAR(rectangleIrradiance(1.0, 1.0, 1.0, 1.0) / kPiD, 0.23946, 5e-6);
}

TEST(SharedLights, EmissiveSquareIrradianceByAreaSamplingMatchesClosedForm) {
  // Unit square at y = 1 over [-0.5, 0.5]^2 in x, z, facing down; receiver at the origin, normal +y.
  const vec3 a(-0.5f, 1.0f, -0.5f), b(0.5f, 1.0f, -0.5f), c(0.5f, 1.0f, 0.5f), d(-0.5f, 1.0f, 0.5f);
  // Counter-clockwise seen from below (normal -y): (a, b, c) has cross((1,0,0), (1,0,1)) = (0,-1,0).
  const LightRecord tris[2] = {triangleLight(a, b, c, vec3(1.0f), false), triangleLight(a, c, d, vec3(1.0f), false)};
  ASSERT_NEAR(lightPointFromRandom(tris[0], vec2(0.5f)).normal.y, -1.0f, 1e-6f);
  ASSERT_NEAR(lightPointFromRandom(tris[1], vec2(0.5f)).normal.y, -1.0f, 1e-6f);
  const vec3 x(0.0f), nx(0.0f, 1.0f, 0.0f);
  const int samples = 200000;
  Rng rng = rngInit(uvec2(1, 2), 3, 4);
  double sum = 0, sum2 = 0;
  for (int i = 0; i < samples; ++i) {
    const int t = rngNext(rng) < 0.5f ? 0 : 1;  // each triangle with pLight = 1/2
    const LightPoint p = lightPointFromRandom(tris[t], vec2(rngNext(rng), rngNext(rng)));
    vec3 wi;
    float dist;
    const vec3 e = lightIncident(tris[t], p, tris[t].emission, x, wi, dist);
    const double v = double(e.x) * std::max(0.0f, dot(nx, wi)) / double(lightPointPdf(tris[t], 0.5f));
    sum += v;
    sum2 += v * v;
  }
  const double mean = sum / samples;
  const double se = std::sqrt((sum2 - samples * mean * mean) / (samples - 1) / samples);
  const double truth = rectangleIrradiance(1.0, 1.0, 1.0, 1.0);
  EXPECT_NEAR(mean, truth, 5 * se) << "se " << se;
  EXPECT_NEAR(mean / kPiD, 0.23946, 5 * se / kPiD + 5e-6);  // Lambertian radiance E / pi
}

}  // namespace
}  // namespace restir::shared

namespace restir::scene {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Scene::environment adds one record, last, with the radiance as its emission.
TEST(SharedLights, BuildLightListAppendsTheEnvironment) {
  Scene scene;
  PunctualLight point;
  point.type = PunctualLight::Type::Point;
  point.intensity = 1;
  scene.punctualLights = {point};
  scene.environment = {0.5f, 1.0f, 2.0f};
  const LightList list = buildLightList(scene);
  ASSERT_EQ(list.lights.size(), 2u);
  EXPECT_EQ(list.environmentIndex, 1u);
  EXPECT_EQ(list.lights[1].type, shared::kLightEnvironment);
  EXPECT_EQ(list.lights[1].emission, scene.environment);
  EXPECT_GT(list.power[1], 0.0f);
  scene.environment = glm::vec3(0.0f);
  EXPECT_EQ(buildLightList(scene).environmentIndex, shared::kInvalidLight);
}

// Scene::environmentMap replaces the constant: its record's emission is intensity x the map's
// average radiance (so a constant map has the power of the constant form), p2 carries the
// rotation, and a black map adds no light.
TEST(SharedLights, BuildLightListTakesTheEnvironmentMapsPowerAndRotation) {
  Scene constant;
  constant.environment = glm::vec3(0.5f, 1.0f, 2.0f);
  const LightList reference = buildLightList(constant);
  Scene mapped;
  mapped.environmentMap = std::make_shared<EnvironmentMap>(
      16u, 8u, std::vector<glm::vec3>(16 * 8, glm::vec3(0.25f, 0.5f, 1.0f)), "constant.hdr");
  mapped.environmentMap->setIntensity(2.0f);
  mapped.environmentMap->setRotationDegrees(30.0f);
  const LightList list = buildLightList(mapped);
  ASSERT_EQ(list.lights.size(), 1u);
  EXPECT_EQ(list.environmentIndex, 0u);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(list.lights[0].emission[c], constant.environment[c], 1e-5f * 2.0f) << c;
  EXPECT_NEAR(list.power[0], reference.power[0], 1e-5f * reference.power[0]);
  EXPECT_NEAR(list.lights[0].p2.x, std::cos(kPi / 6.0), 1e-6);
  EXPECT_NEAR(list.lights[0].p2.z, std::sin(kPi / 6.0), 1e-6);
  mapped.environmentMap = std::make_shared<EnvironmentMap>(4u, 2u, std::vector<glm::vec3>(8, glm::vec3(0.0f)), "black.hdr");
  EXPECT_EQ(buildLightList(mapped).environmentIndex, shared::kInvalidLight);
}

TEST(SharedLights, BuildLightListPutsTrianglesFirstWithConsistentPower) {
  Scene scene;
  EmissiveTriangle t0;
  t0.p0 = {0, 0, 0};
  t0.p1 = {2, 0, 0};
  t0.p2 = {0, 0, 1};  // area 1
  t0.uv0 = {0, 0};
  t0.uv1 = {1, 0};
  t0.uv2 = {0, 1};
  t0.emission = {3, 2, 1};
  t0.doubleSided = false;
  EmissiveTriangle t1 = t0;
  t1.p2 = {0, 3, 0};  // area 3
  t1.emission = {0.5f, 0.5f, 0.5f};
  t1.doubleSided = true;
  t1.emissiveTexture = 4;
  EmissiveTriangle degenerate = t0;
  degenerate.p2 = {4, 0, 0};  // collinear: area 0, dropped
  scene.emissiveTriangles = {t0, degenerate, t1};

  PunctualLight point;
  point.type = PunctualLight::Type::Point;
  point.position = {1, 2, 3};
  point.color = {1, 0.5f, 0.25f};
  point.intensity = 8;
  point.range = 10;
  PunctualLight spot;
  spot.type = PunctualLight::Type::Spot;
  spot.position = {-1, 4, 0};
  spot.direction = {0, -2, 0};  // not unit: the record must hold the unit direction
  spot.color = {0.2f, 0.4f, 0.6f};
  spot.intensity = 100;
  spot.innerConeAngle = 0.2f;
  spot.outerConeAngle = 0.5f;
  PunctualLight sun;
  sun.type = PunctualLight::Type::Directional;
  sun.direction = glm::normalize(glm::vec3(1, -1, 0));
  sun.color = {1, 1, 0.9f};
  sun.intensity = 3;
  scene.punctualLights = {point, spot, sun};

  const LightList list = buildLightList(scene);
  ASSERT_EQ(list.lights.size(), 5u);
  EXPECT_EQ(list.environmentIndex, shared::kInvalidLight);
  EXPECT_EQ(list.triangleCount, 2u);
  const uint expectedTypes[5] = {shared::kLightTriangle, shared::kLightTriangle, shared::kLightPoint, shared::kLightSpot,
                                 shared::kLightDirectional};
  for (size_t i = 0; i < 5; ++i) EXPECT_EQ(list.lights[i].type, expectedTypes[i]) << i;

  const auto& r0 = list.lights[0];
  const auto& r1 = list.lights[1];
  EXPECT_EQ(r0.p0, t0.p0);
  EXPECT_EQ(r0.p1, t0.p1);
  EXPECT_EQ(r0.p2, t0.p2);
  EXPECT_EQ(r0.emission, t0.emission);
  EXPECT_FLOAT_EQ(r0.area, 1.0f);
  EXPECT_EQ(r0.doubleSided, 0u);
  EXPECT_EQ(r0.emissiveTexture, shared::kNoTexture);
  EXPECT_EQ(r1.p2, t1.p2);
  EXPECT_FLOAT_EQ(r1.area, 3.0f);
  EXPECT_EQ(r1.doubleSided, 1u);
  EXPECT_EQ(r1.emissiveTexture, 4);
  EXPECT_EQ(r1.uv1, t1.uv1);

  const auto& rp = list.lights[2];
  EXPECT_EQ(rp.p0, point.position);
  EXPECT_EQ(rp.emission, point.color * point.intensity);
  EXPECT_EQ(rp.range, 10.0f);
  const auto& rs = list.lights[3];
  EXPECT_EQ(rs.p0, spot.position);
  EXPECT_LT(glm::length(rs.p1 - glm::vec3(0, -1, 0)), 1e-6f);
  EXPECT_EQ(rs.emission, spot.color * spot.intensity);
  EXPECT_FLOAT_EQ(rs.cosInner, std::cos(0.2f));
  EXPECT_FLOAT_EQ(rs.cosOuter, std::cos(0.5f));
  const auto& rd = list.lights[4];
  EXPECT_LT(glm::length(rd.p1 - sun.direction), 1e-6f);
  EXPECT_EQ(rd.emission, sun.color * sun.intensity);

  // Power, written out independently (luminance x measure); the scene has no geometry, so the
  // directional cross-section falls back to 1 m^2.
  const auto lum = [](glm::vec3 c) { return 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z; };
  const double expectedPower[5] = {
      lum(t0.emission) * 1.0 * kPi,
      lum(t1.emission) * 3.0 * kPi * 2.0,
      lum(rp.emission) * 4.0 * kPi,
      lum(rs.emission) * 2.0 * kPi * (1.0 - 0.5 * (std::cos(0.2) + std::cos(0.5))),
      lum(rd.emission) * 1.0,
  };
  ASSERT_EQ(list.power.size(), 5u);
  ASSERT_EQ(list.powerTable.size(), 5u);
  double total = 0;
  for (double p : expectedPower) total += p;
  for (size_t i = 0; i < 5; ++i) {
    EXPECT_NEAR(list.power[i], expectedPower[i], 1e-5 * expectedPower[i]) << i;
    EXPECT_FLOAT_EQ(list.power[i], shared::lightPower(list.lights[i], 1.0f)) << i;
    EXPECT_NEAR(list.powerTable[i].pdf, expectedPower[i] / total, 1e-6) << i;
  }
}

}  // namespace
}  // namespace restir::scene
