// Scene data as the GPU sees it (scalar block layout), shared by the C++ uploader and the shaders.
// Sizes are checked by static_assert in tests/unit/test_shared_layout.cpp.
#ifndef RESTIR_SCENE_TYPES_H
#define RESTIR_SCENE_TYPES_H
#include "shared_defs.h"

RT_BEGIN_NAMESPACE

// glTF alphaMode.
RT_CONST uint kAlphaOpaque = 0u;
RT_CONST uint kAlphaMask = 1u;
RT_CONST uint kAlphaBlend = 2u;  // rendered as opaque for now (the loader warns)

RT_CONST int kNoTexture = -1;

// One vertex after loading: object space, 48 bytes.
struct Vertex {
  vec3 position;  // object space, scene units (metres in glTF)
  vec3 normal;    // object space, unit length
  vec4 tangent;   // xyz object-space unit tangent, w = bitangent sign (+1 or -1)
  vec2 uv;        // TEXCOORD_0, glTF convention: (0,0) is the top-left of the image
};

// glTF metallic-roughness material, 80 bytes.
struct Material {
  vec4 baseColorFactor;        // linear RGBA; alpha is coverage
  vec3 emissiveFactor;         // linear RGB
  float emissiveStrength;      // KHR_materials_emissive_strength, 1 without it
  float metallicFactor;        // [0,1]
  float roughnessFactor;       // [0,1] perceptual roughness; GGX alpha = roughness^2
  float normalScale;           // normalTexture.scale
  float alphaCutoff;           // MASK threshold, 0.5 by default
  int baseColorTexture;        // index into the bindless texture array (sRGB), or kNoTexture
  int metallicRoughnessTexture;// linear; G = roughness, B = metalness
  int normalTexture;           // linear, tangent-space normal map
  int emissiveTexture;         // sRGB
  uint alphaMode;              // kAlphaOpaque / kAlphaMask / kAlphaBlend
  uint doubleSided;            // 0 or 1
  uint pad0;
  uint pad1;
};

// One BLAS geometry (a glTF primitive) as the shaders find it, 24 bytes.
struct GeometryRecord {
  uint64_t vertexAddress;  // device address of Vertex[]
  uint64_t indexAddress;   // device address of uint[3 * triangleCount]
  uint materialIndex;
  uint triangleCount;
};

// One TLAS instance, 144 bytes. gl_InstanceID indexes the array.
struct InstanceRecord {
  mat4 worldFromObject;
  // Last frame's placement of this frame's world points: prevWorld = prevWorldFromWorld * world
  // (prevWorldFromObject * inverse(worldFromObject), computed in double on the CPU; exactly the
  // identity for an instance that did not move). Motion vectors are rebuilt from it
  // (shared/gbuffer_pack.h gbufferMotionVector).
  mat4 prevWorldFromWorld;
  uint firstGeometry;        // GeometryRecord index of the mesh's first primitive (+ gl_GeometryIndexEXT)
  uint meshIndex;
  float determinantSign;     // sign(det(worldFromObject)): -1 flips the winding (negative scale)
  uint pad0;
};

RT_END_NAMESPACE
#endif
