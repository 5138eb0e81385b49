// SharedReservoir.*: the weighted reservoir of shaders/shared/reservoir.h, run on the CPU.
// Every statistical tolerance comes from the trial count: frequencies within 5 binomial sigma,
// Monte Carlo means within 5 standard errors (from the sample variance), two-sample
// chi-squared against the critical value at p = 1e-4 for its degrees of freedom.
#include <gtest/gtest.h>

#include <array>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include "common/test_stats.h"
#include "shared/reservoir.h"

namespace restir::shared {
namespace {

using restir::test::chiSquaredCritical1e4;
using restir::test::MeanVar;

// Uniform float in [0,1) on the 24-bit grid (std::uniform_real_distribution<float> may return 1).
float uniform01(std::mt19937& gen) { return float(gen() >> 8) * (1.0f / 16777216.0f); }

TEST(SharedReservoir, SelectionFrequencyIsWeightOverSumWithinFiveSigma) {
  // Seven weights over three orders of magnitude, one zero.
  const std::array<float, 7> w = {0.01f, 0.3f, 2.0f, 0.0f, 10.0f, 0.07f, 1.0f};
  double sum = 0;
  for (float x : w) sum += x;
  const int trials = 200000;
  std::array<int, 7> count{};
  std::mt19937 gen(12345);
  for (int t = 0; t < trials; ++t) {
    Reservoir r = reservoirEmpty();
    for (uint k = 0; k < w.size(); ++k) reservoirStream(r, k, vec2(0.0f), 1.0f, w[k], uniform01(gen));
    ASSERT_NE(r.lightIndex, kInvalidLight);
    ASSERT_FLOAT_EQ(r.wSum, float(sum));
    ++count[r.lightIndex];
  }
  for (size_t k = 0; k < w.size(); ++k) {
    const double p = w[k] / sum;
    const double freq = double(count[k]) / trials;
    const double sigma = std::sqrt(p * (1 - p) / trials);
    if (w[k] == 0.0f) {
      EXPECT_EQ(count[k], 0) << "zero-weight candidate chosen";
    } else {
      EXPECT_NEAR(freq, p, 5 * sigma) << "candidate " << k << " weight " << w[k];
    }
  }
}

TEST(SharedReservoir, StreamIgnoresZeroNegativeNanAndInfiniteWeights) {
  Reservoir r = reservoirEmpty();
  EXPECT_FALSE(reservoirStream(r, 1, vec2(0.5f), 1.0f, 0.0f, 0.0f));
  EXPECT_FALSE(reservoirStream(r, 2, vec2(0.5f), 1.0f, -1.0f, 0.0f));
  EXPECT_FALSE(reservoirStream(r, 3, vec2(0.5f), 1.0f, std::numeric_limits<float>::quiet_NaN(), 0.0f));
  EXPECT_FALSE(reservoirStream(r, 5, vec2(0.5f), 1.0f, std::numeric_limits<float>::infinity(), 0.0f));
  EXPECT_EQ(r.lightIndex, kInvalidLight);
  EXPECT_EQ(r.wSum, 0.0f);
  // The first positive candidate is always taken (u * w < w for u in [0,1)).
  EXPECT_TRUE(reservoirStream(r, 4, vec2(0.25f, 0.75f), 2.0f, 3.0f, 0.999999f));
  EXPECT_EQ(r.lightIndex, 4u);
  EXPECT_EQ(r.uv, vec2(0.25f, 0.75f));
  EXPECT_EQ(r.targetPdf, 2.0f);
  EXPECT_EQ(r.wSum, 3.0f);
}

// The RIS candidate stream skips a candidate whose source density is 0 or whose weight is not
// positive and finite, before it reaches wSum: the candidates after a NaN or infinite one are
// still selected with probability w / wSum (adding the NaN to wSum first, as path tracing's
// copy of the loop once did, would leave every later comparison u wSum < w false).
TEST(SharedReservoir, RisCandidateStreamSkipsBadCandidatesBeforeTheSum) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  // (target, source pdf): bad ones first, then three good ones with weights 1, 2, 5 (x 1/M).
  const std::array<std::array<float, 2>, 8> candidates = {{{nan, 1.0f}, {inf, 1.0f}, {1.0f, 0.0f}, {-2.0f, 1.0f},
                                                            {1.0f, nan}, {1.0f, 1.0f}, {4.0f, 2.0f}, {5.0f, 1.0f}}};
  const float invM = 1.0f / float(candidates.size());
  const int trials = 100000;
  std::array<int, 8> count{};
  std::mt19937 gen(31);
  for (int t = 0; t < trials; ++t) {
    Reservoir r = reservoirEmpty();
    for (uint k = 0; k < candidates.size(); ++k) {
      risStreamCandidate(r, k, vec2(0.5f), candidates[k][0], candidates[k][1], invM, uniform01(gen));
    }
    ASSERT_FLOAT_EQ(r.wSum, 8.0f * invM);
    ASSERT_LT(r.lightIndex, candidates.size());
    ++count[r.lightIndex];
  }
  for (int k = 0; k < 5; ++k) EXPECT_EQ(count[k], 0) << "bad candidate " << k << " selected";
  const double p[3] = {1.0 / 8.0, 2.0 / 8.0, 5.0 / 8.0};
  for (int g = 0; g < 3; ++g) {
    const double sigma = std::sqrt(p[g] * (1 - p[g]) / trials);
    EXPECT_NEAR(double(count[5 + g]) / trials, p[g], 5 * sigma) << "good candidate " << g;
  }
}

// --- A 1D toy problem on [0,1]: E[f(Y) W] must equal the integral of f ----------------------
// The sample Y is stored in uv.x; lightIndex 0 marks "has a sample".

struct Toy {
  std::function<float(float)> pHat;     // target
  std::function<float(float)> f;        // integrand
  std::function<float(float)> sourceX;  // u -> x ~ p
  std::function<float(float)> sourcePdf;
};

float targetQuadratic(float x) { return x * x + 0.1f; }
float integrandCubicLaw(float x) { return 3.0f * x * x; }  // integral over [0,1] = 1

Toy uniformSourceToy() {
  return {targetQuadratic, integrandCubicLaw, [](float u) { return u; }, [](float) { return 1.0f; }};
}
// p(x) = 2x, sampled by x = sqrt(u) (kept away from 0 where the pdf vanishes: u > 0 always
// except u == 0, which gives x = 0, pdf = 0; that candidate is skipped).
Toy linearSourceToy() {
  return {targetQuadratic, integrandCubicLaw, [](float u) { return std::sqrt(u); }, [](float x) { return 2.0f * x; }};
}

// RIS with M candidates from the toy's source (risStreamCandidate, as initial.rgen and
// path_tracing.glsl run it): w_i = pHat / (M p), W = wSum / pHat(Y).
Reservoir risToy(const Toy& toy, int M, std::mt19937& gen) {
  Reservoir r = reservoirEmpty();
  for (int i = 0; i < M; ++i) {
    const float x = toy.sourceX(uniform01(gen));
    risStreamCandidate(r, 0u, vec2(x, 0.0f), toy.pHat(x), toy.sourcePdf(x), 1.0f / float(M), uniform01(gen));
  }
  r.M = float(M);
  reservoirFinalize(r, 1.0f);
  return r;
}

double contribution(const Toy& toy, const Reservoir& r) {
  return r.lightIndex == kInvalidLight ? 0.0 : double(toy.f(r.uv.x)) * double(r.W);
}

void expectUnbiased(const Toy& toy, double truth, int M, int trials, uint32_t seed, const char* what) {
  std::mt19937 gen(seed);
  MeanVar mv;
  for (int t = 0; t < trials; ++t) mv.add(contribution(toy, risToy(toy, M, gen)));
  const double se = mv.standardError();
  EXPECT_GT(se, 0.0);
  EXPECT_NEAR(mv.mean, truth, 5 * se) << what << " M=" << M << " trials=" << trials;
}

TEST(SharedReservoir, RisEstimateOfIntegralIsUnbiasedUniformSource) {
  for (int M : {1, 4, 32}) expectUnbiased(uniformSourceToy(), 1.0, M, 100000, 100u + uint32_t(M), "uniform source");
}

TEST(SharedReservoir, RisEstimateOfIntegralIsUnbiasedLinearSource) {
  for (int M : {1, 4, 32}) expectUnbiased(linearSourceToy(), 1.0, M, 100000, 200u + uint32_t(M), "p(x)=2x source");
}

TEST(SharedReservoir, RisIsUnbiasedWhenTargetAndIntegrandVanishOnHalfTheDomain) {
  // pHat = x and f = x^2 on (0.5, 1], both 0 on [0, 0.5]: integral of f = (1 - 1/8) / 3 = 7/24.
  // Trials where every candidate lands in [0, 0.5] leave the reservoir empty (W = 0).
  Toy toy = uniformSourceToy();
  toy.pHat = [](float x) { return x > 0.5f ? x : 0.0f; };
  toy.f = [](float x) { return x > 0.5f ? x * x : 0.0f; };
  for (int M : {1, 4, 32}) expectUnbiased(toy, 7.0 / 24.0, M, 100000, 300u + uint32_t(M), "half-zero target");
  toy.sourceX = [](float u) { return std::sqrt(u); };
  toy.sourcePdf = [](float x) { return 2.0f * x; };
  for (int M : {1, 4, 32}) expectUnbiased(toy, 7.0 / 24.0, M, 100000, 400u + uint32_t(M), "half-zero target, p=2x");
}

TEST(SharedReservoir, EmptyResultsHaveZeroWeight) {
  Toy toy = uniformSourceToy();
  toy.pHat = [](float x) { return x > 0.5f ? x : 0.0f; };
  std::mt19937 gen(7);
  int empties = 0;
  for (int t = 0; t < 1000; ++t) {
    const Reservoir r = risToy(toy, 1, gen);
    if (r.lightIndex == kInvalidLight) {
      ++empties;
      EXPECT_EQ(r.W, 0.0f);
    } else {
      EXPECT_GT(r.uv.x, 0.5f);
      EXPECT_GT(r.W, 0.0f);
    }
  }
  EXPECT_GT(empties, 0);  // P(no empty in 1000) = 2^-1000
}

// Streaming merge of reservoirs over disjoint candidate subsets, each merged with
// w_i = c_i pHat(y_i) W_i and finalised with normalizer sum(c_i): with the same target and
// source in every subset this is exactly one-shot RIS over all candidates, in distribution.
TEST(SharedReservoir, StreamingMergeMatchesOneShotRisInDistribution) {
  const Toy toy = linearSourceToy();
  const std::array<int, 3> subsetM = {2, 4, 6};
  const int totalM = 12;
  const int trials = 100000;
  const int bins = 20;
  std::vector<double> histMerged(bins, 0), histOneShot(bins, 0);
  MeanVar mvMerged, mvOneShot;
  std::mt19937 genA(2024), genB(4048);
  for (int t = 0; t < trials; ++t) {
    Reservoir merged = reservoirEmpty();
    float confidence = 0.0f;
    for (int Mi : subsetM) {
      const Reservoir ri = risToy(toy, Mi, genA);
      const float wi = ri.M * ri.targetPdf * ri.W;  // c_i pHat(y_i) W_i, same target
      reservoirStream(merged, ri.lightIndex, ri.uv, ri.targetPdf, wi, uniform01(genA));
      confidence += ri.M;
    }
    merged.M = confidence;
    reservoirFinalize(merged, confidence);
    const Reservoir oneShot = risToy(toy, totalM, genB);
    ASSERT_NE(merged.lightIndex, kInvalidLight);  // pHat > 0 everywhere
    ASSERT_NE(oneShot.lightIndex, kInvalidLight);
    histMerged[std::min(bins - 1, int(merged.uv.x * bins))] += 1;
    histOneShot[std::min(bins - 1, int(oneShot.uv.x * bins))] += 1;
    mvMerged.add(contribution(toy, merged));
    mvOneShot.add(contribution(toy, oneShot));
  }
  // Two-sample chi-squared with equal sample sizes: sum (a - b)^2 / (a + b), bins - 1 dof.
  double chi2 = 0;
  int dof = -1;
  for (int b = 0; b < bins; ++b) {
    const double s = histMerged[b] + histOneShot[b];
    if (s == 0) continue;
    chi2 += (histMerged[b] - histOneShot[b]) * (histMerged[b] - histOneShot[b]) / s;
    ++dof;
  }
  ASSERT_GT(dof, 10);
  EXPECT_LT(chi2, chiSquaredCritical1e4(dof)) << "dof " << dof;
  const double seDiff = std::hypot(mvMerged.standardError(), mvOneShot.standardError());
  EXPECT_NEAR(mvMerged.mean, mvOneShot.mean, 5 * seDiff);
  EXPECT_NEAR(mvMerged.mean, 1.0, 5 * mvMerged.standardError());
  EXPECT_NEAR(mvOneShot.mean, 1.0, 5 * mvOneShot.standardError());
}

TEST(SharedReservoir, FinalizeIsWeightSumOverNormalizerTimesTarget) {
  Reservoir r = reservoirEmpty();
  reservoirStream(r, 3u, vec2(0.1f, 0.2f), 2.0f, 6.0f, 0.0f);
  reservoirFinalize(r, 3.0f);
  EXPECT_FLOAT_EQ(r.W, 6.0f / (3.0f * 2.0f));
  reservoirFinalize(r, 1.0f);
  EXPECT_FLOAT_EQ(r.W, 3.0f);
  EXPECT_TRUE(reservoirValid(r));
  reservoirFinalize(r, 0.0f);  // no confidence: nothing to normalise by
  EXPECT_EQ(r.W, 0.0f);
  EXPECT_FALSE(reservoirValid(r));

  Reservoir empty = reservoirEmpty();
  reservoirFinalize(empty, 1.0f);
  EXPECT_EQ(empty.W, 0.0f);
  EXPECT_FALSE(reservoirValid(empty));

  Reservoir zeroTarget = reservoirEmpty();
  reservoirStream(zeroTarget, 1u, vec2(0.5f), 0.0f, 1.0f, 0.0f);
  ASSERT_EQ(zeroTarget.lightIndex, 1u);
  reservoirFinalize(zeroTarget, 1.0f);
  EXPECT_EQ(zeroTarget.W, 0.0f);
  EXPECT_FALSE(reservoirValid(zeroTarget));
}

TEST(SharedReservoir, Unorm16RoundTripsEveryCodeAndQuantizeIsIdempotent) {
  for (uint code = 0; code <= 0xFFFFu; ++code) {
    const uint packed = code | ((0xFFFFu - code) << 16u);
    ASSERT_EQ(packUnorm16x2(unpackUnorm16x2(packed)), packed) << code;
  }
  EXPECT_EQ(unpackUnorm16x2(packUnorm16x2(vec2(0.0f, 1.0f))), vec2(0.0f, 1.0f));
  EXPECT_EQ(packUnorm16x2(vec2(-3.0f, 7.0f)), 0xFFFF0000u);  // clamped
  std::mt19937 gen(99);
  for (int i = 0; i < 10000; ++i) {
    const vec2 v(uniform01(gen), uniform01(gen));
    const vec2 q = quantizeUnorm16x2(v);
    EXPECT_EQ(quantizeUnorm16x2(q), q);
    EXPECT_LE(std::abs(q.x - v.x), 0.5f / 65535.0f + 1e-7f);
    EXPECT_LE(std::abs(q.y - v.y), 0.5f / 65535.0f + 1e-7f);
  }
}

// Every stored field survives exactly, the visibility state beside any light index up to the
// largest, for targetPdf on its rounding grid (what evaluateLight returns) and M a half;
// wSum, needed only while candidates stream in, is not stored and unpacks as 0.
TEST(SharedReservoir, PackUnpackPreservesEveryStoredFieldExactly) {
  static_assert(sizeof(PackedReservoir) <= 32);
  EXPECT_EQ(sizeof(PackedReservoir), 16u);
  std::mt19937 gen(5);
  for (int i = 0; i < 10000; ++i) {
    Reservoir r;
    r.lightIndex = i % 3 == 0 ? kMaxReservoirLights - 1u - gen() % 4u : gen() % 100000u;
    r.visibility = i % 5 == 0 ? kVisibilityUnknown : visibilityKnown(gen() % 2u == 0u, gen() % 4u);
    r.uv = quantizeUnorm16x2(vec2(uniform01(gen), uniform01(gen)));
    r.targetPdf = reservoirRoundTargetPdf(std::ldexp(uniform01(gen) + 0.5f, int(gen() % 200) - 100));
    r.wSum = std::ldexp(uniform01(gen) + 0.5f, int(gen() % 40) - 20);
    r.M = i % 7 == 0 ? 0.25f * float(gen() % 2048u) : float(gen() % 2049u);  // halves: exact
    r.W = std::ldexp(uniform01(gen) + 0.5f, int(gen() % 40) - 20);
    const Reservoir u = reservoirUnpack(reservoirPack(r));
    ASSERT_EQ(u.lightIndex, r.lightIndex);
    ASSERT_EQ(u.visibility, r.visibility);
    ASSERT_EQ(u.uv, r.uv);
    ASSERT_EQ(u.targetPdf, r.targetPdf);
    ASSERT_EQ(u.wSum, 0.0f);
    ASSERT_EQ(u.M, r.M);
    ASSERT_EQ(u.W, r.W);
  }
  // M above 2048 keeps a half's precision; beyond the half range it is clamped, not infinite.
  Reservoir big = reservoirEmpty();
  big.lightIndex = 7u;
  big.targetPdf = 1.0f;
  big.W = 1.0f;
  big.M = 4001.0f;
  EXPECT_NEAR(reservoirUnpack(reservoirPack(big)).M, 4001.0f, 4001.0f / 2048.0f);
  big.M = 1e6f;
  EXPECT_EQ(reservoirUnpack(reservoirPack(big)).M, kHalfMax);
  // The empty reservoir survives as empty.
  const Reservoir e = reservoirUnpack(reservoirPack(reservoirEmpty()));
  EXPECT_EQ(e.lightIndex, kInvalidLight);
  EXPECT_EQ(e.visibility, kVisibilityUnknown);
  EXPECT_EQ(e.W, 0.0f);
}

// The stored targetPdf: within 2^-13 relative of the value (12 mantissa bits, rounded to
// nearest) over fp32's whole normal range, idempotent, monotone, positive for every positive
// value (rounding keeps the target's support), 0 for 0, and a value unpacking rejects for
// negative, infinite or NaN input.
TEST(SharedReservoir, TargetPdfRoundingKeepsRangeSupportAndOrder) {
  std::mt19937 gen(17);
  float previous = 0.0f;
  for (int e = -126; e <= 127; ++e) {
    for (int k = 0; k < 200; ++k) {
      const float p = std::ldexp(1.0f + uniform01(gen) * 0.999f, e);
      if (!std::isfinite(p)) continue;
      const float q = reservoirRoundTargetPdf(p);
      ASSERT_TRUE(std::isfinite(q)) << p;
      ASSERT_LE(std::abs(q - p), p * std::ldexp(1.0f, -13)) << p;
      ASSERT_EQ(reservoirRoundTargetPdf(q), q) << p;
    }
    const float here = reservoirRoundTargetPdf(std::ldexp(1.0f, e));
    ASSERT_GT(here, previous) << e;
    previous = here;
  }
  EXPECT_EQ(reservoirRoundTargetPdf(0.0f), 0.0f);
  EXPECT_GT(reservoirRoundTargetPdf(1e-44f), 0.0f) << "a denormal target stays in the support";
  EXPECT_EQ(reservoirRoundTargetPdf(std::numeric_limits<float>::max()),
            reservoirRoundTargetPdf(reservoirRoundTargetPdf(std::numeric_limits<float>::max())));
  EXPECT_TRUE(std::isfinite(reservoirRoundTargetPdf(std::numeric_limits<float>::max())));
  for (float bad : {-1.0f, std::numeric_limits<float>::infinity(), std::nanf("")}) {
    Reservoir r = reservoirEmpty();
    r.lightIndex = 3u;
    r.targetPdf = bad;
    r.M = 1.0f;
    r.W = 1.0f;
    EXPECT_FALSE(reservoirValid(reservoirUnpack(reservoirPack(r)))) << bad;
  }
}

// Final-visibility state: known / visible / age round-trip, aging stops at the limit, unknown
// stays unknown, and a newly streamed sample forgets what was known of the old one.
TEST(SharedReservoir, VisibilityStateAgesAndIsForgottenWithANewSample) {
  for (bool visible : {false, true}) {
    for (uint32_t age = 0; age <= kVisibilityMaxAge; ++age) {
      const uint32_t v = visibilityKnown(visible, age);
      EXPECT_TRUE(visibilityIsKnown(v));
      EXPECT_EQ(visibilityIsVisible(v), visible);
      EXPECT_EQ(visibilityAge(v), age);
      EXPECT_LT(v, 16u) << "the state must fit the light index's top 4 bits";
      for (uint32_t maxAge = 0; maxAge <= kVisibilityMaxAge + 2; ++maxAge) {
        const uint32_t older = visibilityAged(v, maxAge);
        if (age + 1 > std::min(maxAge, kVisibilityMaxAge)) {
          EXPECT_EQ(older, kVisibilityUnknown) << age << " " << maxAge;
        } else {
          EXPECT_EQ(older, visibilityKnown(visible, age + 1)) << age << " " << maxAge;
        }
      }
    }
  }
  EXPECT_FALSE(visibilityIsKnown(kVisibilityUnknown));
  EXPECT_EQ(visibilityAged(kVisibilityUnknown, 3), kVisibilityUnknown);

  Reservoir r = reservoirEmpty();
  ASSERT_TRUE(reservoirStream(r, 3u, vec2(0.25f), 1.0f, 1.0f, 0.0f));
  r.visibility = visibilityKnown(true, 0);
  EXPECT_FALSE(reservoirStream(r, 4u, vec2(0.5f), 1.0f, 1.0f, 0.99f)) << "u * wSum >= w keeps the sample";
  EXPECT_EQ(r.visibility, visibilityKnown(true, 0)) << "a kept sample keeps its visibility";
  ASSERT_TRUE(reservoirStream(r, 5u, vec2(0.75f), 1.0f, 1.0f, 0.0f));
  EXPECT_EQ(r.lightIndex, 5u);
  EXPECT_EQ(r.visibility, kVisibilityUnknown);
}

TEST(SharedReservoir, UnpackEmptiesReservoirsWithNanInfOrNegativeFields) {
  const float bad[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                       -std::numeric_limits<float>::infinity(), -1.0f, -1e-30f};
  for (int field = 0; field < 3; ++field) {
    for (float b : bad) {
      Reservoir r;
      r.lightIndex = 7u;
      r.uv = vec2(0.5f);
      r.targetPdf = 1.0f;
      r.wSum = 2.0f;
      r.M = 3.0f;
      r.W = 4.0f;
      r.visibility = visibilityKnown(true, 1);
      float* f[] = {&r.targetPdf, &r.M, &r.W};  // the stored weights (wSum is not stored)
      *f[field] = b;
      const Reservoir u = reservoirUnpack(reservoirPack(r));
      EXPECT_EQ(u.lightIndex, kInvalidLight) << "field " << field << " value " << b;
      EXPECT_EQ(u.W, 0.0f) << "field " << field << " value " << b;
      EXPECT_EQ(u.wSum, 0.0f);
      EXPECT_EQ(u.M, 0.0f);
      EXPECT_FALSE(reservoirValid(u));
    }
  }
}

}  // namespace
}  // namespace restir::shared
