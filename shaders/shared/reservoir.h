// Weighted reservoir sampling for ReSTIR (Bitterli et al. 2020; the estimator as implemented is
// described in docs/restir.md). A reservoir holds one light sample Y (light index + the two random
// numbers that place the point on it), the running resampling-weight sum wSum, the
// confidence M, and, after finalisation, the unbiased contribution weight W (an estimate of
// 1 / p(Y)). wSum and W are separate fields: one is never reused as the other.
#ifndef RESTIR_RESERVOIR_H
#define RESTIR_RESERVOIR_H
#include "lights.h"

RT_BEGIN_NAMESPACE

struct Reservoir {
  uint lightIndex;  // kInvalidLight when empty
  vec2 uv;          // random numbers that place the point on the light (lightPointFromRandom)
  float targetPdf;  // pHat of Y at the pixel that owns this reservoir (0 if empty)
  float wSum;       // sum of resampling weights streamed in
  float M;          // confidence: candidates seen (capped on temporal reuse)
  float W;          // unbiased contribution weight of Y (set by reservoirFinalize)
  uint visibility;  // what a shadow ray from this pixel towards Y found, and when (kVisibility*)
};

// Final-visibility reuse (RTXDI's "final visibility"): a reservoir may carry what a shadow ray
// from its pixel's surface towards its sample Y found, V(Y), and how many frames ago. Initial
// sampling's visibility reuse knows it for its pick (age 0), shade for the sample it shades;
// temporal reuse ages it by a frame when it takes last frame's sample; any other change of
// sample forgets it. Shade skips its shadow ray when V(Y) is known and young enough
// (DirectLightingSettings::finalVisibilityMaxAge): a biased approximation wherever the
// shadows moved in between.
// 4 bits: bit 0 known, bit 1 visible, bits 2-3 the age in frames (0..3).
RT_CONST uint kVisibilityUnknown = 0u;
RT_CONST uint kVisibilityMaxAge = 3u;
RT_FN uint visibilityKnown(bool visible, uint ageFrames) {
  return 1u | (visible ? 2u : 0u) | (min(ageFrames, kVisibilityMaxAge) << 2u);
}
RT_FN bool visibilityIsKnown(uint v) { return (v & 1u) != 0u; }
RT_FN bool visibilityIsVisible(uint v) { return (v & 2u) != 0u; }
RT_FN uint visibilityAge(uint v) { return (v >> 2u) & 3u; }
// One frame older; unknown past maxAge (at most kVisibilityMaxAge).
RT_FN uint visibilityAged(uint v, uint maxAge) {
  if (!visibilityIsKnown(v) || visibilityAge(v) + 1u > min(maxAge, kVisibilityMaxAge)) return kVisibilityUnknown;
  return visibilityKnown(visibilityIsVisible(v), visibilityAge(v) + 1u);
}

// Storage form, 16 bytes:
//   lightWord   light index (24 bits; kPackedNoLight when empty) | visibility (4 bits) << 24 |
//               targetPdf code bits 0-3 << 28
//   uv          unorm16 x 2 (the random numbers, quantised before they are evaluated)
//   targetWord  targetPdf code bits 4-19 | M (half) << 16
//   W           fp32
// targetPdf keeps fp32's range (a point light close by spans more than half floats do) with 12
// mantissa bits (reservoirTargetPdfCode): the ReSTIR DI target is rounded to that grid where it
// is evaluated (restir_common.glsl evaluateLight), so every weight and W use the value that is
// stored and the rounded pHat is simply the target (positive wherever the unrounded one is). M
// is a half: exact for integers up to 2048, 2^-11 relative above; every weight of one reuse pass
// reads the same stored M, so the pass's MIS weights still sum to one. wSum is not stored (it is
// needed only while candidates stream in: reuse reads M, targetPdf and W), so it unpacks as 0.
RT_CONST uint kReservoirLightBits = 24u;
RT_CONST uint kMaxReservoirLights = 0x00FFFFFFu;  // light indices 0 .. kMaxReservoirLights - 1
RT_CONST uint kPackedNoLight = 0x00FFFFFFu;       // lightWord's index field of an empty reservoir
struct PackedReservoir {
  uint lightWord;
  uint uv;          // unorm16x2
  uint targetWord;
  float W;
};

// targetPdf's 20-bit code: fp32 without its sign bit and its 11 lowest mantissa bits, rounded
// to nearest; never 0 for a positive value (the smallest code instead), so rounding keeps the
// target's support; non-finite or negative values get a NaN code, which unpacking rejects.
RT_CONST uint kTargetPdfDroppedBits = 11u;
RT_CONST uint kTargetPdfNaNCode = 0xFFFFFu;
RT_FN uint reservoirTargetPdfCode(float p) {
  if (!(p >= 0.0f) || !isFiniteFloat(p)) return kTargetPdfNaNCode;
  uint bits = floatBitsToUint(p);
  uint code = min(bits + (1u << (kTargetPdfDroppedBits - 1u)), 0x7F7FFFFFu) >> kTargetPdfDroppedBits;
  return p > 0.0f ? max(code, 1u) : 0u;
}
RT_FN float reservoirTargetPdfFromCode(uint code) { return uintBitsToFloat(code << kTargetPdfDroppedBits); }
// The value the storage form keeps of p (idempotent): what evaluateLight returns as pHat.
RT_FN float reservoirRoundTargetPdf(float p) { return reservoirTargetPdfFromCode(reservoirTargetPdfCode(p)); }

RT_FN Reservoir reservoirEmpty() {
  Reservoir r;
  r.lightIndex = kInvalidLight;
  r.uv = vec2(0.0f);
  r.targetPdf = 0.0f;
  r.wSum = 0.0f;
  r.M = 0.0f;
  r.W = 0.0f;
  r.visibility = kVisibilityUnknown;
  return r;
}

RT_FN bool reservoirValid(Reservoir r) { return r.lightIndex != kInvalidLight && r.W > 0.0f; }

// Streams one candidate (Bitterli 2020, Algorithm 2, "update"): with probability
// w / wSum the candidate replaces the held sample. `u` uniform in [0,1). M is the caller's to
// count (1 per initial candidate, M_i per merged reservoir). Returns true if selected.
// A weight that is not positive and finite (0, negative, NaN, Inf) is skipped before it reaches
// wSum: one bad candidate must not poison the sum (a NaN wSum selects nothing afterwards, an
// infinite one gives W = Inf).
RT_FN bool reservoirStream(RT_INOUT(Reservoir) r, uint lightIndex, vec2 uv, float targetPdf, float w, float u) {
  if (!(w > 0.0f) || !isFiniteFloat(w)) return false;
  r.wSum += w;
  if (u * r.wSum < w) {
    r.lightIndex = lightIndex;
    r.uv = uv;
    r.targetPdf = targetPdf;
    r.visibility = kVisibilityUnknown;  // a new sample: the caller says what it knows of V(Y)
    return true;
  }
  return false;
}

// One candidate of RIS from a single source (Talbot et al. 2005; Bitterli 2020, Algorithm 3):
// x with target pHat(x) = targetPdf and source density p(x) = sourcePdf, one of M candidates
// (invM = 1 / M), streamed with w = pHat(x) / (M p(x)). A candidate with p = 0 (the source
// cannot produce it), or whose weight is not positive and finite, is skipped. After the M
// candidates: r.M = M and reservoirFinalize(r, 1). Used by initial sampling
// (src/passes/restir/initial.rgen) and next-event estimation (shaders/glsl/path_tracing.glsl).
RT_FN bool risStreamCandidate(RT_INOUT(Reservoir) r, uint lightIndex, vec2 uv, float targetPdf, float sourcePdf,
                              float invM, float u) {
  float w = sourcePdf > 0.0f ? targetPdf * invM / sourcePdf : 0.0f;
  return reservoirStream(r, lightIndex, uv, targetPdf, w, u);
}

// W = wSum / (normalizer x pHat(Y)), 0 for an empty reservoir or pHat = 0.
// normalizer = 1 for RIS (the 1/M lives inside each w_i: w_i = pHat / (M p)) and for reuse with
// MIS weights that sum to one (resampling.h: w_i = m_i pHat_q(y_i) W_i); the sum of confidences
// for 1/M weights (merged reservoirs streamed with w_i = c_i pHat_q(y_i) W_i).
RT_FN void reservoirFinalize(RT_INOUT(Reservoir) r, float normalizer) {
  float denom = r.targetPdf * normalizer;
  r.W = (r.lightIndex != kInvalidLight && denom > 0.0f) ? r.wSum / denom : 0.0f;
}

RT_FN uint packUnorm16x2(vec2 v) {
  uint x = uint(clamp(v.x, 0.0f, 1.0f) * 65535.0f + 0.5f);
  uint y = uint(clamp(v.y, 0.0f, 1.0f) * 65535.0f + 0.5f);
  return x | (y << 16u);
}

RT_FN vec2 unpackUnorm16x2(uint p) {
  return vec2(float(p & 0xFFFFu) / 65535.0f, float(p >> 16u) / 65535.0f);
}

// Rounds random numbers to the 16-bit grid the storage form keeps, so the sample that is
// evaluated is exactly the one stored (draw, quantise, then place the point).
RT_FN vec2 quantizeUnorm16x2(vec2 v) { return unpackUnorm16x2(packUnorm16x2(v)); }

RT_FN PackedReservoir reservoirPack(Reservoir r) {
  PackedReservoir p;
  uint target = reservoirTargetPdfCode(r.targetPdf);
  uint light = r.lightIndex == kInvalidLight ? kPackedNoLight : (r.lightIndex & kMaxReservoirLights);
  uint visibility = r.lightIndex == kInvalidLight ? kVisibilityUnknown : (r.visibility & 15u);
  p.lightWord = light | (visibility << 24u) | ((target & 15u) << 28u);
  p.uv = packUnorm16x2(r.uv);
  // M: clamped to the largest finite half; negative (-1e-30 would round to -0), infinite or
  // NaN stores a half NaN, which unpacking rejects.
  bool mValid = r.M >= 0.0f && isFiniteFloat(r.M);
  uint mHalf = mValid ? (packHalf2x16(vec2(min(r.M, kHalfMax), 0.0f)) & 0xFFFFu) : 0x7E00u;
  p.targetWord = (target >> 4u) | (mHalf << 16u);
  p.W = r.W;
  return p;
}

// Unpacks; any NaN, Inf or negative weight empties the reservoir (RTXDI's rule: a bad value
// must not spread through reuse).
RT_FN Reservoir reservoirUnpack(PackedReservoir p) {
  Reservoir r;
  uint light = p.lightWord & kMaxReservoirLights;
  r.lightIndex = light == kPackedNoLight ? kInvalidLight : light;
  r.visibility = light == kPackedNoLight ? kVisibilityUnknown : ((p.lightWord >> 24u) & 15u);
  r.uv = unpackUnorm16x2(p.uv);
  r.targetPdf = reservoirTargetPdfFromCode((p.lightWord >> 28u) | ((p.targetWord & 0xFFFFu) << 4u));
  r.wSum = 0.0f;
  r.M = unpackHalf2x16(p.targetWord >> 16u).x;
  r.W = p.W;
  bool finite = isFiniteFloat(r.targetPdf) && isFiniteFloat(r.M) && isFiniteFloat(r.W);
  if (!finite || r.W < 0.0f || r.M < 0.0f || r.targetPdf < 0.0f) return reservoirEmpty();
  return r;
}

RT_END_NAMESPACE
#endif
