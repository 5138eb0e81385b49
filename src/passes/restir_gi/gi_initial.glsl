// ReSTIR GI initial sampling (Ouyang 2021, sec. 4.1), first half, the shader of
// gi_initial.rgen and gi_initial_aovs.rgen: from each pixel's visible point x_v, the indirect
// pass's path (glsl/path_tracing.glsl: its first BRDF-sampled bounce finds x_s, and from x_s on
// next-event estimation and MIS at every vertex) gives L_o(x_s), the radiance of paths of 2+
// reflections at x_v. The raw sample (x_s, n_s, L_o, source pdf = the BRDF sampling density at
// x_v in solid angle) goes to the GI reservoirs; gi_finalize.comp weighs it at x_v (target
// pHat = luminance(f |n.w| L_o), W = 1 / pdf: a one-candidate reservoir). The emission the first
// ray hits (paths of one reflection) is the direct lighting's BRDF half, MIS-weighted against
// the direct pass's light samples exactly as indirect.glsl does, and added to the lighting (and
// with PASS_WRITES_AOVS, to the direct AOV) here.
#extension GL_EXT_ray_tracing : require
#include "passes/restir_gi/gi_bindings.glsl"

#define ONE_REFLECTION_LIGHTING uGiLighting
#define ONE_REFLECTION_DIRECT uGiDirect
#include "glsl/one_reflection.glsl"
// x_s as soon as the first ray finds it; must precede path_tracing.glsl, whose push block gives `pc`.
#define PATH_FIRST_BOUNCE(position, geoNormal, pdf) \
  storeGiRawHit(pc.giOutputSlice, ivec2(gl_LaunchIDEXT.xy), position, geoNormal, pdf)
#include "glsl/path_tracing.glsl"

void main() {
  ivec2 pixel = ivec2(gl_LaunchIDEXT.xy);
  GBufferSurface g = gbufferSurface(pixel);
  if (g.depth <= 0.0) {
    storeGiReservoir(pc.giOutputSlice, pixel, giReservoirEmpty());
    return;
  }
  PathVertex v = vertexFromGBuffer(g);

  // The indirect pass's path, same numbers in the same order (pathRadianceFromSecondVertex): the
  // first bounce and the next-event estimates are the path tracer's; the Russian roulette and the
  // contribution clamp see the throughput from x_s on (L_o(x_s) is reused at other receivers), so
  // --gi-reuse none renders the path tracer's image in expectation, with somewhat longer paths.
  Rng rng = rngInit(uvec2(pixel), pc.frameIndex, pcgHash(pc.seed + kSeedIndirect));
  bool hit;
  vec3 radiance = pathRadianceFromSecondVertex(v, rng, hit);
  storeGiRawRadiance(pc.giOutputSlice, pixel, hit, radiance);
}
