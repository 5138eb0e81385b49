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

// The next 32 random bits of the stream.
RT_FN uint rngNextUint(RT_INOUT(Rng) r) {
  r.state = r.state * 747796405u + 2891336453u;
  uint word = ((r.state >> ((r.state >> 28u) + 4u)) ^ r.state) * 277803737u;
  return (word >> 22u) ^ word;
}

// Uniform float in [0, 1): the top 24 of the next 32 bits (a float holds no more).
RT_FN float rngNext(RT_INOUT(Rng) r) { return float(rngNextUint(r) >> 8u) * (1.0f / 16777216.0f); }

// floor(a x b / 2^32), the high word of the 64-bit product, from 16-bit halves (GLSL without
// 64-bit integers, C++ alike).
RT_FN uint mulHi32(uint a, uint b) {
  uint aLo = a & 0xffffu, aHi = a >> 16u, bLo = b & 0xffffu, bHi = b >> 16u;
  uint lolo = aLo * bLo, lohi = aLo * bHi, hilo = aHi * bLo;
  uint middle = (lolo >> 16u) + (lohi & 0xffffu) + (hilo & 0xffffu);
  return aHi * bHi + (lohi >> 16u) + (hilo >> 16u) + (middle >> 16u);
}

// A uniform index in [0, count) from 32 random bits: floor(bits x count / 2^32). Every index
// gets floor or ceil of 2^32 / count of the bit patterns, so the relative error of its
// probability is below count / 2^32 (0.08 % at 3.4M lights); a 24-bit float would give
// count / 2^24 (20 % at 3.4M).
RT_FN uint uniformIndex(uint bits, uint count) { return mulHi32(bits, count); }

RT_END_NAMESPACE
#endif
