// GLSL only: the source distribution of light candidates (uniform or power-proportional through
// the alias table) and the evaluation of a light sample at a surface, for every pass that
// draws lights (ReSTIR's and the path tracers'). The includer declares the alias buffer as
// `uAlias` (entries[], shared/alias_table.h), push constants `pc` with `source`
// (kSourceUniform / kSourcePower, restir_io.h), `lightCount` and `lobes` (kLobe*), and includes
// glsl/scene_access.glsl first (sampleTexture, the environment map).
#ifndef RESTIR_LIGHT_SOURCE_GLSL
#define RESTIR_LIGHT_SOURCE_GLSL
#include "shared/alias_table.h"
#include "shared/brdf.h"
#include "shared/bsdf_sampling.h"
#include "shared/lights.h"
#include "shared/rng.h"

// Probability that source distribution `source` (kSource*) picks light `index`.
float sourceLightPdfFor(uint source, uint index) {
  return source == kSourcePower ? uAlias.entries[index].pdf : 1.0 / float(pc.lightCount);
}

// Probability that this pass's source distribution picks light `index`.
float sourceLightPdf(uint index) { return sourceLightPdfFor(pc.source, index); }

// Map coordinates of an environment direction drawn from the map's alias table, uniform in solid
// angle within the drawn texel (docs/environment.md, "Drawing a direction"): five random numbers.
// Its density is environmentDensityAtUv.
vec2 sampleEnvironmentUv(inout Rng rng) {
  EnvironmentMapInfo e = uEnvironment.info;
  vec2 uBucket = vec2(rngNext(rng), rngNext(rng));
  float uAlias = rngNext(rng);
  vec2 uTexel = vec2(rngNext(rng), rngNext(rng));
  uint bucket = environmentAliasBucket(e, uBucket);
  uint texel = aliasResolve(bucket, uEnvironmentAlias.entries[bucket], uAlias);
  return environmentUvInTexel(e, texel, uTexel);
}

// The two numbers that place a sample on light l (lightPointFromRandom, stored in reservoirs):
// two uniform random numbers, or for the environment the map coordinates drawn by its table.
vec2 sampleLightUv(LightRecord l, inout Rng rng) {
  if (l.type == kLightEnvironment) return sampleEnvironmentUv(rng);
  return vec2(rngNext(rng), rngNext(rng));
}

// The density of sample uv of light l chosen with probability pLight, in the light's own measure
// (shared/lights.h lightPointPdf): area for triangles, pLight for the delta lights, and for the
// environment pLight x the map's solid-angle density at uv. The RIS weight of a candidate.
float lightSampleDensity(LightRecord l, float pLight, vec2 uv) {
  if (l.type == kLightEnvironment) return pLight * environmentDensityAtUv(uv);
  return lightPointPdf(l, pLight);
}

// One light from the source distribution (two random numbers). The bucket takes 32 random bits
// (rng.h uniformIndex): with a 24-bit float, millions of lights would be chosen with
// probabilities up to count / 2^24 off their table's (20 % at 3.4M), biasing the estimate.
uint sampleSourceLight(inout Rng rng) {
  uint bits = rngNextUint(rng);
  float u1 = rngNext(rng);
  uint bucket = uniformIndex(bits, pc.lightCount);
  return pc.source == kSourcePower ? aliasResolve(bucket, uAlias.entries[bucket], u1) : bucket;
}

// sampleSourceLight (the same light from the same random numbers) with its probability under
// this pass's source, sourceLightPdf(light) bit for bit, from the one alias entry the draw read
// (AliasEntry::aliasPdf) instead of a second random read of the table.
uint sampleSourceLightWithPdf(inout Rng rng, out float pdf) {
  uint bits = rngNextUint(rng);
  float u1 = rngNext(rng);
  uint bucket = uniformIndex(bits, pc.lightCount);
  if (pc.source != kSourcePower) {
    pdf = 1.0 / float(pc.lightCount);
    return bucket;
  }
  AliasEntry e = uAlias.entries[bucket];
  pdf = aliasResolvedPdf(e, u1);
  return aliasResolve(bucket, e, u1);
}

// Solid-angle density with which source distribution `source` produces a point of light
// `index` (record l) seen at distance dist with |cos| lightCosine at the light, in direction wi
// (unit, towards the light): the area density converted for triangles, the environment's own
// (per steradian, the map's density of wi), 0 for the delta lights. The light-sampling side and
// the BRDF-hit side of every MIS weight use it.
float sourceSolidAnglePdf(uint source, uint index, LightRecord l, float dist, float lightCosine, vec3 wi) {
  float pLight = sourceLightPdfFor(source, index);
  if (l.type == kLightEnvironment) return pLight * environmentDensity(wi);
  float p = lightPointPdf(l, pLight);
  if (l.type == kLightTriangle) return areaToSolidAngle(p, dist, lightCosine);
  return lightIsDelta(l) ? 0.0 : p;
}

struct LightEval {
  vec3 contribution;  // BRDF x cos x incident: the reflected radiance if visible, before any weight
  vec3 wi;            // unit direction to the light
  float dist;         // distance to the light point
  float targetPdf;    // pHat = luminance(contribution)
  float lightCosine;  // |cos| at the light point (triangles; 1 for the other lights)
};

// No contribution (no surface, no light).
LightEval noLightEval() {
  LightEval e;
  e.contribution = vec3(0.0);
  e.wi = vec3(0.0, 0.0, 1.0);
  e.dist = 0.0;
  e.targetPdf = 0.0;
  e.lightCosine = 1.0;
  return e;
}

// The unshadowed contribution of light sample (record l, uv) at a surface point (position,
// geometric normal, shading, direction to the viewer), with the BRDF lobes pc.lobes.
LightEval evaluateLightAt(vec3 position, vec3 geoNormal, ShadingSurface shading, vec3 viewDir, LightRecord l,
                          vec2 uv) {
  LightEval e = noLightEval();
  LightPoint lp = lightPointFromRandom(l, uv);
  vec3 emission = l.emission;
  if (l.type == kLightTriangle && l.emissiveTexture >= 0) emission *= sampleTexture(l.emissiveTexture, lp.texcoord).xyz;
  if (l.type == kLightEnvironment) emission = environmentRadianceAtUv(uv);
  vec3 incident = lightIncident(l, lp, emission, position, e.wi, e.dist);
  if (l.type == kLightTriangle) e.lightCosine = abs(dot(lp.normal, e.wi));
  float cosX = dot(shading.normal, e.wi);
  // Light below the geometric surface cannot arrive, whatever the shading normal says.
  if (cosX <= 0.0 || dot(geoNormal, e.wi) <= 0.0) return e;
  e.contribution = evalBrdf(shading, viewDir, e.wi, pc.lobes) * cosX * incident;
  e.targetPdf = luminance(e.contribution);
  if (!isFiniteFloat(e.targetPdf) || e.targetPdf < 0.0) {
    e.contribution = vec3(0.0);
    e.targetPdf = 0.0;
  }
  return e;
}

#endif
