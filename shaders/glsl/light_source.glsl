// GLSL only: the source distribution of light candidates (uniform or power-proportional through
// the alias table), for every pass that draws lights. The includer declares the alias buffer as
// `uAlias` (entries[], shared/alias_table.h) and push constants `pc` with `source`
// (kSourceUniform / kSourcePower, restir_io.h) and `lightCount`.
#ifndef RESTIR_LIGHT_SOURCE_GLSL
#define RESTIR_LIGHT_SOURCE_GLSL
#include "shared/alias_table.h"
#include "shared/rng.h"

// Probability that source distribution `source` (kSource*) picks light `index`.
float sourceLightPdfFor(uint source, uint index) {
  return source == kSourcePower ? uAlias.entries[index].pdf : 1.0 / float(pc.lightCount);
}

// Probability that this pass's source distribution picks light `index`.
float sourceLightPdf(uint index) { return sourceLightPdfFor(pc.source, index); }

// One light from the source distribution (two random numbers).
uint sampleSourceLight(inout Rng rng) {
  float u0 = rngNext(rng);
  float u1 = rngNext(rng);
  uint bucket = aliasBucket(u0, pc.lightCount);
  return pc.source == kSourcePower ? aliasResolve(bucket, uAlias.entries[bucket], u1) : bucket;
}

#endif
