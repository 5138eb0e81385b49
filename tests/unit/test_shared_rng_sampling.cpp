// SharedRng.*, SharedSampling.*: the per-pixel PCG stream of shaders/shared/rng.h and the
// warps of shaders/shared/sampling.h. Moment and correlation tolerances are 5 sigma for the
// sample count; the chi-squared critical values are for p = 1e-4.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "common/test_stats.h"
#include "shared/rng.h"
#include "shared/sampling.h"

namespace restir::shared {
namespace {

using restir::test::chiSquaredCritical1e4;

// Pearson correlation of two equally long sequences.
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = double(a.size());
  double ma = 0, mb = 0;
  for (size_t i = 0; i < a.size(); ++i) ma += a[i], mb += b[i];
  ma /= n;
  mb /= n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

TEST(SharedRng, UniformInUnitIntervalWithMeanHalfVarianceTwelfthAndFlatHistogram) {
  const int n = 1000000;
  Rng r = rngInit(uvec2(123, 456), 7, 2);
  double sum = 0, sum2 = 0;
  const int bins = 64;
  std::vector<double> hist(bins, 0.0);
  for (int i = 0; i < n; ++i) {
    const float x = rngNext(r);
    ASSERT_GE(x, 0.0f);
    ASSERT_LT(x, 1.0f);
    ASSERT_EQ(std::floor(double(x) * 16777216.0), double(x) * 16777216.0);  // on the 24-bit grid
    sum += x;
    sum2 += double(x) * x;
    hist[size_t(x * bins)] += 1;
  }
  const double mean = sum / n;
  const double var = sum2 / n - mean * mean;
  // Uniform: sigma(mean) = sqrt(1/12 / n); sigma(sample variance) = sqrt((mu4 - sigma^4) / n)
  // with mu4 = 1/80, sigma^4 = 1/144.
  EXPECT_NEAR(mean, 0.5, 5 * std::sqrt(1.0 / 12.0 / n));
  EXPECT_NEAR(var, 1.0 / 12.0, 5 * std::sqrt((1.0 / 80.0 - 1.0 / 144.0) / n));
  double chi2 = 0;
  const double expected = double(n) / bins;
  for (double h : hist) chi2 += (h - expected) * (h - expected) / expected;
  EXPECT_LT(chi2, chiSquaredCritical1e4(bins - 1));
}

TEST(SharedRng, SameSeedReproducesTheSequence) {
  Rng a = rngInit(uvec2(9, 8), 7, 6);
  Rng b = rngInit(uvec2(9, 8), 7, 6);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(rngNext(a), rngNext(b));
}

// Under independence the sample correlation of n pairs has sigma ~ 1/sqrt(n).
void expectUncorrelated(const std::vector<double>& a, const std::vector<double>& b, const char* what) {
  const double r = correlation(a, b);
  EXPECT_LT(std::abs(r), 5.0 / std::sqrt(double(a.size()))) << what << " r = " << r;
}

TEST(SharedRng, StreamsOfNeighbouringPixelsFramesAndPassesAreUncorrelated) {
  // First and second numbers of each stream over a 512 x 512 image (262144 pairs per test).
  const uint W = 512, H = 512;
  std::vector<double> base, right, below, nextFrame, nextPass, second;
  for (uint y = 0; y < H; ++y) {
    for (uint x = 0; x < W; ++x) {
      Rng r0 = rngInit(uvec2(x, y), 10, 0);
      Rng rx = rngInit(uvec2(x + 1, y), 10, 0);
      Rng ry = rngInit(uvec2(x, y + 1), 10, 0);
      Rng rf = rngInit(uvec2(x, y), 11, 0);
      Rng rp = rngInit(uvec2(x, y), 10, 1);
      base.push_back(rngNext(r0));
      second.push_back(rngNext(r0));
      right.push_back(rngNext(rx));
      below.push_back(rngNext(ry));
      nextFrame.push_back(rngNext(rf));
      nextPass.push_back(rngNext(rp));
    }
  }
  expectUncorrelated(base, right, "pixel x vs x+1");
  expectUncorrelated(base, below, "pixel y vs y+1");
  expectUncorrelated(base, nextFrame, "frame f vs f+1");
  expectUncorrelated(base, nextPass, "pass p vs p+1");
  expectUncorrelated(base, second, "first vs second number of a stream");
}

TEST(SharedRng, StreamsOfARowAreDistinct) {
  // rngInit is a bijection of pixel.x for fixed (y, frame, pass) (PCG's output permutation),
  // so the 4096 streams of a row must all start from different states.
  std::vector<uint> states;
  for (uint x = 0; x < 4096; ++x) states.push_back(rngInit(uvec2(x, 3), 1, 2).state);
  std::sort(states.begin(), states.end());
  EXPECT_EQ(std::adjacent_find(states.begin(), states.end()), states.end());
}

TEST(SharedRng, MulHi32IsTheHighWordOfThe64BitProduct) {
  std::mt19937 gen(7);
  const uint32_t edge[] = {0u, 1u, 0xffffu, 0x10000u, 0x7fffffffu, 0x80000000u, 0xfffffffeu, 0xffffffffu};
  for (uint32_t a : edge) {
    for (uint32_t b : edge) EXPECT_EQ(mulHi32(a, b), uint32_t((uint64_t(a) * b) >> 32)) << a << " x " << b;
  }
  for (int i = 0; i < 100000; ++i) {
    const uint32_t a = gen(), b = gen();
    ASSERT_EQ(mulHi32(a, b), uint32_t((uint64_t(a) * b) >> 32)) << a << " x " << b;
  }
}

// Every index of [0, count) gets floor or ceil of 2^32 / count bit patterns: the index drawn
// from bits b is floor(b count / 2^32), so index i takes b in [ceil(i 2^32 / count),
// ceil((i + 1) 2^32 / count)). Checked at the paper's largest light count, where a 24-bit float
// gives buckets of 4 or 5 patterns (a 25 % difference in probability).
TEST(SharedRng, UniformIndexGivesEveryIndexTheSameShareOfBitPatterns) {
  for (const uint32_t count : {1u, 3u, 7u, 1000u, 3400000u, 0x80000001u, 0xffffffffu}) {
    const uint64_t floorShare = (uint64_t(1) << 32) / count;
    for (const uint32_t i : {0u, 1u, count / 2u, count - 1u}) {
      if (i >= count) continue;
      const uint64_t first = ((uint64_t(i) << 32) + count - 1) / count;
      const uint64_t end = ((uint64_t(i + 1) << 32) + count - 1) / count;
      EXPECT_EQ(uniformIndex(uint32_t(first), count), i) << count;
      if (first > 0) {
        EXPECT_EQ(uniformIndex(uint32_t(first - 1), count), i - 1) << count;
      }
      if (end <= 0xffffffffull) {
        EXPECT_EQ(uniformIndex(uint32_t(end), count), i + 1) << count;
      }
      EXPECT_EQ(uniformIndex(uint32_t(end - 1), count), i) << count;
      EXPECT_GE(end - first, floorShare) << count;
      EXPECT_LE(end - first, floorShare + 1) << count;
    }
  }
}

TEST(SharedSampling, OrthonormalBasisIsOrthonormalAndRightHanded) {
  std::mt19937 gen(3);
  std::normal_distribution<float> g;
  std::vector<vec3> normals = {vec3(0, 0, -1), vec3(0, 0, 1), vec3(1, 0, 0), vec3(0, -1, 0),
                               normalize(vec3(1e-4f, 0.0f, -1.0f)), normalize(vec3(0.0f, 1e-4f, 1.0f))};
  for (int i = 0; i < 100000; ++i) normals.push_back(normalize(vec3(g(gen), g(gen), g(gen))));
  for (const vec3& n : normals) {
    vec3 t, b;
    orthonormalBasis(n, t, b);
    ASSERT_NEAR(length(t), 1.0f, 1e-5f) << n.x << " " << n.y << " " << n.z;
    ASSERT_NEAR(length(b), 1.0f, 1e-5f);
    ASSERT_NEAR(dot(t, b), 0.0f, 1e-5f);
    ASSERT_NEAR(dot(t, n), 0.0f, 1e-5f);
    ASSERT_NEAR(dot(b, n), 0.0f, 1e-5f);
    ASSERT_LT(length(cross(t, b) - n), 1e-5f);  // (t, b, n) right-handed, as in Duff et al.
  }
}

TEST(SharedSampling, TriangleBarycentricsAreValidAndUniformByArea) {
  // On a grid of u covering [0,1)^2 the barycentrics sum to 1 and are non-negative.
  for (int i = 0; i < 256; ++i) {
    for (int j = 0; j < 256; ++j) {
      const vec3 b = sampleTriangleBarycentrics(vec2(i / 256.0f, j / 256.0f));
      ASSERT_GE(b.x, 0.0f);
      ASSERT_GE(b.y, 0.0f);
      ASSERT_GE(b.z, 0.0f);
      ASSERT_NEAR(b.x + b.y + b.z, 1.0f, 1e-6f);
    }
  }
  // Uniform by area: the mass in the region b1 >= t is (1 - t)^2 (a similar triangle). Check
  // the counts in 8 bands of b1 against the exact band probabilities with chi-squared.
  const int n = 400000, bands = 8;
  std::vector<double> count(bands, 0.0);
  Rng r = rngInit(uvec2(5, 5), 0, 9);
  for (int i = 0; i < n; ++i) {
    const vec3 b = sampleTriangleBarycentrics(vec2(rngNext(r), rngNext(r)));
    count[size_t(std::min(bands - 1, int(b.y * bands)))] += 1;  // band of b1
  }
  double chi2 = 0;
  for (int k = 0; k < bands; ++k) {
    const double lo = double(k) / bands, hi = double(k + 1) / bands;
    const double p = (1 - lo) * (1 - lo) - (1 - hi) * (1 - hi);
    chi2 += (count[k] - n * p) * (count[k] - n * p) / (n * p);
  }
  EXPECT_LT(chi2, chiSquaredCritical1e4(bands - 1));
}

}  // namespace
}  // namespace restir::shared
