// G-buffer of analytic scenes: exact depth, position, normals and material values; facing rules
// (single/double-sided, mirrored instances); alpha MASK; UV orientation; normal mapping.
#include <cmath>

#include "gpu_test_util.h"
#include "shared/gbuffer_pack.h"

namespace restir::test {
namespace {

using render::GBufferTarget;

constexpr uint32_t kW = 64, kH = 48;
const glm::dvec2 kRes(kW, kH);

render::FrameInput still(const scene::Camera& c) {
  render::FrameInput in;
  in.camera = c;
  in.prevCamera = c;
  return in;
}

struct Frame {
  ImageF position, normal, geoNormal, albedo, motion, emission;
};

Frame renderFrame(vk::Context& ctx, const scene::Scene& s, const render::FrameInput& input) {
  render::RendererSettings settings;
  settings.width = kW;
  settings.height = kH;
  render::Renderer r(ctx, s, settings);
  r.render(input);
  return {r.readbackTarget(GBufferTarget::Position), r.readbackTarget(GBufferTarget::Normal),
          r.readbackTarget(GBufferTarget::GeoNormal), r.readbackTarget(GBufferTarget::Albedo),
          r.readbackTarget(GBufferTarget::Motion), r.readbackTarget(GBufferTarget::Emission)};
}

class GBuffer : public GpuTest {};

// A plane z = 0 seen head-on from z = 5: depth is exactly 5 everywhere, the position is the
// ray-plane intersection, normals are +Z, and material values are the factors.
TEST_F(GBuffer, PlaneAtKnownDistanceHeadOn) {
  TestScene t;
  const glm::vec4 base(0.25f, 0.5f, 0.75f, 1.0f);
  t.addQuad({0, 0, 0}, {50, 0, 0}, {0, -50, 0}, makeMaterial(base, 0.3f, 0.7f));
  const scene::Camera cam = lookAt({0, 0, 5}, {0, 0, 0}, glm::radians(45.0f));
  Frame f = renderFrame(ctx(), t.scene, still(cam));
  DCamera dc(cam, kW, kH);
  for (uint32_t y = 0; y < kH; ++y) {
    for (uint32_t x = 0; x < kW; ++x) {
      glm::dvec3 hit;
      ASSERT_TRUE(intersectPlane(dc.position, dc.ray({x + 0.5, y + 0.5}, kRes), {0, 0, 1}, 0.0, hit));
      const float* p = f.position.at(x, y);
      ASSERT_NEAR(p[3], 5.0, 5.0 * 1e-4) << x << "," << y;
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(p[c], hit[c], 5.0 * 1e-4) << x << "," << y << " c" << c;
      const float* n = f.normal.at(x, y);
      const float* g = f.geoNormal.at(x, y);
      EXPECT_NEAR(n[0], 0.0, 1e-6);
      EXPECT_NEAR(n[1], 0.0, 1e-6);
      EXPECT_NEAR(n[2], 1.0, 1e-6);
      EXPECT_NEAR(g[0], 0.0, 1e-6);
      EXPECT_NEAR(g[1], 0.0, 1e-6);
      EXPECT_NEAR(g[2], 1.0, 1e-6);
      // Material values exactly as the packed G-buffer keeps them (shared/gbuffer_pack.h:
      // roughness and metalness unorm16, base colour sqrt-encoded 11/11/10 bits, alpha unorm8).
      const shared::uvec4 packed = shared::gbufferPackSurface(1.0f, {0, 0, 1}, {0, 0, 1}, 0.3f, 0.7f);
      EXPECT_FLOAT_EQ(n[3], shared::gbufferSurfaceRoughness(packed));
      EXPECT_FLOAT_EQ(g[3], shared::gbufferSurfaceMetalness(packed));
      EXPECT_NEAR(n[3], 0.3f, 0.5f / 65535.0f);
      EXPECT_NEAR(g[3], 0.7f, 0.5f / 65535.0f);
      const float* a = f.albedo.at(x, y);
      const shared::uvec2 material = shared::gbufferPackMaterial({base.x, base.y, base.z}, base.w, 0u);
      const shared::vec3 kept = shared::gbufferMaterialBaseColor(material);
      for (int c = 0; c < 3; ++c) {
        EXPECT_FLOAT_EQ(a[c], kept[c]);
        EXPECT_NEAR(a[c], base[c], 1e-3f);
      }
      EXPECT_FLOAT_EQ(a[3], base[3]);
      EXPECT_FLOAT_EQ(f.emission.at(x, y)[3], 1.0f);  // material 0 + 1
    }
  }
}

// The same plane from an oblique camera: depth varies across the image and must still equal
// the analytic distance along the view direction to 1e-4 relative.
TEST_F(GBuffer, PlaneAtKnownDistanceOblique) {
  TestScene t;
  t.addQuad({0, 0, 0}, {100, 0, 0}, {0, -100, 0}, makeMaterial({1, 1, 1, 1}, 1.0f, 0.0f));
  const scene::Camera cam = lookAt({1.0f, 2.0f, 3.0f}, {0.5f, -0.3f, 0.0f}, glm::radians(50.0f));
  Frame f = renderFrame(ctx(), t.scene, still(cam));
  DCamera dc(cam, kW, kH);
  double minDepth = 1e30, maxDepth = 0;
  for (uint32_t y = 0; y < kH; ++y) {
    for (uint32_t x = 0; x < kW; ++x) {
      glm::dvec3 hit;
      if (!intersectPlane(dc.position, dc.ray({x + 0.5, y + 0.5}, kRes), {0, 0, 1}, 0.0, hit)) continue;
      const double depth = glm::dot(hit - dc.position, dc.forward);
      const float* p = f.position.at(x, y);
      ASSERT_NEAR(p[3], depth, depth * 1e-4) << x << "," << y;
      for (int c = 0; c < 3; ++c) {
        ASSERT_NEAR(p[c], hit[c], glm::length(hit - dc.position) * 1e-4) << x << "," << y;
      }
      minDepth = std::min(minDepth, depth);
      maxDepth = std::max(maxDepth, depth);
    }
  }
  EXPECT_GT(maxDepth / minDepth, 1.2);  // the test really covers varying depth
}

// Single-sided back faces are culled, double-sided back faces shade their back, and a mirrored
// instance (negative determinant) keeps its visible side (glTF: the winding flips with it).
TEST_F(GBuffer, FacingRules) {
  const scene::Camera cam = lookAt({0, 0, 5}, {0, 0, 0}, glm::radians(45.0f));
  auto centre = [](const Frame& f) { return f.position.at(kW / 2, kH / 2); };
  {
    TestScene t;  // faces -Z, away from the camera
    t.addQuad({0, 0, 0}, {-50, 0, 0}, {0, -50, 0}, makeMaterial({1, 1, 1, 1}, 1, 0));
    Frame f = renderFrame(ctx(), t.scene, still(cam));
    EXPECT_EQ(centre(f)[3], 0.0f) << "single-sided back face must be culled";
  }
  {
    TestScene t;
    scene::Material m = makeMaterial({1, 1, 1, 1}, 1, 0);
    m.doubleSided = 1;
    t.addQuad({0, 0, 0}, {-50, 0, 0}, {0, -50, 0}, m);
    Frame f = renderFrame(ctx(), t.scene, still(cam));
    EXPECT_NEAR(centre(f)[3], 5.0f, 5e-4f) << "double-sided back face must be hit";
    EXPECT_NEAR(f.normal.at(kW / 2, kH / 2)[2], 1.0f, 1e-6f) << "shading normal faces the camera";
    EXPECT_NEAR(f.geoNormal.at(kW / 2, kH / 2)[2], 1.0f, 1e-6f);
  }
  {
    TestScene t;  // faces +Z, mirrored in x: still faces the camera
    glm::mat4 mirror(1.0f);
    mirror[0][0] = -1.0f;
    t.addQuad({0, 0, 0}, {50, 0, 0}, {0, -50, 0}, makeMaterial({1, 1, 1, 1}, 1, 0), mirror);
    Frame f = renderFrame(ctx(), t.scene, still(cam));
    EXPECT_NEAR(centre(f)[3], 5.0f, 5e-4f) << "mirrored single-sided front face must be visible";
    EXPECT_NEAR(f.geoNormal.at(kW / 2, kH / 2)[2], 1.0f, 1e-6f);
  }
}

scene::Texture makeTexture(uint32_t w, uint32_t h, std::vector<uint8_t> rgba, bool srgb, uint32_t sampler) {
  scene::Texture tex;
  tex.name = "test";
  tex.width = w;
  tex.height = h;
  tex.rgba8 = std::move(rgba);
  tex.srgb = srgb;
  tex.sampler = sampler;
  return tex;
}

scene::Sampler nearestClamp() {
  scene::Sampler s;
  s.magFilter = s.minFilter = scene::Sampler::Filter::Nearest;
  s.wrapS = s.wrapT = scene::Sampler::Wrap::ClampToEdge;
  return s;
}

// glTF UV (0,0) is the top-left of the image: a 2x2 texture on a quad whose uv origin is at its
// top-left corner on screen must show its first row at the top.
TEST_F(GBuffer, TextureCoordinateOrientation) {
  TestScene t;
  t.scene.samplers.push_back(nearestClamp());
  t.scene.textures.push_back(makeTexture(2, 2, {255, 0, 0, 255, 0, 255, 0, 255,  // row 0: red, green
                                                0, 0, 255, 255, 255, 255, 255, 255},  // row 1: blue, white
                                         true, 0));
  scene::Material m = makeMaterial({1, 1, 1, 1}, 1, 0);
  m.baseColorTexture = 0;
  // u to the right (+X), v downward (-Y) on screen: uv (0,0) at the top-left corner.
  t.addQuad({0, 0, 0}, {1, 0, 0}, {0, -1, 0}, m);
  const scene::Camera cam = lookAt({0, 0, 5}, {0, 0, 0}, glm::radians(45.0f));
  Frame f = renderFrame(ctx(), t.scene, still(cam));
  DCamera dc(cam, kW, kH);
  auto at = [&](double wx, double wy) {
    glm::dvec2 px = dc.project({wx, wy, 0.0}, kRes);
    return f.albedo.at(uint32_t(px.x), uint32_t(px.y));
  };
  const float* tl = at(-0.5, 0.5);
  const float* tr = at(0.5, 0.5);
  const float* bl = at(-0.5, -0.5);
  const float* br = at(0.5, -0.5);
  EXPECT_FLOAT_EQ(tl[0], 1.0f); EXPECT_FLOAT_EQ(tl[1], 0.0f); EXPECT_FLOAT_EQ(tl[2], 0.0f);
  EXPECT_FLOAT_EQ(tr[0], 0.0f); EXPECT_FLOAT_EQ(tr[1], 1.0f); EXPECT_FLOAT_EQ(tr[2], 0.0f);
  EXPECT_FLOAT_EQ(bl[0], 0.0f); EXPECT_FLOAT_EQ(bl[1], 0.0f); EXPECT_FLOAT_EQ(bl[2], 1.0f);
  EXPECT_FLOAT_EQ(br[0], 1.0f); EXPECT_FLOAT_EQ(br[1], 1.0f); EXPECT_FLOAT_EQ(br[2], 1.0f);
}

// alphaMode MASK: texels below alphaCutoff are cut out by the any-hit shader and the quad
// behind shows through; texels at or above it are kept.
TEST_F(GBuffer, AlphaMaskCutoff) {
  TestScene t;
  t.scene.samplers.push_back(nearestClamp());
  // Four texels across u with alpha 0.1, 0.4, 0.6, 0.9.
  t.scene.textures.push_back(makeTexture(4, 1, {255, 0, 0, 26, 255, 0, 0, 102, 255, 0, 0, 153, 255, 0, 0, 230},
                                         true, 0));
  scene::Material front = makeMaterial({1, 1, 1, 1}, 1, 0);
  front.baseColorTexture = 0;
  front.alphaMode = shared::kAlphaMask;
  front.alphaCutoff = 0.5f;
  t.addQuad({0, 0, 0}, {1, 0, 0}, {0, -1, 0}, front);                                // material 0
  t.addQuad({0, 0, -1}, {50, 0, 0}, {0, -50, 0}, makeMaterial({0, 1, 0, 1}, 1, 0));  // material 1, behind
  const scene::Camera cam = lookAt({0, 0, 5}, {0, 0, 0}, glm::radians(45.0f));
  Frame f = renderFrame(ctx(), t.scene, still(cam));
  DCamera dc(cam, kW, kH);
  int kept = 0, cut = 0;
  for (uint32_t y = 0; y < kH; ++y) {
    for (uint32_t x = 0; x < kW; ++x) {
      glm::dvec3 hit(0.0);
      if (!intersectPlane(dc.position, dc.ray({x + 0.5, y + 0.5}, kRes), {0, 0, 1}, 0.0, hit)) continue;
      if (std::abs(hit.x) > 0.95 || std::abs(hit.y) > 0.95) continue;
      const double u = (hit.x + 1.0) / 2.0;
      if (std::abs(u - 0.5) < 0.02) continue;  // texel boundary
      const float material = f.emission.at(x, y)[3] - 1.0f;
      if (u < 0.5) {
        EXPECT_EQ(material, 1.0f) << "alpha < cutoff must be cut at " << x << "," << y;
        ++cut;
      } else {
        EXPECT_EQ(material, 0.0f) << "alpha >= cutoff must be kept at " << x << "," << y;
        EXPECT_GE(f.albedo.at(x, y)[3], 0.5f);
        ++kept;
      }
    }
  }
  EXPECT_GT(kept, 50);
  EXPECT_GT(cut, 50);
}

// A constant tangent-space normal map tilts the shading normal by the tangent frame:
// n = normalize(T tx + B ty + N tz), B = w cross(N, T). glTF's normal-map +Y is image "up",
// i.e. towards decreasing v.
TEST_F(GBuffer, NormalMapTiltsShadingNormal) {
  TestScene t;
  t.scene.samplers.push_back(nearestClamp());
  t.scene.textures.push_back(makeTexture(1, 1, {204, 64, 230, 255}, false, 0));
  scene::Material m = makeMaterial({1, 1, 1, 1}, 1, 0);
  m.normalTexture = 0;
  m.normalScale = 1.0f;
  t.addQuad({0, 0, 0}, {50, 0, 0}, {0, -50, 0}, m);  // T = +X, v grows along -Y, so B = +Y
  const scene::Camera cam = lookAt({0, 0, 5}, {0, 0, 0}, glm::radians(45.0f));
  Frame f = renderFrame(ctx(), t.scene, still(cam));
  const glm::dvec3 tn(204 / 255.0 * 2 - 1, 64 / 255.0 * 2 - 1, 230 / 255.0 * 2 - 1);
  const glm::dvec3 expected = glm::normalize(glm::dvec3(1, 0, 0) * tn.x + glm::dvec3(0, 1, 0) * tn.y +
                                             glm::dvec3(0, 0, 1) * tn.z);
  const float* n = f.normal.at(kW / 2, kH / 2);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(n[c], expected[c], 2e-3) << "component " << c;
  const float* g = f.geoNormal.at(kW / 2, kH / 2);
  EXPECT_NEAR(g[2], 1.0f, 1e-6f) << "the geometric normal ignores the normal map";
}

}  // namespace
}  // namespace restir::test

namespace restir::test {
namespace {

// One mesh with several primitives (BLAS geometries): each is hit and shaded with its own
// material.
TEST_F(GBuffer, MultiPrimitiveMeshHitsEveryGeometry) {
  TestScene t;
  scene::Mesh mesh;
  mesh.name = "multi";
  const glm::vec3 centres[3] = {{-1.2f, 0, 0}, {0, 0, 0}, {1.2f, 0, 0}};
  for (int i = 0; i < 3; ++i) {
    scene::Primitive prim;
    scene::appendQuad(prim, centres[i], {0.5f, 0, 0}, {0, -0.5f, 0});
    prim.material = uint32_t(t.scene.materials.size());
    t.scene.materials.push_back(makeMaterial({0.2f * float(i + 1), 0, 0, 1}, 1, 0));
    mesh.primitives.push_back(std::move(prim));
  }
  t.scene.meshes.push_back(std::move(mesh));
  scene::Instance inst;
  inst.mesh = 0;
  t.scene.instances.push_back(inst);
  const scene::Camera cam = lookAt({0, 0, 4}, {0, 0, 0}, glm::radians(60.0f));
  Frame f = renderFrame(ctx(), t.scene, still(cam));
  DCamera dc(cam, kW, kH);
  for (int i = 0; i < 3; ++i) {
    glm::dvec2 px = dc.project(glm::dvec3(centres[i]), kRes);
    const float* a = f.albedo.at(uint32_t(px.x), uint32_t(px.y));
    // The base colour as the packed G-buffer keeps it (shared/gbuffer_pack.h).
    const float kept = shared::gbufferUnpackBaseColor(shared::gbufferPackBaseColor({0.2f * float(i + 1), 0, 0})).x;
    EXPECT_FLOAT_EQ(a[0], kept) << "primitive " << i;
    EXPECT_FLOAT_EQ(f.emission.at(uint32_t(px.x), uint32_t(px.y))[3], float(i + 1)) << "material of primitive " << i;
  }
}

}  // namespace
}  // namespace restir::test
