// ReSTIR GI interface shared by restir_gi_pass.cpp and its shaders: the pass's bindings, the GI
// reservoir slices, the random-stream names and the push constants of the reuse and shading
// stages (initial sampling reads the path tracer's PathTracingConstants, indirect_io.h).
#ifndef RESTIR_RESTIR_GI_IO_H
#define RESTIR_RESTIR_GI_IO_H
#include "shared/bindings.h"
#include "shared/restir_gi.h"

RT_BEGIN_NAMESPACE

// Set kSetPass.
RT_CONST uint kGiBindingReservoirs = 0u;  // PackedGiReservoir[kGiReservoirSlices * pixelCount]
RT_CONST uint kGiBindingLighting = 1u;    // rgba16f: the frame's lighting image (+= the 1-reflection MIS half, += indirect)
RT_CONST uint kGiBindingIndirect = 2u;    // rgba16f: AOV "indirect" (paths of 2+ reflections of this frame)
RT_CONST uint kGiBindingDirect = 3u;      // rgba16f: AOV "direct" (+= the BRDF-sampled 1-reflection paths)
RT_CONST uint kGiBindingDebug = 4u;       // rgba32f: x final M, y final W, z |x_s - x_r| of the final sample, w 1 if valid

// Reservoir slices (each pixelCount long): two, by frame parity p. gi-initial writes slice p;
// temporal reuse reads it at its own pixel only (and last frame's history, slice 1 - p, at the
// reprojected pixel), so it writes its output over it: slice p is next frame's history. Spatial
// reuse reads slice p at neighbours and writes slice 1 - p, whose history is read by then.
RT_CONST uint kGiReservoirSlices = 2u;

// Random-stream names of the reuse stages (rngInit's `pass` argument, hashed with --seed;
// distinct from shared/rng.h's kSeed* so no two stages of a frame share a stream). Initial
// sampling uses the indirect pass's kSeedIndirect: the two never run in one frame, and so GI's
// initial samples are the path tracer's paths.
RT_CONST uint kSeedGiTemporal = 0x6173u;
RT_CONST uint kSeedGiSpatial = 0x6174u;

// Bias mode of reservoir combination.
// Both combine inputs by the balance heuristic (temporal) and pairwise MIS (spatial).
RT_CONST uint kGiBiased = 0u;    // targets without visibility: no rays in reuse (the shading ray tests it)
RT_CONST uint kGiUnbiased = 1u;  // targets with visibility: rays from each input's receiver

RT_CONST uint kGiMaxSpatialNeighbors = 16u;

// Push constants of gi-temporal, the boiling filter, gi-spatial and gi-shade (<= 128 bytes).
struct RestirGiConstants {
  uint lobes;                // kLobe* of brdf.h in target and shading
  uint biasMode;             // kGiBiased / kGiUnbiased
  uint frameIndex;           // seeds the random streams
  uint passSeed;             // pcgHash(--seed + kSeedGi*)
  uint inputSlice;           // reservoir slice this stage reads
  uint outputSlice;          // reservoir slice this stage writes
  uint historySlice;         // temporal: last frame's output
  uint historyValid;         // temporal: 0 on the first frame, after a reset or a cut
  float temporalCap;         // history M <= temporalCap x current M
  float depthThreshold;      // reuse only when |d - d'| <= depthThreshold x d (relative linear depth)
  float normalThresholdCos;  // ... and dot(n, n') >= this
  uint spatialNeighbors;     // k, <= kGiMaxSpatialNeighbors
  float spatialRadius;       // pixels
  float minDistance;         // shortest reconnection accepted by a shift, world units
  float minCosine;           // smallest cos phi at x_s accepted by a shift (grazing reconnections)
  float maxJacobian;         // shifts with |J| outside [1 / this, this] are rejected
  float minReuseRoughness;   // receivers smoother than this (perceptual roughness, with the specular lobe on) keep
                             // their own sample: the path tracer's estimate
  uint disocclusionNeighbors;  // spatial: k where temporal reuse found no history (M <= 1); 0: spatialNeighbors
  float boilingFilterStrength;  // boiling filter on the temporal output: (0, 1], 0 = off (always in unbiased mode)
};

RT_END_NAMESPACE
#endif
