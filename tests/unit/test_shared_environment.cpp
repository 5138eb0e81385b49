// SharedEnvironment.*: the maths of shaders/shared/environment.h on the CPU: the direction <->
// uv convention and rotation, texel solid angles, bilinear taps, the within-texel warp, the
// bucket choice, and the sampling distribution of an EnvironmentMap's alias table (chi-squared
// against pdf(), the pdf's integral, sample/pdf agreement), and the sun-disc irradiance the GPU
// test will check in closed form. Chi-squared critical values are for p = 1e-4; Monte Carlo
// tolerances are 4.5 standard errors of the estimate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "common/environment_test_maps.h"
#include "common/test_stats.h"
#include "scene/environment_map.h"
#include "shared/environment.h"
#include "shared/sampling.h"

namespace restir::shared {
namespace {

using restir::scene::EnvironmentMap;
using restir::scene::EnvironmentSample;
using restir::test::chiSquaredCritical1e4;

constexpr double kPiD = 3.14159265358979323846;

float uniform01(std::mt19937& gen) { return float(gen() >> 8) * (1.0f / 16777216.0f); }

EnvironmentMapInfo infoFor(uint32_t width, uint32_t height, float rotationDegrees = 0.0f) {
  EnvironmentMapInfo e;
  e.averageRadiance = vec3(1.0f);
  e.intensity = 1.0f;
  e.width = width;
  e.height = height;
  e.rotationCos = float(std::cos(rotationDegrees * kPiD / 180.0));
  e.rotationSin = float(std::sin(rotationDegrees * kPiD / 180.0));
  return e;
}

void expectDirection(vec3 got, vec3 want, float tolerance, const char* what) {
  EXPECT_NEAR(got.x, want.x, tolerance) << what;
  EXPECT_NEAR(got.y, want.y, tolerance) << what;
  EXPECT_NEAR(got.z, want.z, tolerance) << what;
}

EnvironmentSample drawSample(const EnvironmentMap& map, std::mt19937& gen) {
  const vec2 uBucket(uniform01(gen), uniform01(gen));
  const float uAlias = uniform01(gen);
  const vec2 uTexel(uniform01(gen), uniform01(gen));
  return map.sample(uBucket, uAlias, uTexel);
}

// A test map with everything the table must survive: random texels over three orders of
// magnitude, an all-zero band of rows far from the rest, isolated zero texels, a bright texel in
// a polar row, and a very bright one near the horizon.
std::vector<vec3> awkwardMap(uint32_t width, uint32_t height, unsigned seed) {
  std::mt19937 gen(seed);
  std::vector<vec3> texels(size_t(width) * height);
  for (vec3& c : texels) {
    const float scale = std::pow(10.0f, 3.0f * uniform01(gen) - 2.0f);
    c = vec3(uniform01(gen), uniform01(gen), uniform01(gen)) * scale;
  }
  for (uint32_t y = height / 2 + 2; y < height / 2 + 6; ++y)
    for (uint32_t x = 0; x < width; ++x) texels[size_t(y) * width + x] = vec3(0.0f);
  for (uint32_t i = 7; i < texels.size(); i += 37) texels[i] = vec3(0.0f);
  texels[3] = vec3(50.0f, 40.0f, 30.0f);                             // row 0
  texels[size_t(height / 2 - 1) * width + width / 3] = vec3(400.0f);  // near the horizon
  return texels;
}

TEST(SharedEnvironment, UvConventionMatchesTheDocumentedAxes) {
  const float tol = 1e-6f;
  expectDirection(environmentMapDirectionFromUv(vec2(0.5f, 0.5f)), vec3(0.0f, 0.0f, -1.0f), tol, "centre: -Z");
  expectDirection(environmentMapDirectionFromUv(vec2(0.75f, 0.5f)), vec3(1.0f, 0.0f, 0.0f), tol, "u = 3/4: +X");
  expectDirection(environmentMapDirectionFromUv(vec2(0.25f, 0.5f)), vec3(-1.0f, 0.0f, 0.0f), tol, "u = 1/4: -X");
  expectDirection(environmentMapDirectionFromUv(vec2(0.0f, 0.5f)), vec3(0.0f, 0.0f, 1.0f), tol, "u = 0: +Z");
  expectDirection(environmentMapDirectionFromUv(vec2(1.0f, 0.5f)), vec3(0.0f, 0.0f, 1.0f), tol, "u = 1: +Z");
  expectDirection(environmentMapDirectionFromUv(vec2(0.3f, 0.0f)), vec3(0.0f, 1.0f, 0.0f), tol, "v = 0: zenith");
  expectDirection(environmentMapDirectionFromUv(vec2(0.8f, 1.0f)), vec3(0.0f, -1.0f, 0.0f), tol, "v = 1: nadir");
  const float h = std::sqrt(0.5f);
  expectDirection(environmentMapDirectionFromUv(vec2(0.5f, 0.25f)), vec3(0.0f, h, -h), tol, "45 degrees up, ahead");
  // Inverse at the same points (the poles report u = 1/2).
  const vec2 centre = environmentUvFromMapDirection(vec3(0.0f, 0.0f, -1.0f));
  EXPECT_NEAR(centre.x, 0.5f, tol);
  EXPECT_NEAR(centre.y, 0.5f, tol);
  const vec2 east = environmentUvFromMapDirection(vec3(2.0f, 0.0f, 0.0f));  // need not be unit
  EXPECT_NEAR(east.x, 0.75f, tol);
  EXPECT_NEAR(east.y, 0.5f, tol);
  const vec2 zenith = environmentUvFromMapDirection(vec3(0.0f, 1.0f, 0.0f));
  EXPECT_EQ(zenith.x, 0.5f);
  EXPECT_EQ(zenith.y, 0.0f);
  const vec2 nadir = environmentUvFromMapDirection(vec3(0.0f, -1.0f, 0.0f));
  EXPECT_NEAR(nadir.y, 1.0f, tol);
}

TEST(SharedEnvironment, UvDirectionRoundTrip) {
  std::mt19937 gen(5);
  for (int i = 0; i < 100000; ++i) {
    const vec2 uv(uniform01(gen), 1e-3f + (1.0f - 2e-3f) * uniform01(gen));
    const vec3 d = environmentMapDirectionFromUv(uv);
    ASSERT_NEAR(length(d), 1.0f, 1e-6f);
    const vec2 back = environmentUvFromMapDirection(d);
    // u = 0 and u = 1 are the same azimuth.
    const float du = std::min(std::abs(back.x - uv.x), 1.0f - std::abs(back.x - uv.x));
    ASSERT_LT(du, 2e-6f) << uv.x << " " << uv.y;
    ASSERT_NEAR(back.y, uv.y, 2e-6f) << uv.x << " " << uv.y;
  }
}

TEST(SharedEnvironment, RotationTurnsTheMapAboutY) {
  const EnvironmentMapInfo e = infoFor(64, 32, 90.0f);
  const float tol = 1e-6f;
  // Right-handed about +Y: the centre column (-Z) looks along -X at +90 degrees, +X along -Z.
  expectDirection(environmentWorldFromMap(e, vec3(0.0f, 0.0f, -1.0f)), vec3(-1.0f, 0.0f, 0.0f), tol, "-Z -> -X");
  expectDirection(environmentWorldFromMap(e, vec3(1.0f, 0.0f, 0.0f)), vec3(0.0f, 0.0f, -1.0f), tol, "+X -> -Z");
  expectDirection(environmentWorldFromMap(e, vec3(0.0f, 1.0f, 0.0f)), vec3(0.0f, 1.0f, 0.0f), tol, "up stays");
  expectDirection(environmentDirectionFromUv(e, vec2(0.5f, 0.5f)), vec3(-1.0f, 0.0f, 0.0f), tol, "centre uv");
  const vec2 uv = environmentUvFromDirection(e, vec3(-1.0f, 0.0f, 0.0f));
  EXPECT_NEAR(uv.x, 0.5f, tol);
  EXPECT_NEAR(uv.y, 0.5f, tol);
  const EnvironmentMapInfo r = infoFor(64, 32, 37.0f);
  std::mt19937 gen(9);
  for (int i = 0; i < 1000; ++i) {
    const vec3 d = normalize(vec3(uniform01(gen) - 0.5f, uniform01(gen) - 0.5f, uniform01(gen) - 0.5f));
    expectDirection(environmentMapFromWorld(r, environmentWorldFromMap(r, d)), d, 1e-6f, "inverse");
    // A turn about +Y keeps the angle to +Y: 37 degrees moves u by 37 / 360.
    const vec2 a = environmentUvFromMapDirection(d);
    const vec2 b = environmentUvFromMapDirection(environmentWorldFromMap(r, d));
    EXPECT_NEAR(a.y, b.y, 1e-6f);
    const float du = std::fmod(b.x - a.x + 1.0f, 1.0f);
    EXPECT_NEAR(std::min(du, 1.0f - du), 37.0f / 360.0f, 2e-6f);
  }
}

TEST(SharedEnvironment, TexelSolidAnglesAreExactAndSumTo4Pi) {
  const uint32_t sizes[][2] = {{1, 1}, {3, 2}, {64, 32}, {4096, 2048}, {16384, 8192}};
  for (const auto& s : sizes) {
    double sum = 0.0;
    for (uint32_t row = 0; row < s[1]; ++row) {
      const double theta0 = kPiD * row / s[1], theta1 = kPiD * (row + 1) / s[1];
      const double exact = 2.0 * kPiD / s[0] * (std::cos(theta0) - std::cos(theta1));
      const double got = environmentTexelSolidAngle(s[0], s[1], row);
      ASSERT_NEAR(got / exact, 1.0, 2e-6) << s[0] << "x" << s[1] << " row " << row;
      sum += got * s[0];
    }
    EXPECT_NEAR(sum / (4.0 * kPiD), 1.0, 1e-6) << s[0] << "x" << s[1];
  }
}

// Independent reference: a sampler with REPEAT in u and CLAMP_TO_EDGE in v, in double.
vec3 referenceBilinear(const std::vector<vec3>& texels, uint32_t w, uint32_t h, double u, double v) {
  const double px = u * w - 0.5, py = v * h - 0.5;
  const double x0 = std::floor(px), y0 = std::floor(py);
  const double ax = px - x0, ay = py - y0;
  auto fetch = [&](long x, long y) {
    x = ((x % long(w)) + long(w)) % long(w);
    y = std::clamp(y, 0L, long(h) - 1);
    return glm::dvec3(texels[size_t(y) * w + size_t(x)]);
  };
  const glm::dvec3 c = fetch(long(x0), long(y0)) * (1 - ax) * (1 - ay) + fetch(long(x0) + 1, long(y0)) * ax * (1 - ay) +
                       fetch(long(x0), long(y0) + 1) * (1 - ax) * ay + fetch(long(x0) + 1, long(y0) + 1) * ax * ay;
  return vec3(c);
}

TEST(SharedEnvironment, BilinearTapsWrapInUAndClampInV) {
  const uint32_t w = 8, h = 4;
  std::vector<vec3> texels(w * h);
  std::mt19937 gen(11);
  for (vec3& c : texels) c = vec3(uniform01(gen), uniform01(gen), uniform01(gen));
  const EnvironmentMapInfo e = infoFor(w, h);
  auto lookup = [&](vec2 uv) {
    const EnvironmentBilinearTaps t = environmentBilinearTaps(e, uv);
    for (uint32_t i : {t.texel00, t.texel10, t.texel01, t.texel11}) EXPECT_LT(i, w * h);
    EXPECT_NEAR(t.weight00 + t.weight10 + t.weight01 + t.weight11, 1.0f, 1e-6f);
    return environmentBilinearRadiance(e, t, texels[t.texel00], texels[t.texel10], texels[t.texel01],
                                       texels[t.texel11]);
  };
  // A texel centre returns the texel.
  const vec3 centre = lookup(vec2(5.5f / w, 2.5f / h));
  expectDirection(centre, texels[2 * w + 5], 1e-6f, "texel centre");
  // u = 0 is halfway between the last and the first column; v = 0 is row 0 alone.
  const vec3 seam = lookup(vec2(0.0f, 0.5f / h));
  expectDirection(seam, (texels[w - 1] + texels[0]) * 0.5f, 1e-6f, "seam at u = 0");
  const vec3 top = lookup(vec2(3.5f / w, 0.0f));
  expectDirection(top, texels[3], 1e-6f, "v = 0 clamps to row 0");
  const vec3 bottom = lookup(vec2(3.5f / w, 1.0f));
  expectDirection(bottom, texels[(h - 1) * w + 3], 1e-6f, "v = 1 clamps to the last row");
  for (int i = 0; i < 10000; ++i) {
    const double u = uniform01(gen), v = uniform01(gen);
    expectDirection(lookup(vec2(float(u), float(v))), referenceBilinear(texels, w, h, u, v), 2e-6f, "random uv");
  }
}

TEST(SharedEnvironment, UvInTexelStaysInItsTexelAndIsUniformInSolidAngle) {
  // 8192 rows: the polar band is 2.2e-8 in 1 - cos(theta), below float's resolution near 1, so a
  // warp written in cos(theta) would collapse there.
  for (const uint32_t height : {1u, 3u, 32u, 8192u}) {
    const uint32_t width = 2 * height;
    const EnvironmentMapInfo e = infoFor(width, height);
    for (const uint32_t row : {0u, height / 2 > 0 ? height / 2 - 1 : 0u, height / 2, height - 1}) {
      const uint32_t texel = row * width + width / 3;
      const double theta0 = kPiD * row / height, theta1 = kPiD * (row + 1) / height;
      for (int k = 0; k <= 16; ++k) {
        const float uy = k == 16 ? 0.99999994f : float(k) / 16.0f;
        const vec2 uv = environmentUvInTexel(e, texel, vec2(0.5f, uy));
        ASSERT_GE(uv.y * height, float(row) * (1.0f - 1e-6f)) << height << " row " << row << " u " << uy;
        ASSERT_LE(uv.y * height, float(row + 1) * (1.0f + 1e-6f)) << height << " row " << row << " u " << uy;
        if (k > 0 && k < 16) {
          ASSERT_EQ(environmentTexelFromUv(e, uv), texel) << height << " row " << row;
        }
        // Uniform in solid angle: cos(theta) moves linearly across the band with u.y. Compare the
        // position across the band, in double, to 1e-3 of the band.
        const double theta = kPiD * double(uv.y);
        const double fraction = (std::cos(theta0) - std::cos(theta)) / (std::cos(theta0) - std::cos(theta1));
        ASSERT_NEAR(fraction, double(uy), 1e-3) << height << " row " << row;
      }
    }
  }
}

TEST(SharedEnvironment, BucketChoiceIsUniformOverTexels) {
  // Every 24-bit random number for the column: each of 3000 columns gets 5592 or 5593 of them
  // (exact to 1 in 2^24 / 3000), and a power-of-two width gets exactly equal shares.
  for (const uint32_t width : {3000u, 2048u, 16384u}) {
    const EnvironmentMapInfo e = infoFor(width, 1);
    std::vector<uint32_t> count(width, 0);
    for (uint32_t k = 0; k < (1u << 24); ++k) ++count[environmentAliasBucket(e, vec2(float(k) / 16777216.0f, 0.5f))];
    const auto [lo, hi] = std::minmax_element(count.begin(), count.end());
    EXPECT_LE(*hi - *lo, 1u) << width;
    if ((width & (width - 1)) == 0) {
      EXPECT_EQ(*hi, *lo) << width;
    }
  }
  // Rows from the second number, and the bucket is row * width + column.
  const EnvironmentMapInfo e = infoFor(10, 6);
  EXPECT_EQ(environmentAliasBucket(e, vec2(0.0f, 0.0f)), 0u);
  EXPECT_EQ(environmentAliasBucket(e, vec2(0.35f, 0.5f)), 3u * 10u + 3u);
  EXPECT_EQ(environmentAliasBucket(e, vec2(0.99999994f, 0.99999994f)), 59u);
}

TEST(SharedEnvironment, ConstantMapHasTheUniformSphereDensity) {
  for (const auto& size : {std::pair<uint32_t, uint32_t>{1, 1}, {64, 32}, {37, 19}}) {
    const vec3 L(0.5f, 1.0f, 2.0f);
    EnvironmentMap map(size.first, size.second, std::vector<vec3>(size_t(size.first) * size.second, L), "constant");
    map.setRotationDegrees(23.0f);
    expectDirection(map.averageRadiance(), L, 1e-5f, "average radiance");
    std::mt19937 gen(3);
    for (int i = 0; i < 20000; ++i) {
      const EnvironmentSample s = drawSample(map, gen);
      ASSERT_NEAR(s.pdf * 4.0f * kPi, 1.0f, 1e-5f) << size.first << "x" << size.second;
      ASSERT_NEAR(map.pdf(s.direction) * 4.0f * kPi, 1.0f, 1e-5f);
      expectDirection(s.radiance, L, 1e-5f, "radiance");
    }
  }
}

// Bins of 2 x 2 per texel in (u, v) of the map frame; expected counts from pdf() at the bin centre
// times the bin's solid angle (the density is constant over a texel, so this is its integral).
void expectChiSquaredAgreement(const EnvironmentMap& map, int draws, unsigned seed, const char* name) {
  const shared::EnvironmentMapInfo e = map.info();
  const uint32_t bx = 2 * map.width(), by = 2 * map.height();
  std::vector<double> observed(size_t(bx) * by, 0.0), expected(size_t(bx) * by, 0.0);
  double total = 0.0;
  for (uint32_t j = 0; j < by; ++j) {
    const double theta0 = kPiD * j / by, theta1 = kPiD * (j + 1) / by;
    const double binSolidAngle = 2.0 * kPiD / bx * (std::cos(theta0) - std::cos(theta1));
    for (uint32_t i = 0; i < bx; ++i) {
      const vec2 centre((float(i) + 0.5f) / float(bx), (float(j) + 0.5f) / float(by));
      const double p = double(map.pdf(environmentDirectionFromUv(e, centre))) * binSolidAngle;
      expected[size_t(j) * bx + i] = p * draws;
      total += p;
    }
  }
  EXPECT_NEAR(total, 1.0, 1e-5) << name << ": the pdf over the bins";
  std::mt19937 gen(seed);
  for (int d = 0; d < draws; ++d) {
    const EnvironmentSample s = drawSample(map, gen);
    // Bin by the direction, as a BRDF ray would arrive, not by the sampler's own uv.
    const vec2 uv = environmentUvFromDirection(e, s.direction);
    const uint32_t i = std::min(uint32_t(uv.x * float(bx)), bx - 1), j = std::min(uint32_t(uv.y * float(by)), by - 1);
    observed[size_t(j) * bx + i] += 1.0;
  }
  double chi2 = 0.0, pooledObs = 0.0, pooledExp = 0.0;
  int cells = 0, zeroBins = 0;
  for (size_t k = 0; k < observed.size(); ++k) {
    if (expected[k] == 0.0) {
      EXPECT_EQ(observed[k], 0.0) << name << ": a bin of density 0 was drawn";
      ++zeroBins;
      continue;
    }
    if (expected[k] < 5.0) {
      pooledObs += observed[k];
      pooledExp += expected[k];
      continue;
    }
    chi2 += (observed[k] - expected[k]) * (observed[k] - expected[k]) / expected[k];
    ++cells;
  }
  if (pooledExp > 0.0) {
    chi2 += (pooledObs - pooledExp) * (pooledObs - pooledExp) / pooledExp;
    ++cells;
  }
  ASSERT_GE(cells, 2);
  EXPECT_LT(chi2, chiSquaredCritical1e4(cells - 1)) << name << ": " << cells << " cells";
  std::printf("[ chi2     ] %s: chi2 %.1f over %d cells (critical %.1f), %d bins of density 0\n", name, chi2, cells,
              chiSquaredCritical1e4(cells - 1), zeroBins);
}

TEST(SharedEnvironment, SamplingPassesChiSquaredAgainstPdf) {
  {
    EnvironmentMap map(32, 16, awkwardMap(32, 16, 17), "awkward");
    map.setRotationDegrees(-61.0f);
    expectChiSquaredAgreement(map, 2000000, 101, "awkward 32x16");
  }
  {
    restir::test::SkyWithSun sky;
    sky.sunDirection = normalize(vec3(0.4f, 0.5f, -0.7f));
    sky.sunAngularRadius = 0.12f;
    sky.sunRadiance = vec3(300.0f, 280.0f, 250.0f);
    EnvironmentMap map(64, 32, restir::test::rasterizeMap(64, 32, sky), "sky and sun");
    expectChiSquaredAgreement(map, 2000000, 202, "sky and sun 64x32");
  }
}

TEST(SharedEnvironment, PdfIntegratesToOneOverTheSphere) {
  // A peaked map with zeros (large variance) and a smooth sky without a sun (a tight check).
  EnvironmentMap awkward(64, 32, awkwardMap(64, 32, 23), "awkward");
  awkward.setRotationDegrees(140.0f);
  EnvironmentMap sky(96, 48, restir::test::rasterizeMap(96, 48, restir::test::SkyWithSun{}), "sky");
  sky.setRotationDegrees(-30.0f);
  for (const EnvironmentMap* map : {&awkward, &sky}) {
    std::mt19937 gen(29);
    const int n = 2000000;
    double sum = 0.0, sumSq = 0.0;
    for (int i = 0; i < n; ++i) {
      const vec3 d = sampleUniformSphere(vec2(uniform01(gen), uniform01(gen)));
      const double f = double(map->pdf(d)) * 4.0 * kPiD;  // pdf / (1 / 4 pi)
      sum += f;
      sumSq += f * f;
    }
    const double mean = sum / n, stderrMean = std::sqrt((sumSq / n - mean * mean) / n);
    EXPECT_NEAR(mean, 1.0, 4.5 * stderrMean) << map->name() << ": standard error " << stderrMean;
    std::printf("[ integral ] %s: pdf over the sphere %.5f +- %.5f\n", map->name().c_str(), mean, stderrMean);
  }
}

TEST(SharedEnvironment, SampleDensityEqualsPdfOfTheDirection) {
  EnvironmentMap map(64, 32, awkwardMap(64, 32, 31), "awkward");
  map.setRotationDegrees(12.5f);
  const shared::EnvironmentMapInfo e = map.info();
  std::mt19937 gen(37);
  const int n = 1000000;
  int mismatches = 0;
  for (int i = 0; i < n; ++i) {
    const EnvironmentSample s = drawSample(map, gen);
    ASSERT_GT(s.pdf, 0.0f);
    ASSERT_GT(map.aliasTable()[s.texel].pdf, 0.0f) << "drew texel " << s.texel << " of probability 0";
    const float p = map.pdf(s.direction);
    if (std::abs(p - s.pdf) <= 1e-6f * s.pdf) continue;
    // Only a direction that rounds onto the neighbouring texel may disagree.
    ++mismatches;
    const vec2 uv = environmentUvFromDirection(e, s.direction);
    const float fx = uv.x * float(map.width()), fy = uv.y * float(map.height());
    const float edge = std::min(std::abs(fx - std::round(fx)), std::abs(fy - std::round(fy)));
    EXPECT_LT(edge, 1e-3f) << "pdf " << p << " vs " << s.pdf << " inside the texel";
  }
  EXPECT_LE(mismatches, n / 10000);
  std::printf("[ agree    ] %d of %d samples on a texel edge with the neighbour's pdf\n", mismatches, n);
}

TEST(SharedEnvironment, ZeroTexelsAreDrawnOnlyWhereTheFilteredMapIsNotZero) {
  // One lit texel in a black 16x8 map: the bilinear lookup spreads it over the 3x3 block around
  // it, so those texels (and only those) are drawn, with the filter's weights times solid angle.
  const uint32_t w = 16, h = 8, lx = 5, ly = 3;
  std::vector<vec3> texels(w * h, vec3(0.0f));
  texels[ly * w + lx] = vec3(1.0f);
  EnvironmentMap map(w, h, texels, "one texel");
  const float kernel[3] = {0.125f, 0.75f, 0.125f};
  double weightSum = 0.0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx)
      weightSum += double(kernel[dx + 1] * kernel[dy + 1]) * environmentTexelSolidAngle(w, h, ly + dy);
  for (uint32_t y = 0; y < h; ++y) {
    for (uint32_t x = 0; x < w; ++x) {
      const int dx = int(x) - int(lx), dy = int(y) - int(ly);
      const float p = map.aliasTable()[y * w + x].pdf;
      if (std::abs(dx) > 1 || std::abs(dy) > 1) {
        EXPECT_EQ(p, 0.0f) << x << "," << y;
        continue;
      }
      const double want = kernel[dx + 1] * kernel[dy + 1] * environmentTexelSolidAngle(w, h, y) / weightSum;
      EXPECT_NEAR(p, want, 1e-6) << x << "," << y;
      // The drawn neighbour has light: the bilinear lookup is not zero at its centre-side edge.
      const vec2 towardLit((float(x) + 0.5f - 0.45f * float(dx)) / float(w), (float(y) + 0.5f - 0.45f * float(dy)) / float(h));
      EXPECT_GT(luminance(map.radiance(environmentDirectionFromUv(map.info(), towardLit))), 0.0f) << x << "," << y;
    }
  }
  std::mt19937 gen(41);
  for (int i = 0; i < 200000; ++i) {
    const EnvironmentSample s = drawSample(map, gen);
    const int dx = int(s.texel % w) - int(lx), dy = int(s.texel / w) - int(ly);
    ASSERT_TRUE(std::abs(dx) <= 1 && std::abs(dy) <= 1) << "texel " << s.texel;
  }
}

TEST(SharedEnvironment, BlackMapHasNoSamplesAndZeroDensity) {
  EnvironmentMap map(8, 4, std::vector<vec3>(32, vec3(0.0f)), "black");
  EXPECT_TRUE(map.black());
  EXPECT_TRUE(map.aliasTable().empty());
  EXPECT_EQ(map.averageRadiance(), vec3(0.0f));
  const EnvironmentSample s = map.sample(vec2(0.3f, 0.6f), 0.2f, vec2(0.5f, 0.5f));
  EXPECT_EQ(s.pdf, 0.0f);
  EXPECT_EQ(map.pdf(vec3(0.0f, 1.0f, 0.0f)), 0.0f);
  EXPECT_EQ(map.radiance(vec3(0.0f, 1.0f, 0.0f)), vec3(0.0f));
}

// The closed form for the GPU test: constant sky L_sky plus a disc of half-angle a at the zenith
// adding L_s, over a Lambert plane facing +Y. Irradiance E = pi L_sky + E_sun with
// E_sun = L_s pi sin^2(a) (the disc's projected solid angle), so the plane's outgoing radiance is
// albedo (L_sky + E_sun / pi). The map's bilinear lookup turns the disc's edge into a ramp one
// row wide, which adds pi L_s h^2 cos(2a) / 12 to E (h = pi / height; a = 32 h: 0.008 % of E_sun).
TEST(SharedEnvironment, SunDiscIrradianceMatchesClosedForm) {
  const uint32_t width = 2048, height = 1024, discRows = 32;
  const vec3 sky(0.3f, 0.5f, 0.9f), sun(4000.0f, 3600.0f, 3000.0f);
  EnvironmentMap map(width, height, restir::test::zenithDiscMap(width, height, sky, sun, discRows), "zenith disc");
  map.setRotationDegrees(75.0f);  // the disc is symmetric about +Y: rotation changes nothing
  const double h = kPiD / height, a = discRows * h;
  const double sin2a = std::sin(a) * std::sin(a);
  const double edgeTerm = kPiD * h * h * std::cos(2.0 * a) / 12.0;  // per unit L_s
  const float albedo = 0.6f;

  // 1. The filtered map's irradiance by quadrature (midpoint rule, 64 steps a row, 3 azimuths).
  glm::dvec3 quadrature(0.0);
  const int steps = int(height / 2) * 64;
  for (int k = 0; k < steps; ++k) {
    const double theta = (k + 0.5) * (kPiD / 2.0) / steps;
    glm::dvec3 L(0.0);
    for (const double phi : {0.3, 2.1, 4.4})
      L += glm::dvec3(map.radiance(vec3(float(std::sin(theta) * std::sin(phi)), float(std::cos(theta)),
                                        float(-std::sin(theta) * std::cos(phi)))));
    quadrature += L / 3.0 * (2.0 * kPiD * std::cos(theta) * std::sin(theta) * (kPiD / 2.0) / steps);
  }
  // 2. The importance-sampled estimate of the same integral.
  std::mt19937 gen(43);
  const int n = 1 << 20;
  glm::dvec3 sum(0.0), sumSq(0.0);
  for (int i = 0; i < n; ++i) {
    const EnvironmentSample s = drawSample(map, gen);
    ASSERT_GT(s.pdf, 0.0f);
    const glm::dvec3 f = glm::dvec3(s.radiance) * double(std::max(0.0f, s.direction.y)) / double(s.pdf);
    sum += f;
    sumSq += f * f;
  }
  const glm::dvec3 estimate = sum / double(n);
  for (int c = 0; c < 3; ++c) {
    const double closedSun = double(sun[c]) * kPiD * sin2a;
    const double closed = kPiD * sky[c] + closedSun;
    const double stderrE = std::sqrt((sumSq[c] / n - estimate[c] * estimate[c]) / n);
    // The quadrature is the closed form plus the edge term, to 2 % of the (small) edge term.
    EXPECT_NEAR(quadrature[c], closed + sun[c] * edgeTerm, 0.02 * sun[c] * edgeTerm + 1e-6 * closed) << "channel " << c;
    EXPECT_NEAR(estimate[c], quadrature[c], 4.5 * stderrE) << "channel " << c;
    EXPECT_NEAR(estimate[c], closed, 4.5 * stderrE + sun[c] * edgeTerm) << "channel " << c;
    EXPECT_LT(sun[c] * edgeTerm, stderrE) << "the edge term must stay below the test's noise";
    const double outgoing = albedo * (sky[c] + closedSun / kPiD);
    std::printf("[ sun disc ] channel %d: E closed %.5f, quadrature %.5f, sampled %.5f +- %.5f; Lo = %.5f\n", c,
                closed, quadrature[c], estimate[c], stderrE, outgoing);
  }
}

}  // namespace
}  // namespace restir::shared
