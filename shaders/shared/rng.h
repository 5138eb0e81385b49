// Random numbers: a PCG hash for seeding and a per-pixel PCG32 stream (O'Neill 2014;
// "Hash Functions for GPU Rendering", Jarzynski and Olano 2020). Shared so CPU tests can
// reproduce a pixel's sequence.
#ifndef RESTIR_RNG_H
#define RESTIR_RNG_H
#include "shared_defs.h"

RT_BEGIN_NAMESPACE

RT_FN uint pcgHash(uint v) {
  uint state = v * 747796405u + 2891336453u;
  uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}

struct Rng {
  uint state;
};

// The `pass` argument of rngInit: one name per pass (and per spatial iteration) that draws
// numbers, all distinct, so no two stages of a frame share a stream.
RT_CONST uint kSeedInitial = 1u;    // ReSTIR initial sampling
RT_CONST uint kSeedTemporal = 2u;   // temporal reuse
RT_CONST uint kSeedSpatial0 = 3u;   // spatial reuse iteration i uses kSeedSpatial0 + i
RT_CONST uint kMaxSeedSpatialIterations = 8u;  // ... for i < this (DirectLightingSettings::kMaxSpatialIterations)
RT_CONST uint kSeedPresample = 11u;  // light presampling (after the spatial range)
RT_CONST uint kSeedShade = 100u;     // shading
RT_CONST uint kSeedTraceOnly = 200u; // bare traces (bench --trace-only)
RT_CONST uint kSeedIndirect = 0x1d1ec7u;   // the indirect pass: pcgHash(--seed + this)
RT_CONST uint kSeedReference = 0x5eedu;    // the reference pass: pcgHash(--seed + this)

// A stream for (pixel, frame, pass), `pass` one of the kSeed* above.
RT_FN Rng rngInit(uvec2 pixel, uint frame, uint pass) {
  Rng r;
  r.state = pcgHash(pixel.x + pcgHash(pixel.y + pcgHash(frame + pcgHash(pass))));
  return r;
}

// Uniform float in [0, 1): 24 random bits.
RT_FN float rngNext(RT_INOUT(Rng) r) {
  r.state = r.state * 747796405u + 2891336453u;
  uint word = ((r.state >> ((r.state >> 28u) + 4u)) ^ r.state) * 277803737u;
  word = (word >> 22u) ^ word;
  return float(word >> 8u) * (1.0f / 16777216.0f);
}

RT_END_NAMESPACE
#endif
