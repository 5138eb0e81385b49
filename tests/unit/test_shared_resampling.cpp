// SharedResampling.*: the reservoir-combination weights of shaders/shared/resampling.h (pairwise
// MIS in spatial reuse, the two-input balance heuristic in temporal reuse), run on the CPU on 1D
// toy problems: "pixels" on [0,1] with different targets, each resampling its own reservoir by
// RIS, combined at a canonical pixel the way src/passes/restir/reuse.glsl combines them.
// Monte Carlo means are within 5 standard errors (from the sample variance) of a value computed
// by quadrature: the integral of the canonical pixel's integrand, or, for a biased weighting,
// the expectation the generalised-RIS theory predicts for it (Lin et al. 2022: for independent
// inputs with unbiased contribution weights, E[f(Y) W] = integral of f(y) sum_j m_j(y) over the
// inputs j whose support holds y). Also: the neighbour pattern and the reuse heuristics.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "common/test_stats.h"
#include "shared/resampling.h"

namespace restir::shared {
namespace {

using restir::test::chiSquaredCritical1e4;
using restir::test::MeanVar;

float uniform01(std::mt19937& gen) { return float(gen() >> 8) * (1.0f / 16777216.0f); }

// ---- Toy pixels ---------------------------------------------------------------------------------

// A pixel of the toy: its target pHat (no visibility), its visibility V (1 or 0: "occluded"
// parts of the domain) and its candidate count M, which is its reservoir's confidence. Its
// reservoir is RIS over M uniform candidates with target pHat, then, with visibility reuse, W = 0
// for an occluded pick (as initial.rgen does): a sample of pHat V.
struct ToyPixel {
  std::function<float(float)> pHat;
  std::function<float(float)> V = [](float) { return 1.0f; };
  int M = 8;
  float target(float x, bool withVisibility) const { return withVisibility ? pHat(x) * V(x) : pHat(x); }
};

Reservoir toyReservoir(const ToyPixel& p, bool visibilityReuse, std::mt19937& gen) {
  Reservoir r = reservoirEmpty();
  const float invM = 1.0f / float(p.M);
  for (int i = 0; i < p.M; ++i) {
    const float x = uniform01(gen);
    risStreamCandidate(r, 0u, vec2(x, 0.0f), p.pHat(x), /* sourcePdf = */ 1.0f, invM, uniform01(gen));
  }
  r.M = float(p.M);
  reservoirFinalize(r, 1.0f);
  if (visibilityReuse && reservoirValid(r) && p.V(r.uv.x) == 0.0f) r.W = 0.0f;
  return r;
}

float ownTarget(const Reservoir& r) { return r.W > 0.0f ? r.targetPdf : 0.0f; }

enum class Weights {
  Pairwise,            // pairwise MIS, the inputs' targets as given (mirrors spatialReuse)
  Confidence,          // 1/M: m_j = c_j / sum c (the weights before pairwise MIS)
};

struct Combined {
  Reservoir r;
  double bound;  // (wSum_c + sum_i (c_i / c_c) wSum_i): what pairwise MIS caps sum_j w_j at
};

// Combines the canonical pixel's reservoir with its neighbours' as reuse.glsl spatialReuse does.
// weightsWithVisibility: the MIS weights use pHat V (the tracing variant; the canonical's
// streamed target stays unshadowed and a chosen neighbour sample occluded at the canonical pixel
// gets W = 0, keepOwnSupport); else the unshadowed pHat (the compute variant).
Combined combine(const ToyPixel& canonical, const std::vector<ToyPixel>& neighbors, Weights weights,
                 bool visibilityReuse, bool weightsWithVisibility, std::mt19937& gen) {
  const Reservoir cur = toyReservoir(canonical, visibilityReuse, gen);
  std::vector<Reservoir> rs;
  float cNeighbors = 0.0f;
  for (const ToyPixel& n : neighbors) {
    rs.push_back(toyReservoir(n, visibilityReuse, gen));
    cNeighbors += rs.back().M;
  }
  Combined out;
  out.r = reservoirEmpty();
  out.bound = cur.wSum;
  const float curHere = ownTarget(cur);
  bool neighborChosen = false;
  if (weights == Weights::Confidence) {
    const float invC = 1.0f / (cur.M + cNeighbors);
    for (const Reservoir& r : rs) {
      const float nHere = ownTarget(r) > 0.0f ? canonical.pHat(r.uv.x) : 0.0f;
      if (reservoirStreamInput(out.r, r, r.M * invC, nHere, uniform01(gen))) neighborChosen = true;
    }
    if (reservoirStreamInput(out.r, cur, cur.M * invC, curHere, uniform01(gen))) neighborChosen = false;
  } else {
    float mCanonical = pairwiseCanonicalStart(cNeighbors);
    for (size_t j = 0; j < rs.size(); ++j) {
      const Reservoir& r = rs[j];
      const float curThere = curHere > 0.0f ? neighbors[j].target(cur.uv.x, weightsWithVisibility) : 0.0f;
      mCanonical += pairwiseCanonicalTerm(r.M, cNeighbors, curThere, cur.M, curHere);
      const float nThere = ownTarget(r);
      const float nHere = nThere > 0.0f ? canonical.pHat(r.uv.x) : 0.0f;
      const float mi = pairwiseNeighborWeight(r.M, cNeighbors, nThere, cur.M, nHere);
      if (reservoirStreamInput(out.r, r, mi, nHere, uniform01(gen))) neighborChosen = true;
    }
    if (reservoirStreamInput(out.r, cur, mCanonical, curHere, uniform01(gen))) neighborChosen = false;
  }
  for (const Reservoir& r : rs) out.bound += double(r.M) / double(cur.M) * double(r.wSum);
  out.r.M = cur.M + cNeighbors;
  reservoirFinalize(out.r, 1.0f);
  if (neighborChosen && weightsWithVisibility && canonical.V(out.r.uv.x) == 0.0f) out.r.W = 0.0f;
  return out;
}

// Temporal reuse as reuse.glsl temporalReuse runs it: the balance heuristic of the current and
// the previous pixel (pairwise MIS with one neighbour), each target with visibility when
// weightsWithVisibility (then the history's sample is streamed with pHat V at this pixel).
Reservoir combineTemporal(const ToyPixel& current, const ToyPixel& previous, bool visibilityReuse,
                          bool weightsWithVisibility, std::mt19937& gen) {
  const Reservoir cur = toyReservoir(current, visibilityReuse, gen);
  const Reservoir prev = toyReservoir(previous, visibilityReuse, gen);
  const float cCur = cur.M, cPrev = prev.M;
  const float curHere = ownTarget(cur);
  const float curThere = curHere > 0.0f ? previous.target(cur.uv.x, weightsWithVisibility) : 0.0f;
  const float prevHere = prev.W > 0.0f ? current.target(prev.uv.x, weightsWithVisibility) : 0.0f;
  const float prevThere = ownTarget(prev);
  const float mCur = pairwiseCanonicalStart(cPrev) + pairwiseCanonicalTerm(cPrev, cPrev, curThere, cCur, curHere);
  const float mPrev = pairwiseNeighborWeight(cPrev, cPrev, prevThere, cCur, prevHere);
  Reservoir result = reservoirEmpty();
  reservoirStreamInput(result, cur, mCur, curHere, uniform01(gen));
  reservoirStreamInput(result, prev, mPrev, prevHere, uniform01(gen));
  result.M = cCur + cPrev;
  reservoirFinalize(result, 1.0f);
  return result;
}

// Integrand of the canonical pixel: its target times its visibility times g(x) = 1 + x (so f is
// not proportional to pHat; f / pHat <= 2).
double integrand(const ToyPixel& p, double x) { return double(p.pHat(float(x))) * p.V(float(x)) * (1.0 + x); }

double estimate(const ToyPixel& canonical, const Reservoir& r) {
  return reservoirValid(r) ? integrand(canonical, r.uv.x) * double(r.W) : 0.0;
}

// Composite Simpson over [0,1] on 2 x 100,000 intervals; every discontinuity of the toy's
// functions (multiples of 0.05) falls on an even node, so each Simpson panel is smooth.
double integrate(const std::function<double(double)>& h) {
  const int n = 200000;
  const double dx = 1.0 / n;
  double sum = h(0.0) + h(1.0);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4.0 : 2.0) * h(i * dx);
  return sum * dx / 3.0;
}

float bump(float x, float centre, float width) { return std::exp(-(x - centre) * (x - centre) / (width * width)); }

// Canonical pixel: a bump at 0.3 over a floor, occluded on [0.45, 0.55].
ToyPixel canonicalPixel() {
  ToyPixel p;
  p.pHat = [](float x) { return 0.05f + bump(x, 0.3f, 0.08f); };
  p.V = [](float x) { return x >= 0.45f && x < 0.55f ? 0.0f : 1.0f; };
  p.M = 8;
  return p;
}

// Neighbours: a similar one, a very different one (bump at 0.7), one whose target is 0 on half
// the domain, and one like the canonical with 3 x its confidence; different visibility each.
std::vector<ToyPixel> neighborPixels() {
  std::vector<ToyPixel> n(4);
  n[0].pHat = [](float x) { return 0.05f + bump(x, 0.35f, 0.1f); };
  n[0].V = [](float x) { return x >= 0.2f && x < 0.3f ? 0.0f : 1.0f; };
  n[0].M = 8;
  n[1].pHat = [](float x) { return 0.02f + bump(x, 0.7f, 0.05f); };
  n[1].M = 16;
  n[2].pHat = [](float x) { return x >= 0.5f ? x : 0.0f; };
  n[2].V = [](float x) { return x >= 0.8f ? 0.0f : 1.0f; };
  n[2].M = 4;
  n[3].pHat = [](float x) { return 0.05f + bump(x, 0.3f, 0.08f); };
  n[3].V = [](float x) { return x >= 0.5f ? 0.0f : 1.0f; };
  n[3].M = 24;
  return n;
}

// The GRIS prediction of E[f(Y) W] for deterministic weights m_j(y) (input 0 the canonical):
// the integral of f(y) sum_j m_j(y) [pHat_j V_j (y) > 0] (visibility in the support only when
// the reservoirs were zeroed by it).
double predictedMean(const ToyPixel& canonical, const std::vector<ToyPixel>& neighbors, bool visibilityReuse,
                     const std::function<double(size_t, float)>& m) {
  return integrate([&](double x) {
    const float xf = float(x);
    double weightSum = canonical.target(xf, visibilityReuse) > 0.0f ? m(0, xf) : 0.0;
    for (size_t j = 0; j < neighbors.size(); ++j) {
      if (neighbors[j].target(xf, visibilityReuse) > 0.0f) weightSum += m(j + 1, xf);
    }
    return integrand(canonical, x) * weightSum;
  });
}

// Pairwise weights as deterministic functions of y (for predictedMean), from the targets the
// shader uses: pHat_j or pHat_j V_j for the inputs, the unshadowed pHat_c in the canonical's place.
double pairwiseWeightAt(const ToyPixel& canonical, const std::vector<ToyPixel>& neighbors, bool withVisibility,
                        size_t input, float y) {
  float cN = 0.0f;
  for (const ToyPixel& n : neighbors) cN += float(n.M);
  const float cC = float(canonical.M);
  const float pC = canonical.pHat(y);
  if (input > 0) {
    const ToyPixel& n = neighbors[input - 1];
    return pairwiseNeighborWeight(float(n.M), cN, n.target(y, withVisibility), cC, pC);
  }
  float m = pairwiseCanonicalStart(cN);
  for (const ToyPixel& n : neighbors) m += pairwiseCanonicalTerm(float(n.M), cN, n.target(y, withVisibility), cC, pC);
  return m;
}

struct RunResult {
  MeanVar mv;
  double maxOverBound = 0.0;  // largest f(Y) W / (2 x bound) over the trials
};

RunResult run(const ToyPixel& canonical, const std::vector<ToyPixel>& neighbors, Weights weights, bool visibilityReuse,
              bool weightsWithVisibility, int trials, uint32_t seed) {
  std::mt19937 gen(seed);
  RunResult out;
  for (int t = 0; t < trials; ++t) {
    const Combined c = combine(canonical, neighbors, weights, visibilityReuse, weightsWithVisibility, gen);
    const double e = estimate(canonical, c.r);
    out.mv.add(e);
    if (c.bound > 0.0) out.maxOverBound = std::max(out.maxOverBound, e / (2.0 * c.bound));
  }
  return out;
}

// ---- The weights themselves ----------------------------------------------------------------------

TEST(SharedResampling, PairwiseWeightsSumToOneAndReduceToKnownHeuristics) {
  std::mt19937 gen(11);
  for (int trial = 0; trial < 20000; ++trial) {
    const uint k = 1u + gen() % 8u;
    const float cC = 1.0f + float(gen() % 700u);
    const float pC = gen() % 5u == 0u ? 0.0f : std::ldexp(uniform01(gen) + 0.01f, int(gen() % 20u) - 10);
    std::vector<float> c(k), p(k);
    float cN = 0.0f;
    bool anyPositive = pC > 0.0f;
    for (uint i = 0; i < k; ++i) {
      c[i] = 1.0f + float(gen() % 700u);
      p[i] = gen() % 4u == 0u ? 0.0f : std::ldexp(uniform01(gen) + 0.01f, int(gen() % 20u) - 10);
      cN += c[i];
      anyPositive = anyPositive || p[i] > 0.0f;
    }
    double sum = pairwiseCanonicalStart(cN);
    for (uint i = 0; i < k; ++i) {
      const float mi = pairwiseNeighborWeight(c[i], cN, p[i], cC, pC);
      const float mc = pairwiseCanonicalTerm(c[i], cN, p[i], cC, pC);
      ASSERT_GE(mi, 0.0f);
      ASSERT_GE(mc, 0.0f);
      if (p[i] == 0.0f) {
        ASSERT_EQ(mi, 0.0f) << "an input with pHat = 0 cannot produce y";
      }
      sum += double(mi) + double(mc);
    }
    // Where the canonical (destination) target is positive the weights sum to one; where it is
    // 0 the destination's integrand is 0 too, and pairs in which neither input can produce y
    // keep no weight.
    if (pC > 0.0f) {
      ASSERT_NEAR(sum, 1.0, 1e-5) << "k " << k;
    } else {
      ASSERT_LE(sum, 1.0 + 1e-5);
      if (!anyPositive) {
        ASSERT_EQ(sum, 0.0);
      }
    }
  }
  // Equal targets: the 1/M weights c_j / (c_c + N).
  const float c[3] = {2.0f, 5.0f, 13.0f};
  const float cN = c[0] + c[1] + c[2], cC = 7.0f;
  float mc = pairwiseCanonicalStart(cN);
  for (float ci : c) {
    EXPECT_NEAR(pairwiseNeighborWeight(ci, cN, 0.3f, cC, 0.3f), ci / (cC + cN), 1e-6f);
    mc += pairwiseCanonicalTerm(ci, cN, 0.3f, cC, 0.3f);
  }
  EXPECT_NEAR(mc, cC / (cC + cN), 1e-6f);
  // One neighbour: the two-input balance heuristic.
  EXPECT_FLOAT_EQ(pairwiseNeighborWeight(3.0f, 3.0f, 0.5f, 7.0f, 2.0f), 1.5f / (1.5f + 14.0f));
  EXPECT_FLOAT_EQ(pairwiseCanonicalTerm(3.0f, 3.0f, 0.5f, 7.0f, 2.0f), 14.0f / (1.5f + 14.0f));
  EXPECT_FLOAT_EQ(balanceHeuristic2(3.0f, 0.5f, 7.0f, 2.0f), 1.5f / (1.5f + 14.0f));
  // No neighbour: the canonical input alone, weight 1.
  EXPECT_EQ(pairwiseCanonicalStart(0.0f), 1.0f);
  EXPECT_EQ(pairwiseNeighborWeight(0.0f, 0.0f, 1.0f, 7.0f, 1.0f), 0.0f);
  // Nothing can produce y, or a term is not finite: 0, never NaN.
  EXPECT_EQ(balanceHeuristic2(1.0f, 0.0f, 1.0f, 0.0f), 0.0f);
  EXPECT_EQ(balanceHeuristic2(1.0f, std::numeric_limits<float>::infinity(), 1.0f, 1.0f), 0.0f);
  EXPECT_EQ(balanceHeuristic2(1.0f, std::numeric_limits<float>::quiet_NaN(), 1.0f, 1.0f), 0.0f);
}

// ---- Unbiasedness ---------------------------------------------------------------------------------

// Without visibility anywhere (every reservoir a sample of its unshadowed target, weights from
// the same targets): pairwise MIS is unbiased although the neighbours' targets differ and one
// is 0 on half the domain. 1/M is not: that neighbour keeps its c_j / C where it cannot produce
// y, and the mean is the one the theory predicts, below the integral.
TEST(SharedResampling, PairwiseCombinationIsUnbiasedWithDifferentTargets) {
  ToyPixel canonical = canonicalPixel();
  canonical.V = [](float) { return 1.0f; };
  std::vector<ToyPixel> neighbors = neighborPixels();
  for (ToyPixel& n : neighbors) n.V = [](float) { return 1.0f; };
  const double truth = integrate([&](double x) { return integrand(canonical, x); });
  const RunResult pairwise = run(canonical, neighbors, Weights::Pairwise, false, false, 400000, 1234u);
  EXPECT_NEAR(pairwise.mv.mean, truth, 5 * pairwise.mv.standardError()) << "truth " << truth;

  float cTotal = float(canonical.M);
  for (const ToyPixel& n : neighbors) cTotal += float(n.M);
  const RunResult confidence = run(canonical, neighbors, Weights::Confidence, false, false, 400000, 1235u);
  const double predicted = predictedMean(canonical, neighbors, false, [&](size_t j, float) {
    return (j == 0 ? canonical.M : neighbors[j - 1].M) / double(cTotal);
  });
  EXPECT_NEAR(confidence.mv.mean, predicted, 5 * confidence.mv.standardError());
  EXPECT_LT(predicted, truth);
}

// With visibility reuse (reservoirs zeroed where their pick is occluded from their own pixel)
// and the weights of the tracing variant (pHat V of every input, the canonical's streamed target
// unshadowed, a chosen neighbour sample occluded here zeroed): unbiased. The same reservoirs
// with the weights of the compute variant (unshadowed pHat: biased mode) lose exactly the energy
// the theory predicts: the weights of the inputs that cannot produce y for their occlusion no
// longer sum to one there. 1/M with visibility reuse (the weights before pairwise MIS) loses far
// more: every input that cannot produce y keeps its c_j / C.
TEST(SharedResampling, PairwiseWithVisibilityIsUnbiasedAndBiasedModeLosesThePredictedEnergy) {
  const ToyPixel canonical = canonicalPixel();
  const std::vector<ToyPixel> neighbors = neighborPixels();
  const double truth = integrate([&](double x) { return integrand(canonical, x); });

  const RunResult unbiased = run(canonical, neighbors, Weights::Pairwise, true, true, 400000, 77u);
  EXPECT_NEAR(unbiased.mv.mean, truth, 5 * unbiased.mv.standardError());
  const double predictedUnbiased = predictedMean(canonical, neighbors, true, [&](size_t j, float y) {
    return pairwiseWeightAt(canonical, neighbors, true, j, y);
  });
  EXPECT_NEAR(predictedUnbiased, truth, 1e-6 * truth) << "the weights sum to one on the integrand's support";

  const RunResult biased = run(canonical, neighbors, Weights::Pairwise, true, false, 400000, 78u);
  const double predictedBiased = predictedMean(canonical, neighbors, true, [&](size_t j, float y) {
    return pairwiseWeightAt(canonical, neighbors, false, j, y);
  });
  EXPECT_NEAR(biased.mv.mean, predictedBiased, 5 * biased.mv.standardError());
  EXPECT_LT(predictedBiased, truth);

  float cTotal = float(canonical.M);
  for (const ToyPixel& n : neighbors) cTotal += float(n.M);
  const RunResult confidence = run(canonical, neighbors, Weights::Confidence, true, false, 400000, 79u);
  const double predictedConfidence = predictedMean(canonical, neighbors, true, [&](size_t j, float) {
    return (j == 0 ? canonical.M : neighbors[j - 1].M) / double(cTotal);
  });
  EXPECT_NEAR(confidence.mv.mean, predictedConfidence, 5 * confidence.mv.standardError());
  EXPECT_LT(predictedConfidence, predictedBiased);
  RecordProperty("biased_pairwise_over_truth", std::to_string(predictedBiased / truth));
  RecordProperty("biased_confidence_over_truth", std::to_string(predictedConfidence / truth));
}

// Temporal reuse: the balance heuristic of the current pixel and the history, which has a
// different target and different occlusion. Unbiased with visibility in the weights (the tracing
// variant); without it (biased mode's balance heuristic) the mean is the predicted one, below.
TEST(SharedResampling, TemporalBalanceHeuristicIsUnbiased) {
  const ToyPixel current = canonicalPixel();
  ToyPixel previous = neighborPixels()[0];
  previous.M = 20 * current.M;  // the history's capped confidence
  const double truth = integrate([&](double x) { return integrand(current, x); });
  std::mt19937 gen(5150);
  MeanVar traced, untraced;
  for (int t = 0; t < 300000; ++t) {
    traced.add(estimate(current, combineTemporal(current, previous, true, true, gen)));
    untraced.add(estimate(current, combineTemporal(current, previous, true, false, gen)));
  }
  EXPECT_NEAR(traced.mean, truth, 5 * traced.standardError());
  // Untraced: the streamed target of the history's sample is the unshadowed pHat here, so a pick
  // occluded here is kept (f = 0 for it); the weights of both inputs from unshadowed targets.
  const std::vector<ToyPixel> history = {previous};
  const double predicted = predictedMean(current, history, true, [&](size_t j, float y) {
    const float pC = current.pHat(y), pP = previous.pHat(y);
    const float cC = float(current.M), cP = float(previous.M);
    return j == 0 ? balanceHeuristic2(cC, pC, cP, pP) : balanceHeuristic2(cP, pP, cC, pC);
  });
  EXPECT_NEAR(untraced.mean, predicted, 5 * untraced.standardError());
  EXPECT_LT(predicted, truth);
}

// ---- What pairwise MIS bounds --------------------------------------------------------------------

// The failure of 1/M spatial reuse: a neighbour whose target differs strongly (bump at 0.9 over
// a floor of 0.001) rarely draws near the canonical's bump at 0.1, but when it does its W is huge,
// and 1/M streams it with the canonical's large pHat: the receiver's estimate is amplified.
// Pairwise MIS caps every streamed weight: w_i <= (c_i / c_c) wSum_i, w_c <= wSum_c, so
// f(Y) W = (f / pHat_c)(Y) sum_j w_j <= 2 (wSum_c + sum_i (c_i / c_c) wSum_i) in every trial
// (f / pHat_c <= 2 here). 1/M exceeds that bound by more than 10 x (the floor ratio allows up
// to ~1000 x; measured 80 x), and its variance is over 10 x larger (measured 54 x), at the same
// (here unbiased: every input covers the domain) mean.
TEST(SharedResampling, PairwiseBoundsWhatConfidenceWeightsAmplify) {
  ToyPixel canonical;
  canonical.pHat = [](float x) { return 0.001f + bump(x, 0.1f, 0.03f); };
  canonical.M = 8;
  ToyPixel far;
  far.pHat = [](float x) { return 0.001f + bump(x, 0.9f, 0.03f); };
  far.M = 8;
  const std::vector<ToyPixel> neighbors = {far, far, far, far, far};
  const double truth = integrate([&](double x) { return integrand(canonical, x); });
  const int trials = 400000;
  const RunResult pairwise = run(canonical, neighbors, Weights::Pairwise, false, false, trials, 2718u);
  const RunResult confidence = run(canonical, neighbors, Weights::Confidence, false, false, trials, 2718u);
  std::printf("far neighbours: pairwise mean %.5f sd %.4g max/bound %.4f; 1/M mean %.5f sd %.4g max/bound %.1f; "
              "truth %.5f\n",
              pairwise.mv.mean, std::sqrt(pairwise.mv.variance()), pairwise.maxOverBound, confidence.mv.mean,
              std::sqrt(confidence.mv.variance()), confidence.maxOverBound, truth);
  RecordProperty("variance_ratio_confidence_over_pairwise",
                 std::to_string(confidence.mv.variance() / pairwise.mv.variance()));
  EXPECT_LE(pairwise.maxOverBound, 1.0 + 1e-4);
  EXPECT_GT(confidence.maxOverBound, 10.0);
  EXPECT_NEAR(pairwise.mv.mean, truth, 5 * pairwise.mv.standardError());
  EXPECT_LT(pairwise.mv.variance() * 10.0, confidence.mv.variance());
}

// ---- Neighbour pattern ----------------------------------------------------------------------------

// Neighbour i of k lies in its own equal-area ring; over random rotations and jitters the pattern
// is uniform over the disk (chi-squared over 8 rings x 8 sectors of equal area, with i drawn
// uniformly); and at a 32 px radius no two of the k neighbours fall on one pixel,
// which independent uniform offsets do often.
TEST(SharedResampling, SpiralNeighboursAreStratifiedUniformAndDistinct) {
  std::mt19937 gen(8);
  for (uint k = 1; k <= 16u; ++k) {  // kMaxSpatialNeighbors
    for (int t = 0; t < 2000; ++t) {
      const float rotation = uniform01(gen), jitter = uniform01(gen);
      for (uint i = 0; i < k; ++i) {
        const vec2 o = spiralDiskOffset(i, k, rotation, jitter);
        const float r2 = dot(o, o);
        ASSERT_GE(r2, float(i) / float(k) - 1e-6f) << i << " of " << k;
        ASSERT_LE(r2, float(i + 1) / float(k) + 1e-6f) << i << " of " << k;
      }
    }
  }
  const int rings = 8, sectors = 8, samples = 200000;
  std::vector<int> cells(size_t(rings) * sectors, 0);
  const uint k = 5;
  for (int s = 0; s < samples; ++s) {
    const vec2 o = spiralDiskOffset(gen() % k, k, uniform01(gen), uniform01(gen));
    const int ring = std::min(rings - 1, int(dot(o, o) * rings));
    const double turns = std::atan2(double(o.y), double(o.x)) / (2 * 3.14159265358979323846) + 0.5;
    const int sector = std::min(sectors - 1, int(turns * sectors));
    ++cells[size_t(ring) * sectors + size_t(sector)];
  }
  const double expected = double(samples) / cells.size();
  double chi2 = 0;
  for (int c : cells) chi2 += (c - expected) * (c - expected) / expected;
  EXPECT_LT(chi2, chiSquaredCritical1e4(int(cells.size()) - 1));

  const float radius = 32.0f;
  int randomPatternsWithRepeats = 0;
  const int patterns = 20000;
  for (int t = 0; t < patterns; ++t) {
    std::set<std::pair<int, int>> spiral, random;
    const float rotation = uniform01(gen), jitter = uniform01(gen);
    for (uint i = 0; i < k; ++i) {
      const vec2 o = spiralDiskOffset(i, k, rotation, jitter);
      spiral.insert({int(std::lround(radius * o.x)), int(std::lround(radius * o.y))});
      const float rr = std::sqrt(uniform01(gen)), a = 6.2831853f * uniform01(gen);
      random.insert({int(std::lround(radius * rr * std::cos(a))), int(std::lround(radius * rr * std::sin(a)))});
    }
    ASSERT_EQ(spiral.size(), k) << "two spiral neighbours on one pixel";
    if (random.size() < k) ++randomPatternsWithRepeats;
  }
  EXPECT_GT(randomPatternsWithRepeats, 0);
  RecordProperty("random_patterns_with_a_repeated_pixel", std::to_string(randomPatternsWithRepeats));
}

// ---- Reuse heuristics -----------------------------------------------------------------------------

TEST(SharedResampling, MaterialSimilarityComparesRoughnessMetalnessAndEachBaseColourChannel) {
  ShadingSurface a;
  a.normal = vec3(0.0f, 1.0f, 0.0f);
  a.baseColor = vec3(0.5f, 0.5f, 0.5f);
  a.roughness = 0.8f;
  a.metalness = 0.0f;
  ShadingSurface b = a;
  EXPECT_TRUE(similarMaterial(a, b, 0.0f));
  b.roughness = 0.5f;
  EXPECT_FALSE(similarMaterial(a, b, 0.25f));
  EXPECT_TRUE(similarMaterial(a, b, 0.31f));
  b = a;
  b.metalness = 1.0f;
  EXPECT_FALSE(similarMaterial(a, b, 0.99f));
  EXPECT_TRUE(similarMaterial(a, b, 1.0f));  // >= 1: off
  for (int c = 0; c < 3; ++c) {
    b = a;
    float* channel[] = {&b.baseColor.x, &b.baseColor.y, &b.baseColor.z};
    *channel[c] = 0.8f;
    EXPECT_FALSE(similarMaterial(a, b, 0.25f)) << "channel " << c;
    EXPECT_TRUE(similarMaterial(a, b, 0.35f)) << "channel " << c;
  }
}

TEST(SharedResampling, BoilingFilterMultiplierAndWeight) {
  EXPECT_FLOAT_EQ(boilingFilterMultiplier(1.0f), 1.0f);
  EXPECT_FLOAT_EQ(boilingFilterMultiplier(0.2f), 41.0f);
  EXPECT_FLOAT_EQ(boilingFilterMultiplier(0.5f), 11.0f);
  EXPECT_GT(boilingFilterMultiplier(0.0f), 1e37f);
  for (float s = 0.05f; s < 1.0f; s += 0.05f) EXPECT_GT(boilingFilterMultiplier(s), boilingFilterMultiplier(s + 0.05f));
  Reservoir r = reservoirEmpty();
  EXPECT_EQ(reservoirBoilingWeight(r), 0.0f);
  reservoirStream(r, 2u, vec2(0.5f), 4.0f, 6.0f, 0.0f);
  reservoirFinalize(r, 1.0f);
  EXPECT_FLOAT_EQ(reservoirBoilingWeight(r), 6.0f);  // pHat W = wSum for a finalised stream
  r.W = 0.0f;
  EXPECT_EQ(reservoirBoilingWeight(r), 0.0f);
}

}  // namespace
}  // namespace restir::shared
