// GLSL-only path tracing shared by the indirect pass (src/passes/indirect/indirect.rgen) and the
// reference pass (src/passes/reference/reference.rgen): light selection, next-event
// estimation by RIS, emitter lookup for MIS, and the iterative bounce loop. Raygen shaders only
// (it traces). The maths is in shared/bsdf_sampling.h, brdf.h and lights.h.
#ifndef RESTIR_PATH_TRACING_GLSL
#define RESTIR_PATH_TRACING_GLSL

#include "shared/shared_defs.h"
#include "shared/alias_table.h"
#include "shared/bsdf_sampling.h"
#include "shared/lights.h"
#include "shared/reservoir.h"
#include "shared/rng.h"
#include "shared/shadow_ray.h"
#include "glsl/gbuffer_access.glsl"
#include "glsl/scene_access.glsl"
#include "glsl/ray_counter.glsl"
#include "passes/indirect/indirect_io.h"
#include "passes/restir/restir_io.h"

layout(push_constant, scalar) uniform PathPushBlock { PathTracingConstants pc; };

layout(location = kPayloadPrimary) rayPayloadEXT PrimaryPayload payload;
layout(location = kPayloadShadow) rayPayloadEXT uint shadowVisible;

// ---- Lights -----------------------------------------------------------------------------------

#include "glsl/light_source.glsl"

// The light index of the triangle a bounce ray hit (kNoEmitter if it is not a light); see the
// lookup's layout in indirect_io.h.
uint emitterLightIndex(PrimaryPayload p) {
  uint geometryTable = uEmitters.e[p.instanceId];
  if (geometryTable == kNoEmitter) return kNoEmitter;
  uint triangleTable = uEmitters.e[geometryTable + p.geometryIndex];
  if (triangleTable == kNoEmitter) return kNoEmitter;
  return uEmitters.e[triangleTable + p.primitiveId];
}

// Paths of one reflection go to the direct lighting (see pathRadianceImpl); without a
// definition (the reference pass, which counts them itself) they are dropped.
#ifndef PATH_ONE_REFLECTION
#define PATH_ONE_REFLECTION(rgb)
#endif

// ---- Path vertices ----------------------------------------------------------------------------

struct PathVertex {
  vec3 position;   // world
  vec3 geoNormal;  // unit, on the side the path arrived from
  vec3 viewDir;    // unit, towards where the path came from
  ShadingSurface shading;
};

// A pixel's primary surface as the first vertex of its path (the view direction as the
// direct-lighting pass's GSurface has it).
PathVertex vertexFromGBuffer(GBufferSurface g) {
  PathVertex v;
  v.position = g.position;
  v.geoNormal = g.geoNormal;
  v.viewDir = normalize(uFrame.camera.position - g.position);
  v.shading.normal = g.normal;
  v.shading.roughness = g.roughness;
  v.shading.metalness = g.metalness;
  v.shading.baseColor = g.baseColor;
  return v;
}

PathVertex vertexFromHit(SurfaceHit h, vec3 rayDirection) {
  PathVertex v;
  v.position = h.position;
  v.geoNormal = h.geoNormal;
  v.viewDir = -rayDirection;
  v.shading.normal = h.normal;
  v.shading.baseColor = h.baseColor;
  v.shading.roughness = h.roughness;
  v.shading.metalness = h.metalness;
  return v;
}

// 1 if nothing blocks the segment towards the light point at distance `dist` along wi
// (shared/shadow_ray.h: both ends kept off their surfaces); alpha-masked geometry is tested by
// the any-hit shader.
bool traceShadow(PathVertex v, vec3 wi, float dist) {
  ShadowRay ray = shadowRayTo(v.position, v.geoNormal, wi, dist);
  shadowVisible = 0u;
  countRay();
  traceRayEXT(uTlas, gl_RayFlagsTerminateOnFirstHitEXT | gl_RayFlagsSkipClosestHitShaderEXT, 0xFF, 0, 0,
              kPathMissShadow, ray.origin, 0.0, ray.direction, ray.tMax, kPayloadShadow);
  return shadowVisible != 0u;
}

// Traces a bounce ray (no culling: shadow rays see back faces too, so both strategies of MIS see
// the same geometry). False on a miss (black background).
bool traceBounce(PathVertex v, vec3 wi) {
  payload.hitT = -1.0;
  countRay();
  traceRayEXT(uTlas, gl_RayFlagsNoneEXT, 0xFF, 0, 0, kPathMissBounce, offsetRayOrigin(v.position, v.geoNormal),
              0.0, wi, 1e30, kPayloadPrimary);
  return payload.hitT >= 0.0;
}

// The light sample (light, uv) at path vertex v (evaluateLightAt, glsl/light_source.glsl).
LightEval evaluateLightSample(PathVertex v, uint lightIndex, vec2 uv) {
  return evaluateLightAt(v.position, v.geoNormal, v.shading, v.viewDir, uLights.lights[lightIndex], uv);
}

vec3 clampContribution(vec3 c) {
  if (!(isFiniteFloat(c.x) && isFiniteFloat(c.y) && isFiniteFloat(c.z))) return vec3(0.0);
  if (pc.clampMax > 0.0) {
    float m = max(c.x, max(c.y, c.z));
    if (m > pc.clampMax) c *= pc.clampMax / m;
  }
  return c;
}

// Next-event estimation at v: RIS over pc.candidates lights from the source distribution p
// (target pHat = unshadowed luminance contribution, shared/reservoir.h risStreamCandidate),
// one shadow ray, and the MIS weight against BRDF sampling:
//   estimate = w_nee(Y) f(Y) V(Y) W,  W = wSum / pHat(Y).
// W is an unbiased estimate of 1 / p_RIS(Y), so E[w_nee(Y) f(Y) V(Y) W] = integral of
// w_nee f V over the lights (RIS needs only pHat > 0 wherever w_nee f V is non-zero). That holds
// for *any* weighting function, so w_nee may use the candidate source pdf p(Y) in place of the
// intractable p_RIS(Y): w_nee = p(y)^2 / (p(y)^2 + p_bsdf(y)^2) (power heuristic, solid angle),
// and the BRDF-sampled hit of the same point y gets w_bsdf = p_bsdf^2 / (p^2 + p_bsdf^2) with the
// same two densities (emissionWeight), so w_nee(y) + w_bsdf(y) = 1 for every path and nothing is
// counted twice or lost. Delta lights cannot be hit by BRDF rays: w_nee = 1.
vec3 nextEventEstimate(PathVertex v, inout Rng rng) {
  if (pc.lightCount == 0u) return vec3(0.0);
  Reservoir r = reservoirEmpty();
  float invM = 1.0 / float(pc.candidates);
  for (uint i = 0u; i < pc.candidates; ++i) {
    uint light = sampleSourceLight(rng);
    vec2 uv = sampleLightUv(uLights.lights[light], rng);
    float u = rngNext(rng);
    LightEval e = evaluateLightSample(v, light, uv);
    // w_i = (1/M) pHat(x_i) / p(x_i), p in the light's own measure (shared/reservoir.h).
    float p = lightSampleDensity(uLights.lights[light], sourceLightPdf(light), uv);
    risStreamCandidate(r, light, uv, e.targetPdf, p, invM, u);
  }
  reservoirFinalize(r, 1.0);
  if (!reservoirValid(r)) return vec3(0.0);
  uint chosen = r.lightIndex;
  LightEval e = evaluateLightSample(v, chosen, r.uv);
  if (!traceShadow(v, e.wi, e.dist)) return vec3(0.0);
  float W = r.W;
  float misWeight = 1.0;
  LightRecord l = uLights.lights[chosen];
  if (!lightIsDelta(l)) {
    float pSource = sourceSolidAnglePdf(pc.source, chosen, l, e.dist, e.lightCosine, e.wi);
    misWeight = powerHeuristic(pSource, bsdfPdf(v.shading, v.viewDir, e.wi, pc.lobes));
  }
  return e.contribution * (W * misWeight);
}

// MIS weight of emission found by a BRDF-sampled ray from a vertex whose sampling density for
// that direction was bsdfPdfValue, arriving at the emitter `lightIndex` at distance dist with
// cosine cosY on the light: w_bsdf = p_bsdf^2 / (p_bsdf^2 + p_src^2) (see nextEventEstimate).
// Emitters that next-event estimation cannot choose (no light record) keep weight 1. `source`
// is the light-sampling strategy's candidate distribution (kSource*).
// `boost` multiplies the light density (the direct pass's misLightBoost; 1 for this pass's NEE).
float emissionWeightFor(uint source, float boost, uint lightIndex, float bsdfPdfValue, float dist, float cosY) {
  if (lightIndex == kNoEmitter || pc.lightCount == 0u) return 1.0;
  float pSource = sourceSolidAnglePdf(source, lightIndex, uLights.lights[lightIndex], dist, cosY, /* wi = */ vec3(0.0));
  return powerHeuristic(bsdfPdfValue, boost * pSource);
}
float emissionWeight(uint lightIndex, float bsdfPdfValue, float dist, float cosY) {
  return emissionWeightFor(pc.source, 1.0, lightIndex, bsdfPdfValue, dist, cosY);
}

// The same for a BRDF ray that escaped to the environment in direction wi (its density is per
// steradian: the map's density of that direction).
float environmentWeightFor(uint source, float boost, float bsdfPdfValue, vec3 wi) {
  uint env = pc.environmentLight;
  return powerHeuristic(bsdfPdfValue, boost * sourceSolidAnglePdf(source, env, uLights.lights[env], 0.0, 1.0, wi));
}

// The radiance a path starting at vertex x_1 = v (the primary hit) brings back towards
// v.viewDir, over paths of 1 .. pc.maxBounces reflections, counting only paths of at least
// `firstCounted` reflections (the indirect pass passes 2: the direct-lighting pass owns paths
// of 1 reflection; the reference passes 1). Vertex x_k contributes next-event estimation
// (paths of k reflections) and the emission its BRDF ray hits (also k reflections, MIS'd), so
// the last vertex x_N still traces its BRDF ray, for emission only.
// Russian roulette before continuing from x_k, k >= pc.rrStart, on the throughput the loop
// returns radiance through: from v, or from x_2 when fromSecondVertex. Any survival probability
// keeps the estimate unbiased; this one spends rays where they carry to what is returned. For
// ReSTIR GI's L_o(x_2) the first bounce's weight is left out of it on purpose: that sample is
// reused at other receivers, and a survival probability set by this receiver's first bounce
// (0.05 behind a dark or grazing one) would leave it 1 / q = 20 x boosts that resampling, whose
// target grows with L_o, then picks out and spreads (fireflies).
// With pc.directMisSource set (the indirect pass, firstCounted = 2), the emission the first
// BRDF ray finds (paths of 1 reflection), weighted by the power heuristic against the direct
// pass's light sampling (shade.rgen applies the complement), goes to the includer's
// PATH_ONE_REFLECTION(rgb) as soon as it is found (so it is not carried through the rest of
// the path's traces); an includer that passes firstCounted = 2 must define it.
// fromSecondVertex (ReSTIR GI's initial sample, with firstCounted = 2): the radiance returned is
// L_o(x_2) towards v, the throughput counted from x_2 on (the first bounce's weight is left
// out); where the first BRDF ray lands, the includer's PATH_FIRST_BOUNCE(position, geoNormal,
// pdf) is called and firstHit set. The roulette and the contribution clamp then see the
// throughput from x_2 on; the rays and the random numbers are otherwise the indirect pass's, in
// the same order. One loop for both, and the first bounce handed out as soon as it is known, so the
// raygen shader keeps no more than the loop's state live across its traces.
vec3 pathRadianceImpl(PathVertex v, uint firstCounted, bool fromSecondVertex, inout Rng rng, out bool firstHit) {
  vec3 radiance = vec3(0.0);
  firstHit = false;
  bool misDirect = firstCounted == 2u && pc.directMisSource != kInvalidLight;
  vec3 throughput = vec3(1.0);  // from x_2 on when fromSecondVertex, else from v
  vec3 firstWeight = vec3(1.0); // the first bounce's weight when fromSecondVertex (throughput * firstWeight: from v)
  for (uint depth = 1u; depth <= pc.maxBounces; ++depth) {
    if (depth >= firstCounted) radiance += clampContribution(throughput * nextEventEstimate(v, rng));
    if (depth >= pc.rrStart) {
      float q = russianRouletteSurvival(throughput);
      if (rngNext(rng) >= q) break;
      throughput /= q;
    }
    vec3 u = vec3(rngNext(rng), rngNext(rng), rngNext(rng));
    BsdfSample bs = sampleBsdf(v.shading, v.viewDir, pc.lobes, u);
    // Directions below the geometric surface cannot leave it (the light side test of
    // evaluateLightSample rejects the same ones).
    if (!(bs.pdf > 0.0) || dot(v.geoNormal, bs.wi) <= 0.0) break;
    // At depth 1 (before any roulette: pc.rrStart >= 2) the path's weight from v is bs.weight,
    // which is what the one-reflection paths below carry.
    if (depth == 1u && fromSecondVertex) {
      firstWeight = bs.weight;
    } else {
      throughput *= bs.weight;
    }
    if (!traceBounce(v, bs.wi)) {
      // Escaped: the environment's radiance, MIS-weighted against its next-event estimate.
      if (pc.environmentLight != kInvalidLight) {
        vec3 le = environmentRadiance(bs.wi);
        if (depth >= firstCounted) radiance += clampContribution(throughput * le * environmentWeightFor(pc.source, 1.0, bs.pdf, bs.wi));
        if (depth == 1u && misDirect) {
          PATH_ONE_REFLECTION(bs.weight * le * environmentWeightFor(pc.directMisSource, pc.directMisBoost, bs.pdf, bs.wi));
        }
      }
      break;
    }
    PrimaryPayload hit = payload;
    SurfaceHit h = reconstructSurface(hit, bs.wi);
    bool emits = h.emission.x > 0.0 || h.emission.y > 0.0 || h.emission.z > 0.0;
    if (depth >= firstCounted && emits) {
      float w = emissionWeight(emitterLightIndex(hit), bs.pdf, hit.hitT, abs(dot(h.geoNormal, bs.wi)));
      radiance += clampContribution(throughput * h.emission * w);
    }
    if (depth == 1u && misDirect && emits) {
      float w = emissionWeightFor(pc.directMisSource, pc.directMisBoost, emitterLightIndex(hit), bs.pdf, hit.hitT,
                                  abs(dot(h.geoNormal, bs.wi)));
      PATH_ONE_REFLECTION(bs.weight * h.emission * w);
    }
    if (depth == 1u && fromSecondVertex) {
      firstHit = true;
#ifdef PATH_FIRST_BOUNCE
      PATH_FIRST_BOUNCE(h.position, h.geoNormal, bs.pdf);
#endif
    }
    // The emission just found closes a path of `depth` reflections, the last this loop may count.
    if (depth == pc.maxBounces) break;
    v = vertexFromHit(h, bs.wi);
    vec3 full = throughput * firstWeight;
    if (max(full.x, max(full.y, full.z)) <= 0.0) break;
  }
  return radiance;
}

vec3 pathRadiance(PathVertex v, uint firstCounted, inout Rng rng) {
  bool unused;
  return pathRadianceImpl(v, firstCounted, false, rng, unused);
}

#ifdef PATH_FIRST_BOUNCE
// ReSTIR GI's initial sample (see pathRadianceImpl): L_o(x_2) over paths of 2 .. pc.maxBounces
// reflections from v; PATH_FIRST_BOUNCE receives x_2.
vec3 pathRadianceFromSecondVertex(PathVertex v, inout Rng rng, out bool firstHit) {
  return pathRadianceImpl(v, 2u, true, rng, firstHit);
}
#endif

#endif
