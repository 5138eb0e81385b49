// GLSL only (a .h so that the build tracks it): the per-pixel reads every denoiser shader
// shares (the G-buffer: glsl/gbuffer_access.glsl). Included by bilateral.comp and svgf_*.comp.
#ifndef RESTIR_DENOISE_COMMON_H
#define RESTIR_DENOISE_COMMON_H
#include "shared/shared_defs.h"
#include "shared/denoise.h"
#include "glsl/gbuffer_access.glsl"
#include "passes/denoise/denoise_io.h"

bool finite3(vec3 v) { return !(any(isnan(v)) || any(isinf(v))); }
// Non-finite lighting (a stray NaN from a lighting pass) is treated as black, so that one bad
// pixel does not spread over the filter window.
vec3 sanitize(vec3 c) { return finite3(c) ? max(c, vec3(0.0)) : vec3(0.0); }
vec3 albedoAt(ivec2 p) { return demodulationAlbedo(gbufferBaseColor(p)); }


#endif
