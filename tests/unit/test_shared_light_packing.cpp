// SharedLightPacking.*: shaders/shared/light_packing.h, the 48-byte compact light records that
// ReSTIR DI's target pHat reads: the emission's fp16 round trip against its stated bound, every
// other field bit for bit, the same point, direction and distance as the full record for every
// light type at scene scales from 1e-4 to 1e4, and pHat > 0 wherever the exact contribution f
// (emissive texture included) is > 0.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "shared/brdf.h"
#include "shared/light_packing.h"
#include "shared/rng.h"

namespace restir::shared {
namespace {

// The emission bound (light_packing.h), for a largest channel m >= 2^-126 (a normal float): m is
// scaled into [0.25, 2) (log2 may misround by one; the exponent's clamp at 127 for m near the
// largest float), where fp16 is normal, so a channel c >= 2^-12 m is stored with relative
// error <= 2^-11 (round to nearest, 11 significant bits); a smaller one with absolute error
// <= 2^-22 m (fp16 subnormal spacing 2^-24 at a scale 2^e <= 4 m, and a positive value below it
// rounded up to it). Zero stays zero, positive stays positive.
void expectEmissionWithinBound(vec3 in, vec3 out, const char* what) {
  const float m = std::max(in.x, std::max(in.y, in.z));
  for (int c = 0; c < 3; ++c) {
    if (in[c] == 0.0f) {
      EXPECT_EQ(out[c], 0.0f) << what << " channel " << c;
      continue;
    }
    EXPECT_GT(out[c], 0.0f) << what << " channel " << c << " of " << in[c];
    const double err = std::abs(double(out[c]) - double(in[c]));
    if (in[c] >= std::ldexp(m, -12)) {
      EXPECT_LE(err, std::ldexp(double(in[c]), -11)) << what << " channel " << c << " of " << in[c];
    } else {
      EXPECT_LE(err, std::ldexp(double(m), -22)) << what << " channel " << c << " of " << in[c];
    }
  }
}

vec3 roundTripEmission(vec3 e) {
  CompactLight c{};
  packCompactEmission(e, c.emissionRG, c.emissionBFlags);
  return compactLightEmission(c);
}

TEST(SharedLightPacking, EmissionRoundTripIsWithinItsBoundOverAllScales) {
  Rng rng = rngInit(uvec2(1, 2), 3, 4);
  int tested = 0;
  for (int i = 0; i < 200000; ++i) {
    vec3 e;
    // Largest channels over 2^-126 .. 2^127, the others down to 2^-40 of it (float denormals
    // included), some zero.
    const float base = std::ldexp(1.0f, int(rngNext(rng) * 252.0f) - 125);
    for (int c = 0; c < 3; ++c) {
      const float u = rngNext(rng);
      e[c] = u < 0.1f ? 0.0f : base * std::ldexp(1.0f + rngNext(rng), -int(rngNext(rng) * 40.0f));
    }
    if (e.x == 0.0f) e.x = base;
    expectEmissionWithinBound(e, roundTripEmission(e), "random");
    ++tested;
    if (HasFailure()) break;
  }
  EXPECT_EQ(tested, 200000);
  // Edges: the largest float, a float denormal, fp16's limits at scale 1, exact powers of two.
  for (vec3 e : {vec3(3.4e38f, 1.0f, 0.0f), vec3(1.2e-38f, 0.0f, 1e-45f), vec3(65504.0f, 65520.0f, 6.1e-5f),
                 vec3(1.0f, 0.5f, 0.25f), vec3(1e5f, 1e-20f, 1e-3f), vec3(0.0f)}) {
    expectEmissionWithinBound(e, roundTripEmission(e), "edge case");
  }
  // NaN and negative channels pack as 0 (the loader never makes them; pHat stays finite).
  const vec3 bad = roundTripEmission(vec3(std::nanf(""), -1.0f, 2.0f));
  EXPECT_EQ(bad.x, 0.0f);
  EXPECT_EQ(bad.y, 0.0f);
  EXPECT_NEAR(bad.z, 2.0f, 2.0f * std::ldexp(1.0f, -11));
}

LightRecord makeTriangle(Rng& rng, float scale, float size) {
  LightRecord l{};
  l.type = kLightTriangle;
  const vec3 centre = (vec3(rngNext(rng), rngNext(rng), rngNext(rng)) * 2.0f - 1.0f) * scale;
  l.p0 = centre + (vec3(rngNext(rng), rngNext(rng), rngNext(rng)) - 0.5f) * size;
  l.p1 = centre + (vec3(rngNext(rng), rngNext(rng), rngNext(rng)) - 0.5f) * size;
  l.p2 = centre + (vec3(rngNext(rng), rngNext(rng), rngNext(rng)) - 0.5f) * size;
  l.area = 0.5f * length(cross(l.p1 - l.p0, l.p2 - l.p0));
  l.emission = vec3(rngNext(rng), rngNext(rng), rngNext(rng)) * std::ldexp(1.0f, int(rngNext(rng) * 40.0f) - 20);
  l.uv0 = vec2(rngNext(rng), rngNext(rng));
  l.uv1 = vec2(rngNext(rng), rngNext(rng));
  l.uv2 = vec2(rngNext(rng), rngNext(rng));
  l.emissiveTexture = rngNext(rng) < 0.5f ? int(rngNext(rng) * 100.0f) : kNoTexture;
  l.doubleSided = rngNext(rng) < 0.5f ? 1u : 0u;
  return l;
}

std::vector<LightRecord> punctualAndEnvironment() {
  std::vector<LightRecord> out;
  LightRecord point{};
  point.type = kLightPoint;
  point.p0 = vec3(1.5f, 3.25f, -7.0f);
  point.emission = vec3(5e4f, 7e4f, 1e5f);  // above fp16's 65504: the shared scale keeps it
  point.range = 12.5f;
  point.emissiveTexture = kNoTexture;
  out.push_back(point);
  LightRecord spot = point;
  spot.type = kLightSpot;
  spot.p1 = normalize(vec3(0.2f, -1.0f, 0.1f));
  spot.cosOuter = std::cos(0.7f);
  spot.cosInner = std::cos(0.3f);
  spot.range = 0.0f;
  spot.emission = vec3(800.0f, 600.0f, 1e-3f);
  out.push_back(spot);
  LightRecord sun{};
  sun.type = kLightDirectional;
  sun.p1 = normalize(vec3(0.3f, -1.0f, 0.2f));
  sun.emission = vec3(1e5f, 9.5e4f, 9e4f);
  sun.emissiveTexture = kNoTexture;
  out.push_back(sun);
  LightRecord env{};
  env.type = kLightEnvironment;
  env.p2 = vec3(std::cos(0.4f), 0.0f, std::sin(0.4f));
  env.emission = vec3(0.5f, 0.7f, 1.1f);
  env.emissiveTexture = kNoTexture;
  out.push_back(env);
  return out;
}

// Every field pHat uses survives bit for bit but the emission (within its bound); the texture
// is dropped (kNoTexture) and remembered only as a flag.
TEST(SharedLightPacking, ExpandGivesTheFullRecordsFieldsWithoutTheTexture) {
  Rng rng = rngInit(uvec2(5, 6), 7, 8);
  std::vector<LightRecord> lights = punctualAndEnvironment();
  for (int i = 0; i < 1000; ++i) lights.push_back(makeTriangle(rng, 100.0f, 1.0f));
  for (const LightRecord& l : lights) {
    const CompactLight c = compactLightFromRecord(l);
    const LightRecord x = compactLightExpand(c);
    ASSERT_EQ(x.type, l.type);
    EXPECT_EQ(compactLightType(c), l.type);
    EXPECT_EQ(x.p0, l.p0);
    EXPECT_EQ(x.p1, l.p1);
    EXPECT_EQ(x.p2, l.p2);
    EXPECT_EQ(x.area, l.area);
    EXPECT_EQ(x.range, l.range);
    EXPECT_EQ(x.cosOuter, l.cosOuter);
    EXPECT_EQ(x.cosInner, l.cosInner);
    EXPECT_EQ(x.doubleSided, l.doubleSided);
    EXPECT_EQ(x.emissiveTexture, kNoTexture);
    EXPECT_EQ((c.emissionBFlags & kCompactLightTextured) != 0u, l.type == kLightTriangle && l.emissiveTexture >= 0);
    expectEmissionWithinBound(l.emission, x.emission, "record");
  }
}

// lightPointFromRandom on the expanded compact record places the full record's point with its
// normal, bit for bit (the same vertices in fp32, the same code), for triangles from 1e-4 m to
// 100 m at up to 1e4 m from the origin, and the punctual lights and the environment; and
// lightIncident gives the same direction and distance and the incident value of the packed
// emission, within the emission's bound times the same geometric factor.
TEST(SharedLightPacking, PackedRecordPlacesTheSamePointAsTheFullRecord) {
  Rng rng = rngInit(uvec2(9, 10), 11, 12);
  std::vector<LightRecord> lights = punctualAndEnvironment();
  for (float scale : {1.0f, 100.0f, 1e4f})
    for (float size : {1e-4f, 1e-2f, 1.0f, 100.0f})
      for (int i = 0; i < 200; ++i) {
        const LightRecord l = makeTriangle(rng, scale, size);
        if (l.area > 0.0f) lights.push_back(l);  // buildLightList drops the others (fp32 collapses 1e-4 m at 1e4 m)
      }
  EXPECT_GT(lights.size(), 2000u);
  for (const LightRecord& l : lights) {
    const LightRecord x = compactLightExpand(compactLightFromRecord(l));
    EXPECT_EQ(lightPointPdf(x, 0.25f), lightPointPdf(l, 0.25f));
    for (int j = 0; j < 20; ++j) {
      const vec2 u(rngNext(rng), rngNext(rng));
      const LightPoint a = lightPointFromRandom(l, u), b = lightPointFromRandom(x, u);
      ASSERT_EQ(a.position, b.position) << "type " << l.type;
      ASSERT_EQ(a.normal, b.normal) << "type " << l.type;
      const vec3 receiver = (vec3(rngNext(rng), rngNext(rng), rngNext(rng)) * 2.0f - 1.0f) * 50.0f;
      vec3 wiA, wiB;
      float distA, distB;
      const vec3 fa = lightIncident(l, a, l.emission, receiver, wiA, distA);
      const vec3 fb = lightIncident(x, b, x.emission, receiver, wiB, distB);
      ASSERT_EQ(wiA, wiB);
      ASSERT_EQ(distA, distB);
      // The same geometric factor g >= 0 multiplies both emissions: fa = g Le, fb = g Le'.
      for (int c = 0; c < 3; ++c) {
        if (l.emission[c] > 0.0f && fa[c] > 0.0f) {
          const float g = fa[c] / l.emission[c];
          EXPECT_NEAR(fb[c], g * x.emission[c], 1e-6f * std::abs(fb[c]) + 1e-30f);
        } else {
          EXPECT_EQ(fa[c] == 0.0f, fb[c] == 0.0f) << "type " << l.type << " channel " << c;
        }
      }
    }
  }
}

// pHat (compact record, untextured emission factor, full BRDF) is > 0 at every sample where the
// exact contribution f (full record, emission factor x a texel) is > 0 in some channel: the
// condition for RIS and ReSTIR with pHat to stay unbiased (docs/restir.md). Texels include 0
// channels, emissions channels 1e-20 of the others and zeros, surfaces every orientation.
TEST(SharedLightPacking, TargetIsPositiveWhereverTheExactContributionIs) {
  Rng rng = rngInit(uvec2(13, 14), 15, 16);
  int positive = 0, checked = 0;
  for (int i = 0; i < 20000; ++i) {
    LightRecord l = makeTriangle(rng, 2.0f, 1.0f);
    if (i % 4 == 0) l.emission = vec3(rngNext(rng), 1e-20f * rngNext(rng), 0.0f);
    const LightRecord x = compactLightExpand(compactLightFromRecord(l));
    ShadingSurface s;
    s.normal = normalize(vec3(rngNext(rng), rngNext(rng), rngNext(rng)) * 2.0f - 1.0f);
    s.roughness = rngNext(rng);
    s.metalness = rngNext(rng) < 0.5f ? 1.0f : rngNext(rng);
    s.baseColor = vec3(rngNext(rng) < 0.3f ? 0.0f : rngNext(rng), rngNext(rng), rngNext(rng) < 0.3f ? 0.0f : 1.0f);
    const vec3 receiver = (vec3(rngNext(rng), rngNext(rng), rngNext(rng)) * 2.0f - 1.0f) * 3.0f;
    const vec3 viewDir = normalize(s.normal + (vec3(rngNext(rng), rngNext(rng), rngNext(rng)) - 0.5f));
    const vec3 texel(rngNext(rng) < 0.3f ? 0.0f : rngNext(rng), rngNext(rng), rngNext(rng) < 0.3f ? 0.0f : rngNext(rng));
    const vec2 u(rngNext(rng), rngNext(rng));
    vec3 wiA, wiB;
    float distA, distB;
    const vec3 fIncident = lightIncident(l, lightPointFromRandom(l, u), l.emission * texel, receiver, wiA, distA);
    const vec3 pIncident = lightIncident(x, lightPointFromRandom(x, u), x.emission, receiver, wiB, distB);
    const float cosX = dot(s.normal, wiA);
    if (!(cosX > 0.0f)) continue;
    const vec3 f = evalBrdf(s, viewDir, wiA, kLobesAll) * cosX * fIncident;
    const vec3 pHatRgb = evalBrdf(s, viewDir, wiB, kLobesAll) * dot(s.normal, wiB) * pIncident;
    ++checked;
    if (f.x > 0.0f || f.y > 0.0f || f.z > 0.0f) {
      ++positive;
      ASSERT_GT(luminance(pHatRgb), 0.0f) << "sample " << i;
    }
  }
  EXPECT_GT(checked, 5000);
  EXPECT_GT(positive, 2000);
}

}  // namespace
}  // namespace restir::shared
