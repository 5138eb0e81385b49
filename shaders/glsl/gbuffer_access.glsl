// GLSL-only: the G-buffer as every pass sees it: this frame's targets and frame constants (set
// kSetGBuffer) and last frame's targets (set kSetPrevGBuffer), shared/bindings.h's one layout.
// The G-buffer pass writes the current targets (gbufferStore); the others read them only
// through the gbuffer* functions below, which unpack shared/gbuffer_pack.h's formats.
#ifndef RESTIR_GBUFFER_ACCESS_GLSL
#define RESTIR_GBUFFER_ACCESS_GLSL
#include "shared/bindings.h"
#include "shared/gbuffer_pack.h"
#include "shared/scene_types.h"

layout(set = kSetGBuffer, binding = kGBufferBindingFrame, scalar) uniform FrameBlock { FrameConstants uFrame; };
layout(set = kSetGBuffer, binding = kGBufferBindingSurface, rgba32ui) uniform uimage2D uGSurface;
layout(set = kSetGBuffer, binding = kGBufferBindingMaterial, rg32ui) uniform uimage2D uGMaterial;
layout(set = kSetGBuffer, binding = kGBufferBindingShading, rg32ui) uniform uimage2D uGShading;
layout(set = kSetGBuffer, binding = kGBufferBindingColor, rgba16f) uniform image2D uColor;
layout(set = kSetGBuffer, binding = kGBufferBindingInstances, scalar) readonly buffer GBufferInstanceBlock {
  InstanceRecord records[];
} uGInstances;

layout(set = kSetPrevGBuffer, binding = kGBufferBindingSurface, rgba32ui) uniform readonly uimage2D uPrevGSurface;
layout(set = kSetPrevGBuffer, binding = kGBufferBindingMaterial, rg32ui) uniform readonly uimage2D uPrevGMaterial;

ivec2 screenSize() { return ivec2(uFrame.resolution); }
bool inScreen(ivec2 p) { return all(greaterThanEqual(p, ivec2(0))) && all(lessThan(p, screenSize())); }

// The frame images (render::FrameImages: lighting, direct, indirect) and the denoisers' images
// are rgba16f: radiance is clamped to the largest finite half, 65504, on the way in (a firefly
// that large would otherwise become an infinity and spread through the filters).
vec4 toHalfRange(vec4 v) { return min(v, vec4(kGBufferHalfMax)); }
// AOV-only images nobody asked for are 1 x 1 placeholders (render::AovImages): a pass writes
// one only where p lies inside its imageSize.
bool inImage(ivec2 p, ivec2 size) { return all(lessThan(p, size)); }

// What the passes read of a pixel's surface (this frame's or last frame's).
struct GBufferSurface {
  vec3 position;   // world (scene units), rebuilt from depth along the pixel's primary ray
  float depth;     // linear depth along its frame's camera (0 = no surface)
  vec3 normal;     // shading normal (normal-mapped), facing the side the ray came from
  float roughness; // perceptual
  vec3 geoNormal;  // geometric normal, same side as the shading normal
  float metalness;
  vec3 baseColor;  // linear
  float alpha;     // coverage
  uint instance;   // gl_InstanceID of the hit, kGBufferNoInstance on a miss
};

GBufferSurface gbufferUnpack(uvec4 surface, uvec2 material, CameraData cam, vec2 samplePos) {
  GBufferSurface s;
  s.depth = gbufferSurfaceDepth(surface);
  s.position = s.depth > 0.0 ? gbufferReconstructPosition(cam, samplePos, uFrame.resolution, s.depth) : vec3(0.0);
  s.normal = gbufferSurfaceNormal(surface);
  s.roughness = gbufferSurfaceRoughness(surface);
  s.geoNormal = gbufferSurfaceGeoNormal(surface);
  s.metalness = gbufferSurfaceMetalness(surface);
  s.baseColor = gbufferMaterialBaseColor(material);
  s.alpha = gbufferMaterialAlpha(material);
  s.instance = gbufferMaterialInstance(material);
  return s;
}

// The sample position of pixel p's primary ray this frame and last frame (pixels).
vec2 gbufferSamplePos(ivec2 p) { return vec2(p) + vec2(0.5) + uFrame.jitter; }
vec2 gbufferPrevSamplePos(ivec2 p) { return vec2(p) + vec2(0.5) + uFrame.prevGBufferJitter; }

GBufferSurface gbufferSurface(ivec2 p) {
  return gbufferUnpack(imageLoad(uGSurface, p), imageLoad(uGMaterial, p).xy, uFrame.camera, gbufferSamplePos(p));
}
GBufferSurface gbufferPrevSurface(ivec2 p) {
  return gbufferUnpack(imageLoad(uPrevGSurface, p), imageLoad(uPrevGMaterial, p).xy, uFrame.prevGBufferCamera,
                       gbufferPrevSamplePos(p));
}

// Single fields, for passes that need no more (each loads one target).
float gbufferDepth(ivec2 p) { return gbufferSurfaceDepth(imageLoad(uGSurface, p)); }
float gbufferPrevDepth(ivec2 p) { return gbufferSurfaceDepth(imageLoad(uPrevGSurface, p)); }
vec3 gbufferNormal(ivec2 p) { return gbufferSurfaceNormal(imageLoad(uGSurface, p)); }
vec3 gbufferPrevNormal(ivec2 p) { return gbufferSurfaceNormal(imageLoad(uPrevGSurface, p)); }
vec3 gbufferBaseColor(ivec2 p) { return gbufferMaterialBaseColor(imageLoad(uGMaterial, p).xy); }
uint gbufferInstance(ivec2 p) { return gbufferMaterialInstance(imageLoad(uGMaterial, p).xy); }
uint gbufferPrevInstance(ivec2 p) { return gbufferMaterialInstance(imageLoad(uPrevGMaterial, p).xy); }
// World position of this frame's surface at p (meaningless where depth is 0).
vec3 gbufferPosition(ivec2 p) {
  return gbufferReconstructPosition(uFrame.camera, gbufferSamplePos(p), uFrame.resolution, gbufferDepth(p));
}
// Previous pixel position minus this frame's sample position (pixels), rebuilt from depth, the
// hit instance's transforms and last frame's camera (shared/gbuffer_pack.h gbufferMotionVector).
// gbufferMotionOf takes the depth and instance of a GBufferSurface the caller already loaded;
// gbufferMotion loads them.
// The instance's map from this frame's world to last frame's (the identity for a static
// instance or kGBufferNoInstance).
mat4 gbufferPrevWorldFromWorld(uint instance) {
  return instance != kGBufferNoInstance ? uGInstances.records[instance].prevWorldFromWorld : mat4(1.0);
}
vec2 gbufferMotionOf(ivec2 p, float depth, uint instance) {
  return gbufferMotionVector(uFrame.camera, uFrame.prevCamera, gbufferSamplePos(p), uFrame.resolution, depth,
                             depth > 0.0 ? gbufferPrevWorldFromWorld(instance) : mat4(1.0));
}
vec2 gbufferMotion(ivec2 p) { return gbufferMotionOf(p, gbufferDepth(p), gbufferInstance(p)); }
// The linear depth at which last frame's camera saw the surface point at world `position` on
// `instance` (its instance's motion undone): what a temporal pass compares last frame's depth
// with. For a point of a surface (depth > 0).
float gbufferExpectedPrevDepth(vec3 position, uint instance) {
  vec3 prevWorld = vec3(gbufferPrevWorldFromWorld(instance) * vec4(position, 1.0));
  return cameraLinearDepth(uFrame.prevCamera, prevWorld);
}
float gbufferExpectedPrevDepth(GBufferSurface s) { return gbufferExpectedPrevDepth(s.position, s.instance); }
// Emitted radiance toward the camera (on a miss: the visible environment).
vec3 gbufferEmission(ivec2 p) { return gbufferShadingEmission(imageLoad(uGShading, p).xy); }

// The G-buffer pass's write of one pixel: `s.position` is not stored (it follows from depth), nor
// the motion vector (gbufferMotion rebuilds it).
void gbufferStore(ivec2 p, GBufferSurface s, vec3 emission, uint materialSlot) {
  imageStore(uGSurface, p, gbufferPackSurface(s.depth, s.normal, s.geoNormal, s.roughness, s.metalness));
  imageStore(uGMaterial, p, uvec4(gbufferPackMaterial(s.baseColor, s.alpha, s.instance), 0u, 0u));
  imageStore(uGShading, p, uvec4(gbufferPackShading(emission, materialSlot), 0u, 0u));
}

#endif
