// G-buffer pass interface shared by gbuffer_pass.cpp and the gbuffer shaders: bindings,
// push constants and the meaning of each target.
#ifndef RESTIR_GBUFFER_IO_H
#define RESTIR_GBUFFER_IO_H
#include "shared/camera.h"

RT_BEGIN_NAMESPACE

// Set 0: the scene (render/gpu_scene.h), shared by every pass that traces rays.
RT_CONST uint kSceneBindingTlas = 0u;       // accelerationStructureEXT
RT_CONST uint kSceneBindingInstances = 1u;  // InstanceRecord[]
RT_CONST uint kSceneBindingGeometries = 2u; // GeometryRecord[]
RT_CONST uint kSceneBindingMaterials = 3u;  // Material[]
RT_CONST uint kSceneBindingTextures = 4u;   // sampler2D[] (bindless, variable count)

// Set 1: this frame's G-buffer targets, all rgba32f storage images (GENERAL layout).
RT_CONST uint kGBufferBindingFrame = 0u;     // uniform FrameConstants
RT_CONST uint kGBufferBindingPosition = 1u;  // xyz world position (scene units), w linear depth (0 = no surface)
RT_CONST uint kGBufferBindingNormal = 2u;    // xyz shading normal (normal-mapped, facing the camera side), w roughness
RT_CONST uint kGBufferBindingGeoNormal = 3u; // xyz geometric normal (same side as shading normal), w metalness
RT_CONST uint kGBufferBindingAlbedo = 4u;    // rgb base colour (linear), a coverage alpha
RT_CONST uint kGBufferBindingMotion = 5u;    // xy previous pixel position - current pixel position (pixels), z hit instance (-1 none), w primitive id
RT_CONST uint kGBufferBindingEmission = 6u;  // rgb emitted radiance toward the camera (on a miss: the environment), a material index + 1 (0 = no surface)
RT_CONST uint kGBufferBindingColor = 7u;     // rgb preview shading (until the lighting pass lands)
RT_CONST uint kGBufferTargetCount = 7u;

// Ray payload locations.
RT_CONST int kPayloadPrimary = 0;

struct FrameConstants {
  CameraData camera;
  CameraData prevCamera;  // last frame's camera (motion vectors)
  vec2 resolution;        // pixels
  vec2 jitter;            // sub-pixel offset of this frame's primary rays, in [-0.5, 0.5)
  uint frameIndex;
  vec3 environment;       // Scene::environment: the radiance primary rays that miss see
};

// What the closest-hit shader hands back to the raygen shader (a visibility record).
struct PrimaryPayload {
  float hitT;         // < 0: miss
  uint instanceId;    // gl_InstanceID
  uint geometryIndex; // gl_GeometryIndexEXT
  uint primitiveId;   // gl_PrimitiveID
  vec2 barycentrics;  // (b1, b2); b0 = 1 - b1 - b2
  uint frontFacing;   // 1 when the ray hit the front face (glTF winding, determinant applied)
  uint pad;
};

RT_END_NAMESPACE
#endif
