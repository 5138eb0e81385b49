// Weights and helpers of reservoir combination (temporal and spatial reuse in
// src/passes/restir/reuse.glsl; CPU tests in tests/unit/test_shared_resampling.cpp): the
// generalised balance heuristic of two inputs, pairwise MIS of a canonical input against k
// neighbours, the spatial neighbour pattern, the material similarity test and the boiling
// filter's threshold. Notation: input j holds sample y_j with unbiased contribution weight W_j
// and confidence c_j (its M); pHat_j is the target of input j's own pixel, pHat_q that of the
// destination pixel q.
#ifndef RESTIR_RESAMPLING_H
#define RESTIR_RESAMPLING_H
#include "brdf.h"
#include "reservoir.h"

RT_BEGIN_NAMESPACE

// ---- MIS weights ----------------------------------------------------------------------------

// Generalised balance heuristic of input a against input b at one sample y (Lin et al. 2022,
// "Generalized Resampled Importance Sampling", with confidence weights; "A Gentle Introduction
// to ReSTIR", Wyman et al. 2023, eq. 5.9):
//   m_a(y) = c_a pHat_a(y) / (c_a pHat_a(y) + c_b pHat_b(y)),
// each pHat in its own input's domain. 0 when both terms are 0 (no input can produce y) or a
// term is not finite.
RT_FN float balanceHeuristic2(float confidenceA, float targetA, float confidenceB, float targetB) {
  float a = confidenceA * targetA;
  float denom = a + confidenceB * targetB;
  if (!(denom > 0.0f) || !isFiniteFloat(denom)) return 0.0f;
  return clamp(a / denom, 0.0f, 1.0f);
}

// Pairwise MIS (Bitterli 2022, "Correlations and Reuse for Fast and Accurate Physically Based
// Light Transport", thesis ch. 9.1, eq. 9.10 and Algorithm 8; Wyman et al. 2023, the section on
// pairwise MIS; RTXDI's RTXDI_StreamNeighborWithPairwiseMIS) with confidence weights: the canonical input c (this pixel's own reservoir, confidence c_c) against neighbours
// i = 1..k (confidence c_i, N = sum_i c_i). Pair i is a two-input balance heuristic in which
// neighbour i stands for all N of the neighbours' confidence, and pair i carries the share
// c_i / N of the total:
//   m_i(y) = (c_i / N) N pHat_i(y) / (N pHat_i(y) + c_c pHat_c(y))             (neighbour i)
//   m_c(y) = sum_i (c_i / N) c_c pHat_c(y) / (N pHat_i(y) + c_c pHat_c(y))     (canonical)
// For every y the weights sum to sum_i c_i / N = 1, so the combination is unbiased when each
// pHat_j is the target input j's reservoir was resampled for (with visibility where that
// reservoir's support includes it). Equal targets give m_j = c_j / (c_c + N), the 1/M weights;
// one neighbour gives the two-input balance heuristic, which temporal reuse uses. O(k) target
// evaluations instead of the O(k^2) of the full balance heuristic.
//
// Why it cannot amplify a sample: neighbour i's streamed weight is
//   w_i = m_i(y_i) pHat_q(y_i) W_i = c_i pHat_i(y_i) W_i pHat_q(y_i) / (N pHat_i(y_i) + c_c pHat_q(y_i))
//       <= (c_i / c_c) pHat_i(y_i) W_i,
// a bound that does not depend on how much larger pHat_q(y_i) is than pHat_i(y_i); with 1/M
// weights w_i = (c_i / C) pHat_q(y_i) W_i grows with that ratio.

// m_i(y) of neighbour i for a sample y: neighborTarget = pHat_i(y), canonicalTarget = pHat_c(y).
RT_FN float pairwiseNeighborWeight(float neighborConfidence, float neighborsConfidence, float neighborTarget,
                                   float canonicalConfidence, float canonicalTarget) {
  if (!(neighborsConfidence > 0.0f)) return 0.0f;
  return (neighborConfidence / neighborsConfidence) *
         balanceHeuristic2(neighborsConfidence, neighborTarget, canonicalConfidence, canonicalTarget);
}

// Pair i's part of m_c(y) for a sample y: neighborTarget = pHat_i(y), canonicalTarget = pHat_c(y).
// m_c is the sum of these over the neighbours, or 1 when there is none (pairwiseCanonicalStart).
RT_FN float pairwiseCanonicalTerm(float neighborConfidence, float neighborsConfidence, float neighborTarget,
                                  float canonicalConfidence, float canonicalTarget) {
  if (!(neighborsConfidence > 0.0f)) return 0.0f;
  return (neighborConfidence / neighborsConfidence) *
         balanceHeuristic2(canonicalConfidence, canonicalTarget, neighborsConfidence, neighborTarget);
}

// The value m_c starts from before the pair terms are added: 1 without neighbours (the
// canonical input is then the only one), else 0.
RT_FN float pairwiseCanonicalStart(float neighborsConfidence) { return neighborsConfidence > 0.0f ? 0.0f : 1.0f; }

// Streams input reservoir `src` into `dst` at the destination pixel with MIS weight m for its
// sample: w = m pHat_q(y) W_src (the GRIS resampling weight of Lin et al. 2022), with
// targetHere = pHat_q(y). Finalise the result with reservoirFinalize(dst, 1): the MIS weights
// already sum to one, so no 1/M or 1/Z normaliser is left. Returns true when y was selected.
RT_FN bool reservoirStreamInput(RT_INOUT(Reservoir) dst, Reservoir src, float misWeight, float targetHere, float u) {
  return reservoirStream(dst, src.lightIndex, src.uv, targetHere, misWeight * targetHere * src.W, u);
}

// ---- Spatial neighbour pattern ----------------------------------------------------------------

// Offset of neighbour i of k in the unit disk: a golden-angle (Vogel) spiral, rotated by
// `rotation` turns and with the radius jittered inside its ring by `jitter` (both uniform in
// [0,1), per pixel and frame). Neighbour i lies in the ring of radii [sqrt(i / k),
// sqrt((i + 1) / k)], each ring of equal area, and consecutive neighbours are 137.5 degrees
// apart: the k offsets are stratified over the disk, never two in one ring, and over random
// rotations and jitters each is uniform over its ring (so the pattern as a whole is uniform
// over the disk). RTXDI uses a per-pixel rotation of a fixed low-discrepancy pattern
// (its neighbour offset buffer) for the same reason: independent random offsets clump and
// repeat neighbours.
RT_FN vec2 spiralDiskOffset(uint i, uint k, float rotation, float jitter) {
  // 1 - 1 / golden ratio: the golden angle in turns (0.381966 turns = 137.5 degrees).
  RT_CONST float kGoldenAngleTurns = 0.38196601125f;
  float radius = sqrt((float(i) + jitter) / float(max(k, 1u)));
  float turns = fract(float(i) * kGoldenAngleTurns + rotation);
  float angle = kTwoPi * turns;
  return vec2(radius * cos(angle), radius * sin(angle));
}

// ---- Reuse heuristics -------------------------------------------------------------------------

// Whether two surfaces' materials are alike enough to share light samples: their perceptual
// roughness, metalness and each linear base-colour channel differ by at most `threshold`
// (absolute, all in [0,1]); threshold >= 1 accepts every pair. Besides the depth and normal
// test: a sample that suits a rough surface does not suit a glossy one at the same depth.
RT_FN bool similarMaterial(ShadingSurface a, ShadingSurface b, float threshold) {
  if (threshold >= 1.0f) return true;
  if (abs(a.roughness - b.roughness) > threshold) return false;
  if (abs(a.metalness - b.metalness) > threshold) return false;
  if (abs(a.baseColor.x - b.baseColor.x) > threshold) return false;
  if (abs(a.baseColor.y - b.baseColor.y) > threshold) return false;
  return abs(a.baseColor.z - b.baseColor.z) <= threshold;
}

// Boiling filter (RTXDI's RTXDI_BoilingFilter): a reservoir whose weight exceeds
// boilingFilterMultiplier(strength) x the mean non-zero weight of its 16 x 16 pixel group is
// dropped, so a rare high-weight sample cannot spread through reuse (direct lighting puts the
// pixel's initial reservoir of this frame in its place, ReSTIR GI empties it; the group test
// is glsl/boiling_filter.glsl). The multiplier is
// 10 / strength - 9 for strength in (0, 1]: 1 at strength 1 (the strictest: anything above the
// mean goes), 41 at 0.2 (RTXDI's default), growing without bound as strength falls to 0, and
// strength 0 turns the filter off. The weight is reservoirBoilingWeight.
RT_CONST uint kBoilingFilterGroupSize = 16u;  // 16 x 16 pixels share one mean weight

RT_FN float boilingFilterMultiplier(float strength) {
  if (!(strength > 0.0f)) return 3.0e38f;
  return 10.0f / min(strength, 1.0f) - 9.0f;
}

// pHat(Y) W: what the reservoir estimates of its own pixel's target integral (0 when empty).
RT_FN float reservoirBoilingWeight(Reservoir r) {
  return reservoirValid(r) ? r.targetPdf * r.W : 0.0f;
}

RT_END_NAMESPACE
#endif
