// SharedLayout.*: the C++ structs the GPU reads with scalar block layout have the sizes and
// member offsets scalar layout gives the GLSL side (every member at its own scalar alignment:
// 4 for float/int/uint and their vectors and matrices, 8 for uint64_t; no vec3 padding).
// Checked at compile time (static_assert) and reported by name at run time.
#include <gtest/gtest.h>

#include <cstddef>
#include <type_traits>

#include "app/viewer/present_io.h"
#include "passes/composite/composite_io.h"
#include "passes/denoise/denoise_io.h"
#include "passes/gbuffer/gbuffer_io.h"
#include "passes/indirect/indirect_io.h"
#include "passes/restir/restir_io.h"
#include "passes/restir_gi/restir_gi_io.h"
#include "shared/bindings.h"
#include "shared/alias_table.h"
#include "shared/camera.h"
#include "shared/environment.h"
#include "shared/light_packing.h"
#include "shared/lights.h"
#include "shared/reservoir.h"
#include "shared/scene_types.h"

namespace restir::shared {
namespace {

// glm's vector types must not carry SIMD alignment, or C++ would pad where scalar layout doesn't.
static_assert(alignof(vec3) == 4 && alignof(vec4) == 4 && alignof(mat4) == 4 && sizeof(vec3) == 12);

#define RESTIR_EXPECT_OFFSET(T, member, expected)                                  \
  static_assert(offsetof(T, member) == (expected), #T "::" #member " offset");     \
  EXPECT_EQ(offsetof(T, member), size_t(expected)) << #T "::" #member

#define RESTIR_EXPECT_SIZE(T, expected)                      \
  static_assert(std::is_standard_layout_v<T>, #T);           \
  static_assert(sizeof(T) == (expected), #T " size");        \
  EXPECT_EQ(sizeof(T), size_t(expected)) << #T

TEST(SharedLayout, VertexIs48Bytes) {
  RESTIR_EXPECT_SIZE(Vertex, 48);
  RESTIR_EXPECT_OFFSET(Vertex, position, 0);
  RESTIR_EXPECT_OFFSET(Vertex, normal, 12);
  RESTIR_EXPECT_OFFSET(Vertex, tangent, 24);
  RESTIR_EXPECT_OFFSET(Vertex, uv, 40);
}

TEST(SharedLayout, MaterialIs80Bytes) {
  RESTIR_EXPECT_SIZE(Material, 80);
  RESTIR_EXPECT_OFFSET(Material, baseColorFactor, 0);
  RESTIR_EXPECT_OFFSET(Material, emissiveFactor, 16);
  RESTIR_EXPECT_OFFSET(Material, emissiveStrength, 28);
  RESTIR_EXPECT_OFFSET(Material, metallicFactor, 32);
  RESTIR_EXPECT_OFFSET(Material, roughnessFactor, 36);
  RESTIR_EXPECT_OFFSET(Material, normalScale, 40);
  RESTIR_EXPECT_OFFSET(Material, alphaCutoff, 44);
  RESTIR_EXPECT_OFFSET(Material, baseColorTexture, 48);
  RESTIR_EXPECT_OFFSET(Material, metallicRoughnessTexture, 52);
  RESTIR_EXPECT_OFFSET(Material, normalTexture, 56);
  RESTIR_EXPECT_OFFSET(Material, emissiveTexture, 60);
  RESTIR_EXPECT_OFFSET(Material, alphaMode, 64);
  RESTIR_EXPECT_OFFSET(Material, doubleSided, 68);
  RESTIR_EXPECT_OFFSET(Material, pad0, 72);
  RESTIR_EXPECT_OFFSET(Material, pad1, 76);
}

TEST(SharedLayout, GeometryRecordIs24Bytes) {
  RESTIR_EXPECT_SIZE(GeometryRecord, 24);
  static_assert(alignof(GeometryRecord) == 8);  // uint64_t members: scalar alignment 8
  RESTIR_EXPECT_OFFSET(GeometryRecord, vertexAddress, 0);
  RESTIR_EXPECT_OFFSET(GeometryRecord, indexAddress, 8);
  RESTIR_EXPECT_OFFSET(GeometryRecord, materialIndex, 16);
  RESTIR_EXPECT_OFFSET(GeometryRecord, triangleCount, 20);
}

TEST(SharedLayout, InstanceRecordIs144Bytes) {
  RESTIR_EXPECT_SIZE(InstanceRecord, 144);
  RESTIR_EXPECT_OFFSET(InstanceRecord, worldFromObject, 0);
  RESTIR_EXPECT_OFFSET(InstanceRecord, prevWorldFromWorld, 64);
  RESTIR_EXPECT_OFFSET(InstanceRecord, firstGeometry, 128);
  RESTIR_EXPECT_OFFSET(InstanceRecord, meshIndex, 132);
  RESTIR_EXPECT_OFFSET(InstanceRecord, determinantSign, 136);
  RESTIR_EXPECT_OFFSET(InstanceRecord, pad0, 140);
}

TEST(SharedLayout, LightRecordIs112Bytes) {
  RESTIR_EXPECT_SIZE(LightRecord, 112);
  RESTIR_EXPECT_OFFSET(LightRecord, p0, 0);
  RESTIR_EXPECT_OFFSET(LightRecord, type, 12);
  RESTIR_EXPECT_OFFSET(LightRecord, p1, 16);
  RESTIR_EXPECT_OFFSET(LightRecord, cosOuter, 28);
  RESTIR_EXPECT_OFFSET(LightRecord, p2, 32);
  RESTIR_EXPECT_OFFSET(LightRecord, cosInner, 44);
  RESTIR_EXPECT_OFFSET(LightRecord, emission, 48);
  RESTIR_EXPECT_OFFSET(LightRecord, area, 60);
  RESTIR_EXPECT_OFFSET(LightRecord, uv0, 64);
  RESTIR_EXPECT_OFFSET(LightRecord, uv1, 72);
  RESTIR_EXPECT_OFFSET(LightRecord, uv2, 80);
  RESTIR_EXPECT_OFFSET(LightRecord, emissiveTexture, 88);
  RESTIR_EXPECT_OFFSET(LightRecord, doubleSided, 92);
  RESTIR_EXPECT_OFFSET(LightRecord, range, 96);
  RESTIR_EXPECT_OFFSET(LightRecord, pad0, 100);
  RESTIR_EXPECT_OFFSET(LightRecord, pad1, 104);
  RESTIR_EXPECT_OFFSET(LightRecord, pad2, 108);
}

TEST(SharedLayout, AliasEntryIs16Bytes) {
  RESTIR_EXPECT_SIZE(AliasEntry, 16);
  RESTIR_EXPECT_OFFSET(AliasEntry, threshold, 0);
  RESTIR_EXPECT_OFFSET(AliasEntry, alias, 4);
  RESTIR_EXPECT_OFFSET(AliasEntry, pdf, 8);
  RESTIR_EXPECT_OFFSET(AliasEntry, aliasPdf, 12);
}

TEST(SharedLayout, EnvironmentMapInfoIs32Bytes) {
  RESTIR_EXPECT_SIZE(EnvironmentMapInfo, 32);
  RESTIR_EXPECT_OFFSET(EnvironmentMapInfo, averageRadiance, 0);
  RESTIR_EXPECT_OFFSET(EnvironmentMapInfo, intensity, 12);
  RESTIR_EXPECT_OFFSET(EnvironmentMapInfo, width, 16);
  RESTIR_EXPECT_OFFSET(EnvironmentMapInfo, height, 20);
  RESTIR_EXPECT_OFFSET(EnvironmentMapInfo, rotationCos, 24);
  RESTIR_EXPECT_OFFSET(EnvironmentMapInfo, rotationSin, 28);
}

TEST(SharedLayout, PackedReservoirIs16Bytes) {
  RESTIR_EXPECT_SIZE(PackedReservoir, 16);
  RESTIR_EXPECT_OFFSET(PackedReservoir, lightWord, 0);
  RESTIR_EXPECT_OFFSET(PackedReservoir, uv, 4);
  RESTIR_EXPECT_OFFSET(PackedReservoir, targetWord, 8);
  RESTIR_EXPECT_OFFSET(PackedReservoir, W, 12);
}

TEST(SharedLayout, PackedGiReservoirIs32Bytes) {
  RESTIR_EXPECT_SIZE(PackedGiReservoir, 32);
  RESTIR_EXPECT_OFFSET(PackedGiReservoir, position, 0);
  RESTIR_EXPECT_OFFSET(PackedGiReservoir, targetPdf, 12);
  RESTIR_EXPECT_OFFSET(PackedGiReservoir, normal, 16);
  RESTIR_EXPECT_OFFSET(PackedGiReservoir, radianceRG, 20);
  RESTIR_EXPECT_OFFSET(PackedGiReservoir, radianceBM, 24);
  RESTIR_EXPECT_OFFSET(PackedGiReservoir, W, 28);
}

TEST(SharedLayout, CameraDataIs64Bytes) {
  RESTIR_EXPECT_SIZE(CameraData, 64);
  RESTIR_EXPECT_OFFSET(CameraData, position, 0);
  RESTIR_EXPECT_OFFSET(CameraData, tanHalfFovY, 12);
  RESTIR_EXPECT_OFFSET(CameraData, right, 16);
  RESTIR_EXPECT_OFFSET(CameraData, aspect, 28);
  RESTIR_EXPECT_OFFSET(CameraData, up, 32);
  RESTIR_EXPECT_OFFSET(CameraData, orthographic, 44);
  RESTIR_EXPECT_OFFSET(CameraData, forward, 48);
  RESTIR_EXPECT_OFFSET(CameraData, orthoHalfHeight, 60);
}

TEST(SharedLayout, FrameConstantsIs240Bytes) {
  // By hand: 2 x CameraData (64) = 128; vec2 resolution 8 -> 136; vec2 jitter 8 -> 144;
  // frameIndex 4 -> 148; vec3 environmentBackground 12 -> 160 (scalar layout: the uniform block is
  // declared scalar, so the vec3 need not start at a multiple of 16); CameraData
  // prevGBufferCamera 64 -> 224; vec2 prevGBufferJitter 8 -> 232; uint countRays 4 -> 236; uint pad 4 -> 240.
  RESTIR_EXPECT_SIZE(FrameConstants, 240);
  RESTIR_EXPECT_OFFSET(FrameConstants, camera, 0);
  RESTIR_EXPECT_OFFSET(FrameConstants, prevCamera, 64);
  RESTIR_EXPECT_OFFSET(FrameConstants, resolution, 128);
  RESTIR_EXPECT_OFFSET(FrameConstants, jitter, 136);
  RESTIR_EXPECT_OFFSET(FrameConstants, frameIndex, 144);
  RESTIR_EXPECT_OFFSET(FrameConstants, environmentBackground, 148);
  RESTIR_EXPECT_OFFSET(FrameConstants, prevGBufferCamera, 160);
  RESTIR_EXPECT_OFFSET(FrameConstants, prevGBufferJitter, 224);
  RESTIR_EXPECT_OFFSET(FrameConstants, countRays, 232);
}

TEST(SharedLayout, PrimaryPayloadIs32Bytes) {
  RESTIR_EXPECT_SIZE(PrimaryPayload, 32);
  RESTIR_EXPECT_OFFSET(PrimaryPayload, hitT, 0);
  RESTIR_EXPECT_OFFSET(PrimaryPayload, instanceId, 4);
  RESTIR_EXPECT_OFFSET(PrimaryPayload, geometryIndex, 8);
  RESTIR_EXPECT_OFFSET(PrimaryPayload, primitiveId, 12);
  RESTIR_EXPECT_OFFSET(PrimaryPayload, barycentrics, 16);
  RESTIR_EXPECT_OFFSET(PrimaryPayload, frontFacing, 24);
  RESTIR_EXPECT_OFFSET(PrimaryPayload, pad, 28);
}

// A push-constant block fits the Vulkan minimum (128 bytes) and, all of its members being 4-byte
// scalars, has no padding: its last member ends the struct and the size counts the members.
#define RESTIR_EXPECT_PUSH_CONSTANTS(T, last, members)                                                     \
  static_assert(std::is_standard_layout_v<T>, #T);                                                        \
  static_assert(sizeof(T) <= kMaxPushConstantBytes, #T " exceeds the push-constant limit");              \
  static_assert(offsetof(T, last) + 4 == sizeof(T) && sizeof(T) == 4 * (members), #T " has padding");  \
  EXPECT_LE(sizeof(T), size_t(kMaxPushConstantBytes)) << #T

TEST(SharedLayout, PushConstantBlocksFitAndArePacked) {
  RESTIR_EXPECT_PUSH_CONSTANTS(DirectLightingConstants, temporalSearch, 30);
  RESTIR_EXPECT_PUSH_CONSTANTS(PathTracingConstants, giOutputSlice, 15);
  RESTIR_EXPECT_PUSH_CONSTANTS(CompositeConstants, pad1, 8);
  RESTIR_EXPECT_PUSH_CONSTANTS(BilateralConstants, pad2, 8);
  RESTIR_EXPECT_PUSH_CONSTANTS(SvgfConstants, spatialHistory, 12);
  RESTIR_EXPECT_PUSH_CONSTANTS(PresentConstants, pad, 4);
  RESTIR_EXPECT_PUSH_CONSTANTS(RestirGiConstants, boilingFilterStrength, 19);
}

TEST(SharedLayout, PresampledLightIs64Bytes) {
  RESTIR_EXPECT_SIZE(PresampledLight, 64);
  RESTIR_EXPECT_OFFSET(PresampledLight, light, 0);
  RESTIR_EXPECT_OFFSET(PresampledLight, lightIndex, sizeof(CompactLight));
  RESTIR_EXPECT_OFFSET(PresampledLight, sourcePdf, sizeof(CompactLight) + 4);
}

TEST(SharedLayout, CompactLightIs48Bytes) {
  RESTIR_EXPECT_SIZE(CompactLight, 48);
  RESTIR_EXPECT_OFFSET(CompactLight, p0, 0);
  RESTIR_EXPECT_OFFSET(CompactLight, scalar, 12);
  RESTIR_EXPECT_OFFSET(CompactLight, p1, 16);
  RESTIR_EXPECT_OFFSET(CompactLight, emissionRG, 28);
  RESTIR_EXPECT_OFFSET(CompactLight, p2, 32);
  RESTIR_EXPECT_OFFSET(CompactLight, emissionBFlags, 44);
}

// The set numbers every pipeline uses (shared/bindings.h), and the bindless textures as the
// scene set's last binding (a variable-count binding must be last).
TEST(SharedLayout, DescriptorSetsAreNumberedInOneOrder) {
  static_assert(kSetScene == 0u && kSetGBuffer == 1u && kSetPrevGBuffer == 2u && kSetPass == 3u && kSetCount == 4u);
  static_assert(kSceneBindingTextures > kSceneBindingEmitters && kSceneBindingTextures > kSceneBindingLights);
  static_assert(kSceneBindingTextures > kSceneBindingEnvironmentMap &&
                kSceneBindingTextures > kSceneBindingEnvironmentAlias &&
                kSceneBindingTextures > kSceneBindingEnvironmentInfo);
  static_assert(kGBufferBindingColor == kGBufferBindingSurface + kGBufferTargetCount - 1u);
  EXPECT_EQ(kSetPass + 1u, kSetCount);
}

}  // namespace
}  // namespace restir::shared
