// The descriptor sets every pass binds, their shared bindings, the frame constants and the ray
// payload locations: the one list C++ (render/, passes/) and GLSL (shaders/glsl/*_access.glsl)
// both use. A pass's own bindings (set kSetPass) are in its _io.h.
#ifndef RESTIR_BINDINGS_H
#define RESTIR_BINDINGS_H
#include "camera.h"

RT_BEGIN_NAMESPACE

// ---- Descriptor sets: the same numbers in every pipeline ------------------------------------------
RT_CONST uint kSetScene = 0u;        // render/gpu_scene.h: geometry, materials, textures, TLAS, lights
RT_CONST uint kSetGBuffer = 1u;      // render/gbuffer.h: this frame's G-buffer and frame constants
RT_CONST uint kSetPrevGBuffer = 2u;  // last frame's G-buffer (same layout as kSetGBuffer)
RT_CONST uint kSetPass = 3u;         // the pass's own resources (its _io.h)
RT_CONST uint kSetCount = 4u;

// ---- Set 0: the scene (GpuScene, GpuLights) ---------------------------------------------------------
RT_CONST uint kSceneBindingTlas = 0u;        // accelerationStructureEXT (ray-tracing stages only)
RT_CONST uint kSceneBindingInstances = 1u;   // InstanceRecord[]
RT_CONST uint kSceneBindingGeometries = 2u;  // GeometryRecord[]
RT_CONST uint kSceneBindingMaterials = 3u;   // Material[]
RT_CONST uint kSceneBindingLights = 4u;      // LightRecord[] (emissive triangles, punctual lights, environment)
RT_CONST uint kSceneBindingLightAlias = 5u;  // AliasEntry[]: power-proportional light choice (1 dummy entry when empty)
RT_CONST uint kSceneBindingEmitters = 6u;    // uint[]: hit triangle -> light index (render/gpu_lights.h)
RT_CONST uint kSceneBindingEnvironmentMap = 7u;    // sampler2D: the environment map's radiance (RGBA32F,
                                                   // linear filtering, u repeats, v clamps; 1x1 black: none)
RT_CONST uint kSceneBindingEnvironmentAlias = 8u;  // AliasEntry[]: one per map texel (1 dummy entry when black)
RT_CONST uint kSceneBindingEnvironmentInfo = 9u;   // EnvironmentMapInfo (shared/environment.h)
RT_CONST uint kSceneBindingRayCounters = 10u;  // uint[kRayCounterSlots]: rays traced per pass (shared/ray_counters.h)
RT_CONST uint kSceneBindingTextures = 11u;   // sampler2D[] (bindless, variable count: the last binding)

// ---- Sets 1 and 2: the G-buffer (render/gbuffer.h), all targets rgba32f storage images -------------
RT_CONST uint kGBufferBindingFrame = 0u;     // uniform FrameConstants
RT_CONST uint kGBufferBindingPosition = 1u;  // xyz world position (scene units), w linear depth (0 = no surface)
RT_CONST uint kGBufferBindingNormal = 2u;    // xyz shading normal (normal-mapped, facing the camera side), w roughness
RT_CONST uint kGBufferBindingGeoNormal = 3u; // xyz geometric normal (same side as shading normal), w metalness
RT_CONST uint kGBufferBindingAlbedo = 4u;    // rgb base colour (linear), a coverage alpha
RT_CONST uint kGBufferBindingMotion = 5u;    // xy previous pixel position - current sample position (pixels), z hit instance (-1 none), w primitive id
RT_CONST uint kGBufferBindingEmission = 6u;  // rgb emitted radiance toward the camera (on a miss: the environment), a material index + 1 (0 = no surface)
RT_CONST uint kGBufferBindingColor = 7u;     // rgb the beauty image: preview shading, then composite's (single-buffered)
RT_CONST uint kGBufferTargetCount = 7u;      // position .. color

// ---- Ray payload locations -----------------------------------------------------------------------------
RT_CONST int kPayloadPrimary = 0;  // PrimaryPayload (passes/gbuffer/gbuffer_io.h): primary and bounce rays
RT_CONST int kPayloadShadow = 1;   // uint: 1 if the shadow ray reached its end (shadow.rmiss)

// Push-constant blocks are at most this many bytes (the Vulkan minimum of maxPushConstantsSize).
RT_CONST uint kMaxPushConstantBytes = 128u;

struct FrameConstants {
  CameraData camera;
  CameraData prevCamera;  // last frame's camera (motion vectors)
  vec2 resolution;        // pixels
  vec2 jitter;            // sub-pixel offset of this frame's primary rays, in [-0.5, 0.5)
  uint frameIndex;
  vec3 environmentBackground;  // scale of the environment radiance primary rays that miss see:
                               // 1 (--environment-visible on) or 0 (off: black, lighting unchanged)
  uint countRays;              // 1: every traced ray is counted (shared/ray_counters.h); 0 off
};

RT_END_NAMESPACE
#endif
