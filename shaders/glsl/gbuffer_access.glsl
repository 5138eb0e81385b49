// GLSL-only: the G-buffer as every pass sees it: this frame's targets and frame constants (set
// kSetGBuffer) and last frame's targets (set kSetPrevGBuffer), shared/bindings.h's one layout.
// The G-buffer pass writes the current targets; the others read them.
#ifndef RESTIR_GBUFFER_ACCESS_GLSL
#define RESTIR_GBUFFER_ACCESS_GLSL
#include "shared/bindings.h"

layout(set = kSetGBuffer, binding = kGBufferBindingFrame, scalar) uniform FrameBlock { FrameConstants uFrame; };
layout(set = kSetGBuffer, binding = kGBufferBindingPosition, rgba32f) uniform image2D uPosition;
layout(set = kSetGBuffer, binding = kGBufferBindingNormal, rgba32f) uniform image2D uNormal;
layout(set = kSetGBuffer, binding = kGBufferBindingGeoNormal, rgba32f) uniform image2D uGeoNormal;
layout(set = kSetGBuffer, binding = kGBufferBindingAlbedo, rgba32f) uniform image2D uAlbedo;
layout(set = kSetGBuffer, binding = kGBufferBindingMotion, rgba32f) uniform image2D uMotion;
layout(set = kSetGBuffer, binding = kGBufferBindingEmission, rgba32f) uniform image2D uEmission;
layout(set = kSetGBuffer, binding = kGBufferBindingColor, rgba32f) uniform image2D uColor;

layout(set = kSetPrevGBuffer, binding = kGBufferBindingPosition, rgba32f) uniform readonly image2D uPrevPosition;
layout(set = kSetPrevGBuffer, binding = kGBufferBindingNormal, rgba32f) uniform readonly image2D uPrevNormal;
layout(set = kSetPrevGBuffer, binding = kGBufferBindingGeoNormal, rgba32f) uniform readonly image2D uPrevGeoNormal;
layout(set = kSetPrevGBuffer, binding = kGBufferBindingAlbedo, rgba32f) uniform readonly image2D uPrevAlbedo;
layout(set = kSetPrevGBuffer, binding = kGBufferBindingMotion, rgba32f) uniform readonly image2D uPrevMotion;

ivec2 screenSize() { return ivec2(uFrame.resolution); }
bool inScreen(ivec2 p) { return all(greaterThanEqual(p, ivec2(0))) && all(lessThan(p, screenSize())); }

#endif
