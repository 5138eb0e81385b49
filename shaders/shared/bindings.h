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

// ---- Sets 1 and 2: the G-buffer (render/gbuffer.h): packed integer targets (shared/gbuffer_pack.h
// has the formats; passes read them through glsl/gbuffer_access.glsl) and the rgba16f colour ----
RT_CONST uint kGBufferBindingFrame = 0u;     // uniform FrameConstants
RT_CONST uint kGBufferBindingSurface = 1u;   // rgba32ui: linear depth (0 = no surface), shading and geometric normals, roughness, metalness
RT_CONST uint kGBufferBindingMaterial = 2u;  // rg32ui: base colour (linear), coverage alpha, hit instance
RT_CONST uint kGBufferBindingShading = 3u;   // rg32ui: emission toward the camera, material index + 1
                                             // (this frame only: set 2 binds this frame's too)
RT_CONST uint kGBufferBindingColor = 4u;     // rgba16f: rgb the beauty image: preview shading, then composite's (single-buffered; clamped to 65504)
RT_CONST uint kGBufferTargetCount = 4u;      // surface .. color
RT_CONST uint kGBufferBindingInstances = 5u;  // InstanceRecord[]: this frame's instance transforms (the scene's buffer,
                                              // kSceneBindingInstances), from which motion vectors are rebuilt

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
  CameraData prevGBufferCamera;  // the camera set 2's surfaces were rendered with (their positions
                                 // are rebuilt from depth along its rays); render::GBuffer fills it
  vec2 prevGBufferJitter;        // ... and their primary rays' jitter
  uint countRays;                // 1: every traced ray is counted (shared/ray_counters.h); 0 off
  uint pad;
};

RT_END_NAMESPACE
#endif
