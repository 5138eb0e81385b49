// Temporal and spatial reservoir reuse (Bitterli et al. 2020, Algorithm 5) with the MIS weights
// of shared/resampling.h: the two-input balance heuristic in temporal reuse, pairwise MIS in
// spatial reuse (docs/restir.md, "Combination weights"). Compiled twice: as compute shaders (the
// weights use the unshadowed targets; nothing is traced: biased mode, or unbiased mode without
// visibility reuse, where the reservoirs' targets are unshadowed too) and as raygen shaders with
// RESTIR_TRACE_REUSE_VISIBILITY (unbiased mode with visibility reuse: the reservoirs' targets
// include visibility, so the weights trace shadow rays, Bitterli 2020 section 4.3).
#ifndef RESTIR_REUSE_GLSL
#define RESTIR_REUSE_GLSL

#include "passes/restir/restir_common.glsl"
#include "shared/resampling.h"

// pHat_q(y), times V_q(y) in the tracing variant: the target of the reservoirs of the pixel
// whose surface is q, as the MIS weights need it.
float misTarget(GSurface q, uint lightIndex, vec2 uv) {
  LightEval e = evaluateLight(q, lightIndex, uv);
  if (!(e.targetPdf > 0.0)) return 0.0;
#ifdef RESTIR_TRACE_REUSE_VISIBILITY
  if (!traceVisibility(q.position, q.geoNormal, e.wi, e.dist)) return 0.0;
#endif
  return e.targetPdf;
}

// pHat_q(y) without visibility.
float unshadowedTarget(GSurface q, uint lightIndex, vec2 uv) { return evaluateLight(q, lightIndex, uv).targetPdf; }

// A reservoir's own target at its own sample, pHat_j(y_j) (times V_j(y_j) where targets include
// visibility): its cached targetPdf while W > 0, since every reservoir with W > 0 is in its own
// support (an occluded initial pick has W = 0, and reuse outputs keep theirs, keepOwnSupport).
float ownTarget(Reservoir r) { return r.W > 0.0 ? r.targetPdf : 0.0; }

// With visibility-aware weights every reservoir must stay a sample of its own pixel's target
// pHat V: a pick that another input saw but that is occluded here would leave with W > 0 and
// enter later merges as if it were in this pixel's support. Such a pick contributes nothing here
// (f = 0), so zeroing W costs no energy: as initial sampling's visibility reuse does.
void keepOwnSupport(inout Reservoir r, GSurface s) {
#ifdef RESTIR_TRACE_REUSE_VISIBILITY
  if (r.W > 0.0) {
    LightEval e = evaluateLight(s, r.lightIndex, r.uv);
    if (!(e.targetPdf > 0.0) || !traceVisibility(s.position, s.geoNormal, e.wi, e.dist)) r.W = 0.0;
  }
#endif
}

// Whether the reuse heuristics let surface b's reservoir serve surface a: depth and normal
// (restir_common.glsl) and the material (shared/resampling.h).
bool reusable(GSurface a, float expectedDepth, GSurface b) {
  return similarSurface(a, expectedDepth, b) && similarMaterial(a.shading, b.shading, pc.materialThreshold);
}

// Temporal: this pixel's reservoir (canonical) + last frame's reservoir at the reprojected
// pixel (motion vectors), accepted when that surface is similar; its M is capped at
// temporalCap x M. Weights: the two-input balance heuristic (pairwise MIS with one neighbour),
//   m_cur(y) = c_cur pHat_q(y) / (c_cur pHat_q(y) + c_prev pHat_prev(y)),  m_prev = 1 - m_cur,
// each pHat on its own frame's surface, with visibility in the tracing variant (2 shadow rays);
// or, in biased mode with temporalMis = kTemporalMisConfidence, 1/M. Unlike 1/Z and 1/M, the
// balance heuristic keeps W bounded when the history's surface differs from this one (camera
// motion, jitter); with 1/Z such W fed back through the history and grew without bound.
void temporalReuse(ivec2 pixel) {
  GBufferSurface g = gbufferSurface(pixel);
  GSurface s = makeSurface(g, uFrame.camera.position);
  Reservoir cur = loadReservoir(pc.inputSlice, pixel);
  if (!surfaceValid(s)) {
    storeReservoir(pc.outputSlice, pixel, reservoirEmpty());
    return;
  }
  Rng rng = rngInit(uvec2(pixel), pc.frameIndex, pc.passSeed);

  bool havePrev = false;
  Reservoir prev = reservoirEmpty();
  GSurface ps;
  if (pc.historyValid != 0u) {
    // This frame's sample position plus its motion: where the surface point was last frame.
    vec2 prevPos = gbufferSamplePos(pixel) + gbufferMotionOf(pixel, g.depth, g.instance);
    ivec2 reprojected = ivec2(floor(prevPos));
    float expectedDepth = gbufferExpectedPrevDepth(g);
    // The reprojected pixel, then (temporalSearch > 0) other pixels within kTemporalSearchRadius
    // of it until one passes (RTXDI's temporal search: where the reprojected pixel shows another
    // surface, e.g. parallax through small occluders, a neighbour of it often shows this one).
    // Random numbers are drawn only after the first try fails, so without a failure the streams
    // are those of no search.
    for (uint attempt = 0u; attempt <= pc.temporalSearch && !havePrev && expectedDepth > 0.0; ++attempt) {
      ivec2 pp = reprojected;
      if (attempt > 0u) {
        vec2 u = vec2(rngNext(rng), rngNext(rng));
        pp += ivec2(round((2.0 * u - 1.0) * kTemporalSearchRadius));
        if (pp == reprojected) continue;
      }
      if (!inScreen(pp)) continue;
      ps = loadPrevSurface(pp);
      if (!reusable(s, expectedDepth, ps)) continue;
      prev = loadReservoir(pc.historySlice, pp);
      prev.M = min(prev.M, pc.temporalCap * max(cur.M, 1.0));
      havePrev = prev.M > 0.0;
    }
  }
  float cCur = cur.M, cPrev = havePrev ? prev.M : 0.0;

  Reservoir result = reservoirEmpty();
  int pick = 0;  // 1: this frame's sample, 2: last frame's
  if (pc.biasMode != kBiasUnbiased && pc.temporalMis == kTemporalMisConfidence) {
    // 1/M: w_i = (c_i / (c_cur + c_prev)) pHat_q(y_i) W_i.
    float invC = 1.0 / max(cCur + cPrev, 1e-30);
    if (reservoirStreamInput(result, cur, cCur * invC, ownTarget(cur), rngNext(rng))) pick = 1;
    if (havePrev && reservoirStreamInput(result, prev, cPrev * invC, unshadowedTarget(s, prev.lightIndex, prev.uv), rngNext(rng))) pick = 2;
  } else {
    // Each sample's target in each domain. The canonical sample's own value is its cached
    // pHat (visible where targets include visibility, since W > 0); the history's is its cached
    // pHat on last frame's surface.
    float curHere = ownTarget(cur);
    float curThere = havePrev && curHere > 0.0 ? misTarget(ps, cur.lightIndex, cur.uv) : 0.0;
    float prevHere = havePrev && prev.W > 0.0 ? misTarget(s, prev.lightIndex, prev.uv) : 0.0;
    float prevThere = havePrev ? ownTarget(prev) : 0.0;
    float mCur = pairwiseCanonicalStart(cPrev) + pairwiseCanonicalTerm(cPrev, cPrev, curThere, cCur, curHere);
    float mPrev = pairwiseNeighborWeight(cPrev, cPrev, prevThere, cCur, prevHere);
    if (reservoirStreamInput(result, cur, mCur, curHere, rngNext(rng))) pick = 1;
    if (havePrev && reservoirStreamInput(result, prev, mPrev, prevHere, rngNext(rng))) pick = 2;
  }
  // The pick's known visibility (final-visibility reuse, shared/reservoir.h): this frame's own
  // as it is, last frame's one frame older (seen from last frame's surface point).
  if (pick == 1) result.visibility = cur.visibility;
  if (pick == 2) result.visibility = visibilityAged(prev.visibility, pc.finalVisibilityAge);
  result.M = cCur + cPrev;
  reservoirFinalize(result, 1.0);
  storeReservoir(pc.outputSlice, pixel, result);
}

// Spatial: this pixel's reservoir (canonical) + up to k neighbours in a disk of spatialRadius
// pixels (a rotated golden-angle spiral, or independent uniform points), each kept when its
// surface and material are similar; k = disocclusionNeighbors where temporal reuse found no
// history for this pixel (its M is no more than this frame's candidates). Pairwise MIS weights
// (shared/resampling.h), the canonical streamed last with its weight summed over the pairs; each
// neighbour's confidence is its M x neighborConfidence where the canonical reservoir has
// temporal history (else its M), the canonical's its own M.
// Tracing variant: pHat_i V_i(y_c) per neighbour (k shadow rays) and, when a neighbour's sample
// is chosen, V_q(Y) (keepOwnSupport); the neighbours' samples are streamed with the unshadowed
// pHat_q, which equals pHat_q V_q wherever this pixel's integrand is non-zero, so the weights
// still sum to one there.
void spatialReuse(ivec2 pixel) {
  GSurface s = loadSurface(pixel);
  Reservoir cur = loadReservoir(pc.inputSlice, pixel);
  if (!surfaceValid(s)) {
    storeReservoir(pc.outputSlice, pixel, reservoirEmpty());
    return;
  }
  Rng rng = rngInit(uvec2(pixel), pc.frameIndex, pc.passSeed);

  uint k = pc.spatialNeighbors;
  if (pc.disocclusionNeighbors > 0u && cur.M <= float(pc.candidates)) k = pc.disocclusionNeighbors;
  k = min(k, kMaxSpatialNeighbors);

  // The accepted neighbours and their total confidence N, needed before any is streamed.
  ivec2 used[kMaxSpatialNeighbors];
  float usedM[kMaxSpatialNeighbors];
  uint count = 0u;
  float cNeighbors = 0.0;
  // Neighbour confidence factor: only for a canonical reservoir with temporal history (more
  // than this frame's candidates); one without (spatial-only reuse, disocclusion) is no better
  // than its neighbours' and weighs them in full.
  float neighborFactor = cur.M > float(pc.candidates) ? pc.neighborConfidence : 1.0;
  float rotation = rngNext(rng), jitter = rngNext(rng);
  for (uint i = 0u; i < k; ++i) {
    vec2 offset;
    if (pc.neighborPattern == kNeighborPatternSpiral) {
      offset = spiralDiskOffset(i, k, rotation, jitter);
    } else {
      float radius = sqrt(rngNext(rng));
      float angle = kTwoPi * rngNext(rng);
      offset = radius * vec2(cos(angle), sin(angle));
    }
    ivec2 q = pixel + ivec2(round(pc.spatialRadius * offset));
    if (q == pixel || !inScreen(q)) continue;
    if (!reusable(s, s.depth, loadSurface(q))) continue;
    float m = neighborFactor * loadReservoir(pc.inputSlice, q).M;
    if (!(m > 0.0)) continue;
    used[count] = q;
    usedM[count] = m;
    cNeighbors += m;
    ++count;
  }

  Reservoir result = reservoirEmpty();
  float curHere = ownTarget(cur);
  float mCanonical = pairwiseCanonicalStart(cNeighbors);
  bool neighborChosen = false;
  for (uint j = 0u; j < count; ++j) {
    GSurface ns = loadSurface(used[j]);
    Reservoir r = loadReservoir(pc.inputSlice, used[j]);
    // The canonical sample seen from the neighbour: pHat_i(y_c) (x V_i(y_c) when tracing).
    float curThere = curHere > 0.0 ? misTarget(ns, cur.lightIndex, cur.uv) : 0.0;
    mCanonical += pairwiseCanonicalTerm(usedM[j], cNeighbors, curThere, cur.M, curHere);
    // The neighbour's sample here (destination target) and at its own pixel.
    float nThere = ownTarget(r);
    float nHere = nThere > 0.0 ? unshadowedTarget(s, r.lightIndex, r.uv) : 0.0;
    float mi = pairwiseNeighborWeight(usedM[j], cNeighbors, nThere, cur.M, nHere);
    if (reservoirStreamInput(result, r, mi, nHere, rngNext(rng))) neighborChosen = true;
  }
  if (reservoirStreamInput(result, cur, mCanonical, curHere, rngNext(rng))) {
    neighborChosen = false;
    result.visibility = cur.visibility;  // a neighbour's pick leaves it unknown (reservoirStream)
  }
  result.M = cur.M + cNeighbors / neighborFactor;
  reservoirFinalize(result, 1.0);
  if (neighborChosen) keepOwnSupport(result, s);
  storeReservoir(pc.outputSlice, pixel, result);
}

#endif
