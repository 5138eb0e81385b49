// GLSL-only, raygen shaders that trace the indirect path (src/passes/indirect/indirect.glsl,
// src/passes/restir_gi/gi_initial.glsl): addOneReflection(c) adds the MIS-weighted emission the
// first BRDF ray found (paths of one reflection, glsl/path_tracing.glsl's PATH_ONE_REFLECTION)
// to the includer's lighting image ONE_REFLECTION_LIGHTING and, with PASS_WRITES_AOVS, to its
// direct AOV ONE_REFLECTION_DIRECT (which keeps meaning "paths of 1 reflection").
#ifndef RESTIR_ONE_REFLECTION_GLSL
#define RESTIR_ONE_REFLECTION_GLSL
#include "glsl/gbuffer_access.glsl"

void addOneReflection(vec3 c) {
  if (!(isFiniteFloat(c.x) && isFiniteFloat(c.y) && isFiniteFloat(c.z))) return;
  ivec2 pixel = ivec2(gl_LaunchIDEXT.xy);
  vec4 lighting = imageLoad(ONE_REFLECTION_LIGHTING, pixel);
  imageStore(ONE_REFLECTION_LIGHTING, pixel, toHalfRange(vec4(lighting.xyz + c, lighting.w)));
#ifdef PASS_WRITES_AOVS
  if (inImage(pixel, imageSize(ONE_REFLECTION_DIRECT))) {
    vec4 direct = imageLoad(ONE_REFLECTION_DIRECT, pixel);
    imageStore(ONE_REFLECTION_DIRECT, pixel, toHalfRange(vec4(direct.xyz + c, direct.w)));
  }
#endif
}
#define PATH_ONE_REFLECTION(rgb) addOneReflection(rgb)

#endif
