// ReSTIR GI (Ouyang, Liu, Kettunen, Pharr, Pantaleoni 2021, "ReSTIR GI: Path Resampling for
// Real-Time Path Tracing"): the GI reservoir, the reconnection shift between receivers and its
// Jacobian, the rules that reject a shift, and the target function. Used by the stages of
// src/passes/restir_gi/ and by tests/unit/test_shared_gi.cpp; the MIS weights of reuse are
// resampling.h's.
//
// A GI sample is the first bounce of a path traced from a receiver x_r (a pixel's visible
// point): the hit point x_s with its geometric normal n_s, and the radiance L_o(x_s) the rest of
// the path brings back from x_s (paths of 1+ reflections at x_s, so 2+ at the receiver). Reusing
// it at another receiver x_q reconnects x_q to the same x_s (the reconnection shift) and keeps
// L_o, which is exact where x_s is Lambertian. The integrand at a receiver, in solid angle, is
// f(w) |n.w| L_o(x_s(w)); the target pHat is its luminance.
#ifndef RESTIR_RESTIR_GI_H
#define RESTIR_RESTIR_GI_H
#include "brdf.h"
#include "gbuffer_pack.h"

RT_BEGIN_NAMESPACE

struct GiReservoir {
  vec3 position;    // x_s, world (scene units)
  vec3 normal;      // n_s: unit geometric normal at x_s, on the side the path arrived from
  vec3 radiance;    // L_o(x_s) towards the receiver that traced it (rgb radiance)
  float targetPdf;  // pHat of the sample at the owner pixel's receiver (solid angle; 0 = no sample)
  float wSum;       // sum of resampling weights streamed in (not stored)
  float M;          // confidence: candidates behind the sample (capped by temporal reuse)
  float W;          // unbiased contribution weight: an estimate of 1 / p(w), solid angle at the owner's receiver
};

// Storage form, 32 bytes (wSum is only needed while streaming): the position, targetPdf and W in
// fp32 (reconnection needs the exact point; W and pHat enter every later weight), the normal
// octahedral in snorm16 x 2 (shared/gbuffer_pack.h), the radiance in half floats (clamped to
// 65504) and M as a half (exact for integers up to 2048). gi-initial's sample is weighed from its
// storage form (giFinalizeRaw), so what is stored is exactly the sample that was weighed.
struct PackedGiReservoir {
  vec3 position;
  float targetPdf;
  uint normal;         // octahedral, snorm16 x 2
  uint radianceRG;     // half x 2
  uint radianceBM;     // half radiance.b | half M << 16
  float W;
};

RT_FN GiReservoir giReservoirEmpty() {
  GiReservoir r;
  r.position = vec3(0.0f);
  r.normal = vec3(0.0f, 0.0f, 1.0f);
  r.radiance = vec3(0.0f);
  r.targetPdf = 0.0f;
  r.wSum = 0.0f;
  r.M = 0.0f;
  r.W = 0.0f;
  return r;
}

RT_FN bool giReservoirHasSample(GiReservoir r) { return r.targetPdf > 0.0f; }
RT_FN bool giReservoirValid(GiReservoir r) { return r.targetPdf > 0.0f && r.W > 0.0f; }

// pHat(Y) W: the reservoir's estimate of its own receiver's target integral, the weight the
// boiling filter compares (resampling.h boilingFilterMultiplier; 0 when empty).
RT_FN float giReservoirBoilingWeight(GiReservoir r) { return giReservoirValid(r) ? r.targetPdf * r.W : 0.0f; }

// Streams the sample of `src` into `dst` with resampling weight w (Bitterli 2020, Algorithm 2,
// "update"); targetHere is the sample's pHat at dst's receiver. With probability w / wSum the
// sample replaces dst's. M is the caller's to count. Returns true when selected.
RT_FN bool giReservoirStream(RT_INOUT(GiReservoir) dst, GiReservoir src, float targetHere, float w, float u) {
  if (!(w > 0.0f) || !isFiniteFloat(w)) return false;
  dst.wSum += w;
  if (u * dst.wSum < w) {
    dst.position = src.position;
    dst.normal = src.normal;
    dst.radiance = src.radiance;
    dst.targetPdf = targetHere;
    return true;
  }
  return false;
}

// W = wSum / (normalizer pHat(Y)); 0 without a sample. normalizer 1 when the streamed weights
// carry MIS weights that sum to one (initial RIS with 1/M inside w, the balance heuristic and
// pairwise MIS of reuse), the sum of confidences for biased 1/M combination.
RT_FN void giReservoirFinalize(RT_INOUT(GiReservoir) r, float normalizer) {
  float denom = r.targetPdf * normalizer;
  r.W = denom > 0.0f ? r.wSum / denom : 0.0f;
  if (!isFiniteFloat(r.W)) r.W = 0.0f;
}

// The radiance and M fields of the storage form (radianceRG, radianceBM). Non-finite values
// are stored as negative halves, so unpacking still rejects them.
RT_FN uvec2 giPackRadianceM(vec3 radiance, float M) {
  vec3 l = min(radiance, vec3(kGBufferHalfMax));
  if (!(isFiniteFloat(radiance.x) && isFiniteFloat(radiance.y) && isFiniteFloat(radiance.z))) l = vec3(-1.0f);
  float m = isFiniteFloat(M) ? min(M, kGBufferHalfMax) : -1.0f;
  return uvec2(packHalf2x16(vec2(l.x, l.y)),
               (packHalf2x16(vec2(l.z, 0.0f)) & 0xFFFFu) | (packHalf2x16(vec2(m, 0.0f)) << 16u));
}

RT_FN PackedGiReservoir giReservoirPack(GiReservoir r) {
  PackedGiReservoir p;
  p.position = r.position;
  p.targetPdf = r.targetPdf;
  p.normal = gbufferPackUnitVector(r.normal);
  uvec2 l = giPackRadianceM(r.radiance, r.M);
  p.radianceRG = l.x;
  p.radianceBM = l.y;
  p.W = r.W;
  return p;
}

RT_FN bool giFinite3(vec3 v) { return isFiniteFloat(v.x) && isFiniteFloat(v.y) && isFiniteFloat(v.z); }

// Unpacks; a NaN, Inf or negative weight or radiance empties the reservoir (keeping no M), so a
// bad value cannot spread through reuse.
RT_FN GiReservoir giReservoirUnpack(PackedGiReservoir p) {
  GiReservoir r;
  r.position = p.position;
  r.normal = gbufferUnpackUnitVector(p.normal);
  vec2 rg = unpackHalf2x16(p.radianceRG);
  vec2 bm = vec2(unpackHalf2x16(p.radianceBM & 0xFFFFu).x, unpackHalf2x16(p.radianceBM >> 16u).x);
  r.radiance = vec3(rg.x, rg.y, bm.x);
  r.targetPdf = p.targetPdf;
  r.wSum = 0.0f;
  r.M = bm.y;
  r.W = p.W;
  bool finite = giFinite3(r.position) && giFinite3(r.normal) && giFinite3(r.radiance) && isFiniteFloat(r.targetPdf) &&
                isFiniteFloat(r.M) && isFiniteFloat(r.W);
  bool negative = r.targetPdf < 0.0f || r.M < 0.0f || r.W < 0.0f || r.radiance.x < 0.0f || r.radiance.y < 0.0f ||
                  r.radiance.z < 0.0f;
  if (!finite || negative) return giReservoirEmpty();
  return r;
}

// The initial reservoir of one candidate: the sample drawn from a source density sourcePdf
// (solid angle at the receiver) with target pHat = targetPdf: M = 1, w = pHat / p, W = 1 / p
// (RIS with one candidate; empty but M = 1 when pHat or p is 0).
RT_FN GiReservoir giInitialReservoir(vec3 position, vec3 normal, vec3 radiance, float targetPdf, float sourcePdf) {
  GiReservoir r = giReservoirEmpty();
  r.M = 1.0f;
  if (targetPdf > 0.0f && sourcePdf > 0.0f && isFiniteFloat(targetPdf) && isFiniteFloat(sourcePdf)) {
    r.position = position;
    r.normal = normal;
    r.radiance = radiance;
    r.targetPdf = targetPdf;
    r.wSum = targetPdf / sourcePdf;
    r.W = 1.0f / sourcePdf;
  }
  return r;
}

// ---- The reconnection shift ---------------------------------------------------------------------

// |cos phi| / |x_r - x_s|^2: the solid angle at the receiver x_r per unit area at the sample
// point x_s (phi between n_s and the direction to x_r). 0 for coincident points.
RT_FN float giGeometryTerm(vec3 receiver, vec3 samplePosition, vec3 sampleNormal) {
  vec3 d = receiver - samplePosition;
  float dist2 = dot(d, d);
  if (!(dist2 > 0.0f)) return 0.0f;
  return abs(dot(sampleNormal, d)) * inversesqrt(dist2) / dist2;
}

// The Jacobian determinant of the reconnection shift from receiver x_q (where the sample was
// drawn) to receiver x_r (Ouyang 2021, eq. 11):
//   |J_{q->r}| = |cos phi_r| / |cos phi_q| x |x_q - x_s|^2 / |x_r - x_s|^2 = d w_r / d w_q,
// the solid angle the same patch at x_s subtends from x_r per solid angle from x_q. The shifted
// sample's density is p_q / |J|, so its contribution weight is W_q |J|. 0 when the shift is
// undefined (x_q on x_s's plane or at x_s).
RT_FN float giJacobian(vec3 from, vec3 to, vec3 samplePosition, vec3 sampleNormal) {
  float gFrom = giGeometryTerm(from, samplePosition, sampleNormal);
  if (!(gFrom > 0.0f)) return 0.0f;
  return giGeometryTerm(to, samplePosition, sampleNormal) / gFrom;
}

// Whether a receiver may reconnect to x_s: on the side of x_s's surface the path arrived from,
// at least minDistance away (world units) and not grazing (cos phi >= minCosine). Short
// reconnections (corners) and grazing ones give Jacobians near 0 or infinity.
RT_FN bool giReconnectionValid(vec3 receiver, vec3 samplePosition, vec3 sampleNormal, float minDistance,
                               float minCosine) {
  vec3 d = receiver - samplePosition;
  float dist = length(d);
  if (!(dist >= minDistance) || !(dist > 0.0f)) return false;
  return dot(sampleNormal, d) >= minCosine * dist;
}

// Whether the shift between receivers a and b is defined, for a sample at x_s. Symmetric in a and
// b, so the shift and its inverse have the same domain, as pairwise MIS and the balance heuristic
// need for unbiased weights: both reconnections valid and |J| within [1 / maxJacobian, maxJacobian].
RT_FN bool giShiftValid(vec3 a, vec3 b, vec3 samplePosition, vec3 sampleNormal, float minDistance, float minCosine,
                        float maxJacobian) {
  if (!giReconnectionValid(a, samplePosition, sampleNormal, minDistance, minCosine)) return false;
  if (!giReconnectionValid(b, samplePosition, sampleNormal, minDistance, minCosine)) return false;
  float j = giJacobian(a, b, samplePosition, sampleNormal);
  return j <= maxJacobian && j * maxJacobian >= 1.0f;
}

// ---- Target ---------------------------------------------------------------------------------------

// A receiver: the visible point of a pixel.
struct GiReceiver {
  vec3 position;   // world
  vec3 geoNormal;  // unit, on the camera's side
  vec3 viewDir;    // unit, towards the camera
  ShadingSurface shading;
};

// f(w) |n.w| L_o: the sample's contribution at receiver q, per unit W (rgb). 0 when x_s lies
// below q's geometric surface or q lies behind x_s's surface (the reused radiance leaves only the
// side the path arrived from).
RT_FN vec3 giContribution(GiReceiver q, vec3 samplePosition, vec3 sampleNormal, vec3 radiance, uint lobes) {
  vec3 d = samplePosition - q.position;
  float dist = length(d);
  if (!(dist > 0.0f)) return vec3(0.0f);
  vec3 wi = d / dist;
  if (dot(q.geoNormal, wi) <= 0.0f || dot(sampleNormal, wi) >= 0.0f) return vec3(0.0f);
  float cosine = max(dot(q.shading.normal, wi), 0.0f);
  return evalBrdf(q.shading, q.viewDir, wi, lobes) * (cosine * radiance);
}

// pHat_q(y): the luminance of the contribution (solid angle at q).
RT_FN float giTarget(GiReceiver q, GiReservoir r, uint lobes) {
  return max(luminance(giContribution(q, r.position, r.normal, r.radiance, lobes)), 0.0f);
}

// pHat_q(y) in area measure at x_s (pHat x |cos phi_q| / d_q^2): the common measure in which the
// inputs' targets are compared by the MIS weights (the reconnection shift is the identity there).
RT_FN float giTargetArea(GiReceiver q, GiReservoir r, uint lobes) {
  return giTarget(q, r, lobes) * giGeometryTerm(q.position, r.position, r.normal);
}

// gi-initial's raw sample (gi_initial.rgen), before gi-finalize (gi_finalize.comp) weighs it at
// its receiver: the storage form with M = 1 and targetPdf = kGiRawSample, W = the source pdf
// (x_s found), or targetPdf = kGiRawNone (the first ray found nothing). Two stages, so that the
// shader tracing the path carries none of the target's evaluation: in the raygen shader that
// evaluation and the packing made the whole pass 45 % slower on the H100 (docs/performance.md).
RT_CONST float kGiRawSample = -1.0f;
RT_CONST float kGiRawNone = -2.0f;

// The initial reservoir of raw sample `raw` at its receiver q: one candidate from the source
// density stored in W (solid angle at q), target pHat_q of the stored (rounded) sample; empty
// with M = 1 without a sample or with zero or non-finite radiance (giInitialReservoir).
RT_FN GiReservoir giFinalizeRaw(PackedGiReservoir raw, GiReceiver q, uint lobes) {
  GiReservoir none = giReservoirEmpty();
  none.M = 1.0f;
  if (raw.targetPdf != kGiRawSample) return none;
  const float sourcePdf = raw.W;
  raw.targetPdf = 0.0f;  // unpacking checks the rest: position, normal, radiance
  raw.W = 0.0f;
  GiReservoir s = giReservoirUnpack(raw);
  if (!(max(s.radiance.x, max(s.radiance.y, s.radiance.z)) > 0.0f)) return none;
  const float target = max(luminance(giContribution(q, s.position, s.normal, s.radiance, lobes)), 0.0f);
  return giInitialReservoir(s.position, s.normal, s.radiance, target, sourcePdf);
}

// Streams input reservoir `src`, drawn at receiver `from`, into dst at receiver `to` with MIS
// weight m: w = m pHat_to(y) W_src |J_{from->to}| (the GRIS resampling weight of Lin et al. 2022
// with the reconnection shift), targetHere = pHat_to(y). Returns true when selected.
RT_FN bool giStreamShifted(RT_INOUT(GiReservoir) dst, GiReservoir src, float misWeight, float targetHere,
                           float jacobian, float u) {
  return giReservoirStream(dst, src, targetHere, misWeight * targetHere * src.W * jacobian, u);
}

RT_END_NAMESPACE
#endif
