// The indirect pass's shader (indirect.rgen, indirect_aovs.rgen): from each pixel's primary
// surface (the G-buffer), one path of up to maxBounces reflections (paths of 2 or more
// reflections), added into the composite's lighting image. Its first BRDF ray also closes paths
// of one reflection: with pc.directMisSource set, what emission it finds is MIS-weighted against
// the direct pass's light sampling and added to the lighting (shade.rgen weights its light
// samples by the complement). With PASS_WRITES_AOVS (indirect_aovs.rgen, for renderers that keep
// the AOVs) it also writes the indirect AOV and adds the one-reflection paths to the direct AOV;
// the pipeline without them is chosen otherwise, because on the H100 the AOV writes cost 5 % of
// the pass by their presence alone (docs/performance.md, seventh session).
#extension GL_EXT_ray_tracing : require
#include "shared/shared_defs.h"
#include "glsl/gbuffer_access.glsl"
#include "passes/indirect/indirect_io.h"

layout(set = kSetPass, binding = kIndirectBindingLighting, rgba16f) uniform image2D uLighting;
#ifdef PASS_WRITES_AOVS
layout(set = kSetPass, binding = kIndirectBindingIndirect, rgba16f) uniform writeonly image2D uIndirect;
layout(set = kSetPass, binding = kIndirectBindingDirect, rgba16f) uniform image2D uDirect;
#endif

#define ONE_REFLECTION_LIGHTING uLighting
#define ONE_REFLECTION_DIRECT uDirect
#include "glsl/one_reflection.glsl"
#include "glsl/path_tracing.glsl"

void main() {
  ivec2 pixel = ivec2(gl_LaunchIDEXT.xy);
  GBufferSurface g = gbufferSurface(pixel);
  if (g.depth <= 0.0) {
#ifdef PASS_WRITES_AOVS
    if (inImage(pixel, imageSize(uIndirect))) imageStore(uIndirect, pixel, vec4(0.0, 0.0, 0.0, 1.0));
#endif
    return;
  }
  PathVertex v = vertexFromGBuffer(g);

  Rng rng = rngInit(uvec2(pixel), pc.frameIndex, pcgHash(pc.seed + kSeedIndirect));
  vec3 indirect = pathRadiance(v, 2u, rng);
#ifdef PASS_WRITES_AOVS
  if (inImage(pixel, imageSize(uIndirect))) imageStore(uIndirect, pixel, toHalfRange(vec4(indirect, 1.0)));
#endif
  vec4 lighting = imageLoad(uLighting, pixel);
  imageStore(uLighting, pixel, toHalfRange(vec4(lighting.xyz + indirect, lighting.w)));
}
