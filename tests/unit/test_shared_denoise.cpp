// SharedDenoise.*: the denoiser maths of shaders/shared/denoise.h on the CPU: kernel
// normalisation, the edge-stopping functions (1 at identity, monotone in the difference), the
// temporal blend factor, variance from moments, the moments' half-float storage form and the
// demodulation albedo.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <random>
#include <vector>

#include <glm/gtc/packing.hpp>

#include "shared/denoise.h"
#include "shared/octahedral.h"

namespace restir::shared {
namespace {

TEST(SharedDenoise, B3SplineKernelSumsToOneAndIsSymmetric) {
  float sum1 = 0.0f, sum2 = 0.0f;
  for (int i = -2; i <= 2; ++i) {
    sum1 += b3SplineWeight(i);
    EXPECT_EQ(b3SplineWeight(i), b3SplineWeight(-i));
    for (int j = -2; j <= 2; ++j) sum2 += b3SplineWeight(i) * b3SplineWeight(j);
  }
  EXPECT_FLOAT_EQ(sum1, 1.0f);
  EXPECT_FLOAT_EQ(sum2, 1.0f);
  EXPECT_FLOAT_EQ(b3SplineWeight(0), 6.0f / 16.0f);
  EXPECT_FLOAT_EQ(b3SplineWeight(1), 4.0f / 16.0f);
  EXPECT_FLOAT_EQ(b3SplineWeight(2), 1.0f / 16.0f);
  EXPECT_EQ(b3SplineWeight(3), 0.0f);
  EXPECT_EQ(b3SplineWeight(-3), 0.0f);
}

TEST(SharedDenoise, Gaussian3KernelSumsToOne) {
  float sum = 0.0f;
  for (int i = -1; i <= 1; ++i) {
    for (int j = -1; j <= 1; ++j) sum += gaussian3Weight(i) * gaussian3Weight(j);
  }
  EXPECT_FLOAT_EQ(sum, 1.0f);
  EXPECT_EQ(gaussian3Weight(2), 0.0f);
}

TEST(SharedDenoise, GaussianWeightIsOneAtZeroAndDecreasing) {
  EXPECT_FLOAT_EQ(gaussianWeight(0.0f, 2.0f), 1.0f);
  EXPECT_NEAR(gaussianWeight(4.0f, 2.0f), std::exp(-0.5f), 1e-6f);  // one sigma
  float last = 1.0f;
  for (float d = 0.25f; d < 20.0f; d += 0.25f) {
    const float w = gaussianWeight(d * d, 2.0f);
    EXPECT_LT(w, last);
    last = w;
  }
  EXPECT_EQ(gaussianWeight(0.0f, 0.0f), 1.0f);
  EXPECT_EQ(gaussianWeight(1.0f, 0.0f), 0.0f);
}

TEST(SharedDenoise, NormalWeightIsOneForEqualNormalsAndMonotoneInAngle) {
  const vec3 n(0.0f, 0.0f, 1.0f);
  EXPECT_FLOAT_EQ(normalWeight(n, n, 128.0f), 1.0f);
  float last = 1.0f;
  for (float deg = 1.0f; deg <= 90.0f; deg += 1.0f) {
    const float a = deg * 3.14159265f / 180.0f;
    const float w = normalWeight(n, vec3(std::sin(a), 0.0f, std::cos(a)), 128.0f);
    EXPECT_LE(w, last);
    last = w;
  }
  EXPECT_EQ(normalWeight(n, -n, 128.0f), 0.0f);  // back-facing
  EXPECT_EQ(normalWeight(n, vec3(1.0f, 0.0f, 0.0f), 0.0f), 1.0f);  // power 0 ignores normals
  // sigma_n = 128 keeps about half the weight at 6 degrees: cos(6 deg)^128 = 0.497.
  EXPECT_NEAR(normalWeight(n, vec3(std::sin(0.10472f), 0.0f, std::cos(0.10472f)), 128.0f), 0.497f, 0.01f);
}

TEST(SharedDenoise, DepthWeightIsOneAtEqualDepthAndMonotone) {
  EXPECT_FLOAT_EQ(svgfDepthWeight(5.0f, 5.0f, 0.0f, 1.0f), 1.0f);
  EXPECT_FLOAT_EQ(svgfDepthWeight(5.0f, 5.0f, 0.3f, 1.0f), 1.0f);
  float last = 1.0f;
  for (float dz = 0.01f; dz < 2.0f; dz += 0.01f) {
    const float w = svgfDepthWeight(5.0f, 5.0f + dz, 0.1f, 1.0f);
    EXPECT_LT(w, last);
    EXPECT_EQ(w, svgfDepthWeight(5.0f, 5.0f - dz, 0.1f, 1.0f));
    last = w;
  }
  // A depth change the gradient predicts (dz = the estimate) keeps e^-1; a larger expected
  // change (a steeper surface) tolerates more.
  EXPECT_NEAR(svgfDepthWeight(5.0f, 5.1f, 0.1f, 1.0f), std::exp(-1.0f), 1e-3f);
  EXPECT_GT(svgfDepthWeight(5.0f, 5.1f, 0.5f, 1.0f), svgfDepthWeight(5.0f, 5.1f, 0.1f, 1.0f));
  // A jump between front-parallel planes (no gradient) is rejected outright.
  EXPECT_LT(svgfDepthWeight(5.0f, 6.0f, 0.0f, 1.0f), 1e-30f);
}

TEST(SharedDenoise, LuminanceWeightIsOneAtEqualLuminanceAndLoosensWithVariance) {
  EXPECT_FLOAT_EQ(svgfLuminanceWeight(0.7f, 0.7f, 0.2f, 4.0f), 1.0f);
  float last = 1.0f;
  for (float dl = 0.05f; dl < 5.0f; dl += 0.05f) {
    const float w = svgfLuminanceWeight(0.7f, 0.7f + dl, 0.2f, 4.0f);
    EXPECT_LT(w, last);
    last = w;
  }
  // Higher standard deviation (noisier pixel) accepts larger differences.
  EXPECT_GT(svgfLuminanceWeight(0.7f, 1.5f, 0.5f, 4.0f), svgfLuminanceWeight(0.7f, 1.5f, 0.1f, 4.0f));
  EXPECT_NEAR(svgfLuminanceWeight(0.0f, 0.8f, 0.2f, 4.0f), std::exp(-1.0f), 1e-3f);
}

TEST(SharedDenoise, TemporalAlphaIsAMeanForShortHistories) {
  EXPECT_FLOAT_EQ(temporalAlpha(1.0f, 0.2f), 1.0f);   // no history: this frame only
  EXPECT_FLOAT_EQ(temporalAlpha(2.0f, 0.2f), 0.5f);   // mean of two
  EXPECT_FLOAT_EQ(temporalAlpha(4.0f, 0.2f), 0.25f);
  EXPECT_FLOAT_EQ(temporalAlpha(10.0f, 0.2f), 0.2f);  // the paper's alpha from 5 frames on
  EXPECT_FLOAT_EQ(temporalAlpha(0.0f, 0.2f), 1.0f);
  // Blending a sequence with these factors gives the running mean while 1 / n > alpha.
  float mean = 0.0f;
  const float values[] = {1.0f, 3.0f, 2.0f, 6.0f};
  for (int i = 0; i < 4; ++i) mean = mix(mean, values[i], temporalAlpha(float(i + 1), 0.2f));
  EXPECT_FLOAT_EQ(mean, 3.0f);
}

TEST(SharedDenoise, VarianceFromMomentsIsNonNegative) {
  // Samples 1 and 3: mu_1 = 2, mu_2 = 5, variance 1.
  EXPECT_FLOAT_EQ(varianceFromMoments(2.0f, 5.0f), 1.0f);
  EXPECT_EQ(varianceFromMoments(2.0f, 3.9f), 0.0f);  // rounding below zero is clamped
}

// The moment images are rg16f: what an image store and load does to a vec2.
vec2 throughHalf(vec2 v) { return glm::unpackHalf2x16(glm::packHalf2x16(v)); }

TEST(SharedDenoise, MomentStorageKeepsTheVarianceInHalfFloats) {
  // mean, variance: bright with a small variance (where raw moments in halves cancel to
  // nothing), dark (a variance in the half's subnormals), ordinary, and no variance.
  const float cases[][2] = {{100.0f, 1.0f}, {100.0f, 1e-2f}, {1e-3f, 1e-6f}, {0.7f, 0.3f}, {5000.0f, 4e4f}, {2.0f, 0.0f}};
  for (const auto& c : cases) {
    const float mean = c[0], variance = c[1];
    const vec2 mu(mean, variance + mean * mean);
    const vec2 back = momentsFromStorage(throughHalf(momentsToStorage(mu)));
    EXPECT_NEAR(back.x, mean, mean * 1e-3f) << mean;
    // The variance to the half's precision of sigma (2^-11, twice that squared) plus fp32
    // rounding of mu_2, which holds mean^2 as well.
    const float tolerance = 2.0f * variance / 2048.0f + 4.0f * 1.2e-7f * mu.y;
    EXPECT_NEAR(varianceFromMoments(back.x, back.y), variance, tolerance) << mean << " " << variance;
    // What raw moments stored as halves would have kept of the first case's variance: nothing.
    if (mean == 100.0f && variance == 1.0f) {
      const vec2 raw = throughHalf(mu);
      EXPECT_GT(std::abs(varianceFromMoments(raw.x, raw.y) - variance), 100.0f * tolerance);
    }
  }
  // Out of the half's range: clamped, never an infinity.
  const vec2 huge = momentsToStorage(vec2(1e6f, 1e13f));
  EXPECT_EQ(huge.x, kHalfMax);
  EXPECT_EQ(huge.y, kHalfMax);
  EXPECT_EQ(momentsToStorage(vec2(0.0f)), vec2(0.0f));
}

TEST(SharedDenoise, LuminanceAndDemodulation) {
  EXPECT_FLOAT_EQ(luminance(vec3(1.0f)), 1.0f);
  EXPECT_FLOAT_EQ(luminance(vec3(0.0f, 1.0f, 0.0f)), 0.7152f);
  const vec3 a = demodulationAlbedo(vec3(0.5f, 0.0f, 1.0f));
  EXPECT_FLOAT_EQ(a.x, 0.5f);
  EXPECT_FLOAT_EQ(a.y, kDemodulationEpsilon);
  EXPECT_FLOAT_EQ(a.z, 1.0f);
  // Demodulation then modulation is the identity.
  const vec3 lighting(0.3f, 0.2f, 0.9f);
  const vec3 back = (lighting / a) * a;
  EXPECT_NEAR(back.y, lighting.y, 1e-6f);
}


// Octahedral encoding of the SVGF guide normals: exact round trip in float, and after the
// snorm16 x 2 quantisation the GPU applies (glm::packSnorm2x16 is GLSL's packSnorm2x16) an
// angular error below 1e-4 rad, so SVGF's normal weight (power 128) of a pixel with itself
// stays above 0.9999. Directions on the axes and in all octants, including z < 0 (the wrap).
TEST(SharedDenoise, OctahedralNormalsRoundTrip) {
  std::mt19937 g(11);
  std::normal_distribution<float> n01(0.0f, 1.0f);
  std::vector<vec3> dirs = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int i = 0; i < 20000; ++i) dirs.push_back(normalize(vec3(n01(g), n01(g), n01(g))));
  float worstFloat = 0.0f, worstQuantised = 0.0f;
  for (vec3 n : dirs) {
    const vec2 e = octEncode(n);
    ASSERT_LE(std::abs(e.x), 1.0f);
    ASSERT_LE(std::abs(e.y), 1.0f);
    worstFloat = std::max(worstFloat, length(octDecode(e) - n));
    const vec3 q = octDecode(glm::unpackSnorm2x16(glm::packSnorm2x16(e)));
    worstQuantised = std::max(worstQuantised, length(q - n));  // the chord: the angle to 1e-12
    EXPECT_GT(normalWeight(q, n, 128.0f), 0.9999f);
  }
  EXPECT_LT(worstFloat, 1e-6f);
  EXPECT_LT(worstQuantised, 1e-4f);
}

}  // namespace
}  // namespace restir::shared
