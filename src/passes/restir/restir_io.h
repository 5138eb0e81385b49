// Direct-lighting (ReSTIR DI) interface shared by direct_lighting_pass.cpp and its shaders:
// its bindings, the reservoir slices, and the push constants every stage reads.
#ifndef RESTIR_DIRECT_LIGHTING_IO_H
#define RESTIR_DIRECT_LIGHTING_IO_H
#include "shared/bindings.h"
#include "shared/light_packing.h"

RT_BEGIN_NAMESPACE

// Set kSetPass (the scene, G-buffer and lights are in the shared sets, shared/bindings.h).
RT_CONST uint kLightBindingReservoirs = 0u;  // PackedReservoir[slices * pixelCount] (DirectLightingPass plans the slices)
RT_CONST uint kLightBindingLighting = 1u;    // rgba16f image: the frame's reflected radiance (render::FrameImages); shade writes the direct part
RT_CONST uint kLightBindingDebug = 2u;       // rgba32f image: x 1 if the chosen light is shadowed, y reservoir M, z reservoir W, w 1 if the reservoir is valid
                                             // (1 x 1 unless its AOVs were asked for: render::AovImages)
RT_CONST uint kLightBindingDirect = 3u;      // rgba16f image: rgb direct lighting of this frame (no emission, not accumulated; 1 x 1 unless asked for)
RT_CONST uint kLightBindingTiles = 4u;       // PresampledLight[lightTileCount * lightTileSize]
RT_CONST uint kLightBindingCompactLights = 5u;  // CompactLight[lightCount] (render::GpuLights::compactRecords): what pHat reads

// Light presampling (Wyman and Panteleev 2021, "Rearchitecting Spatiotemporal Resampling for
// Production", sec. 4.1; RTXDI's light tiles): each frame a compute pass draws
// lightTileCount x lightTileSize lights from the source distribution into small tiles with a
// compact copy of each record (shared/light_packing.h); initial sampling then draws its
// candidates uniformly from one tile per 8x8 pixel block, so the light reads are coherent
// instead of random across a buffer of millions. Every tile entry is an independent draw from
// the source pdf, so a uniformly chosen entry has that pdf as its marginal and RIS stays
// unbiased. 64 bytes: two aligned 32-byte sectors per candidate.
struct PresampledLight {
  CompactLight light;  // the compact record of lightIndex, as in kLightBindingCompactLights
  uint lightIndex;     // index in the light buffer (what reservoirs store)
  float sourcePdf;     // probability of this light under the source distribution (the alias table's float)
  uint pad0;
  uint pad1;
};
RT_CONST uint kPresampleGroupSize = 256u;
RT_CONST uint kLightTileBlock = 8u;  // pixels x pixels sharing one tile in a frame


// Candidate source distribution.
RT_CONST uint kSourceUniform = 0u;
RT_CONST uint kSourcePower = 1u;

// Bias mode of reservoir combination (docs/restir.md, "Combination weights"): the MIS weights
// of shared/resampling.h (pairwise MIS in spatial reuse, the two-input balance heuristic in
// temporal reuse) from the inputs' targets
RT_CONST uint kBiasBiased = 0u;    // without visibility (nothing traced in the reuse stages)
RT_CONST uint kBiasUnbiased = 1u;  // with visibility when visibility reuse is on (shadow rays per input)

// Temporal reuse weights in biased mode (temporalMis).
RT_CONST uint kTemporalMisConfidence = 0u;  // m_i = c_i / (c_cur + c_prev): 1/M (Bitterli 2020, Algorithm 4)
RT_CONST uint kTemporalMisBalance = 1u;     // two-input balance heuristic of the unshadowed targets

// Spatial neighbour pattern (neighborPattern).
RT_CONST uint kNeighborPatternRandom = 0u;  // k independent uniform points in the disk
RT_CONST uint kNeighborPatternSpiral = 1u;  // golden-angle spiral, rotated per pixel and frame (resampling.h)

RT_CONST uint kFinalVisibilityOff = 0xFFFFFFFFu;
RT_CONST uint kNoReservoirSlice = 0xFFFFFFFFu;  // a slice index that names none (ReservoirSlicePlan::kNone)
RT_CONST uint kComputeGroupSize = 8u;  // 8x8 threads per group in the compute stages
RT_CONST uint kMaxSpatialNeighbors = 16u;  // upper bound of spatialNeighbors and disocclusionNeighbors
RT_CONST uint kMaxTemporalSearch = 8u;      // upper bound of temporalSearch
RT_CONST float kTemporalSearchRadius = 2.0f;  // pixels: the square around the reprojected pixel that search tries

// Push constants of every stage (<= 128 bytes).
struct DirectLightingConstants {
  uint lightCount;          // records in kSceneBindingLights
  uint source;              // kSourceUniform / kSourcePower
  uint candidates;          // M of initial RIS (1 = a single light sample, no resampling)
  uint visibilityReuse;     // 1: initial sampling traces a shadow ray; an occluded pick gets W = 0
  uint biasMode;            // kBias*
  float temporalCap;        // previous M is clamped to temporalCap x current M (20 in the paper)
  float depthThreshold;     // reject a reuse candidate when |d - d'| > depthThreshold x d (0.1 = 10 %)
  float normalThresholdCos; // ... or when dot(n, n') < this (cos 25 degrees)
  uint spatialNeighbors;    // k
  float spatialRadius;      // pixels
  uint inputSlice;          // reservoir slice read by this stage
  uint outputSlice;         // reservoir slice written by this stage
  uint historySlice;        // temporal: last frame's reservoirs
  uint historyValid;        // temporal: 0 on the first frame / after a reset
  uint lobes;               // kLobe* of brdf.h in target and shading
  uint frameIndex;          // seeds the random streams
  uint passSeed;            // distinguishes stages and spatial iterations
  uint lightTileCount;      // 0 = no presampling: candidates come straight from the source
  uint lightTileSize;       // entries per tile
  uint bsdfMis;             // shade: 1 = the indirect pass adds the BRDF-sampled 1-reflection paths, so the
                            // light sample is weighted by the power heuristic against them
  float misLightBoost;      // shade: the light density in that heuristic is the source pdf x this (the
                            // candidates a sample stands for; DirectLightingPass::misLightBoost)
  float materialThreshold;  // reuse: reject when roughness, metalness or a base-colour channel differs by more (>= 1: off)
  float boilingFilterStrength;  // boiling filter: (0, 1], multiplier 10 / strength - 9 of the group mean (resampling.h)
  uint neighborPattern;     // spatial: kNeighborPattern*
  uint disocclusionNeighbors;  // spatial: k where the canonical reservoir found no temporal history (M <= candidates);
                               // 0 = spatialNeighbors everywhere
  uint temporalMis;         // temporal, biased mode: kTemporalMis*
  float neighborConfidence; // spatial: factor (0, 1] on each neighbour's confidence c_i in the MIS weights
                            // where the canonical reservoir has temporal history (M > candidates)
  uint initialSlice;        // the slice initial sampling wrote this frame (boiling filter, shade's debug AOV)
  uint finalVisibilityAge;  // temporal, shade: final-visibility reuse of visibility up to this many frames old
                            // (shared/reservoir.h); kFinalVisibilityOff: shade always traces. Shade writes what
                            // it learns into historySlice (next frame's history, or kNoReservoirSlice) when
                            // that holds its sample.
  uint temporalSearch;      // temporal: other previous-frame pixels tried (within kTemporalSearchRadius) when the
                            // reprojected one fails the similarity tests (RTXDI's search); 0 = none
};

RT_END_NAMESPACE
#endif
