// SceneBuiltin.*: the generated scenes (builtin:default, many-lights, plane, small-lights) have
// what their documentation promises: light counts, material sweeps, motion, texture, geometry,
// lights near occluders.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <vector>

#include "core/error.h"
#include "scene/geometry.h"
#include "scene/loader.h"

namespace restir::scene {
namespace {

// Every triangle's winding agrees with its vertex normals (front face = normal side).
void expectWindingMatchesNormals(const Scene& scene) {
  for (const Mesh& mesh : scene.meshes) {
    for (const Primitive& primitive : mesh.primitives) {
      for (size_t t = 0; t < primitive.triangleCount(); ++t) {
        const Vertex& a = primitive.vertices[primitive.indices[3 * t]];
        const Vertex& b = primitive.vertices[primitive.indices[3 * t + 1]];
        const Vertex& c = primitive.vertices[primitive.indices[3 * t + 2]];
        const glm::vec3 face = glm::cross(b.position - a.position, c.position - a.position);
        ASSERT_GT(glm::dot(face, a.normal + b.normal + c.normal), 0.0f) << mesh.name << " triangle " << t;
      }
    }
  }
}

// Distance from p to the triangle abc (Ericson, Real-Time Collision Detection, 5.1.5: the
// closest point by Voronoi region).
float pointTriangleDistance(const glm::vec3& p, const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  const glm::vec3 ab = b - a, ac = c - a, ap = p - a;
  const float d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
  if (d1 <= 0.0f && d2 <= 0.0f) return glm::distance(p, a);
  const glm::vec3 bp = p - b;
  const float d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
  if (d3 >= 0.0f && d4 <= d3) return glm::distance(p, b);
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f) return glm::distance(p, a + ab * (d1 / (d1 - d3)));
  const glm::vec3 cp = p - c;
  const float d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
  if (d6 >= 0.0f && d5 <= d6) return glm::distance(p, c);
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f) return glm::distance(p, a + ac * (d2 / (d2 - d6)));
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0.0f && (d4 - d3) >= 0.0f && (d5 - d6) >= 0.0f)
    return glm::distance(p, b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))));
  const float denom = 1.0f / (va + vb + vc);
  return glm::distance(p, a + ab * (vb * denom) + ac * (vc * denom));
}

TEST(SceneBuiltin, NamesIncludeTheDocumentedScenes) {
  const std::vector<std::string> names = builtinSceneNames();
  for (const char* name : {"default", "many-lights", "plane", "small-lights"})
    EXPECT_NE(std::find(names.begin(), names.end(), name), names.end()) << name;
  for (const std::string& name : names) EXPECT_NO_THROW(loadScene("builtin:" + name)) << name;
}

TEST(SceneBuiltin, DefaultRoomHasManyLightsMaterialSweepMotionAndTexturedFloor) {
  const Scene scene = loadScene("builtin:default");
  EXPECT_GE(scene.emissiveTriangles.size() + scene.punctualLights.size(), 1000u);
  EXPECT_GE(scene.punctualLights.size(), 100u);
  EXPECT_GE(scene.emissiveTriangles.size(), 900u);
  EXPECT_LT(scene.triangleCount(), 200000u);
  // Many hues among the emitters.
  std::vector<glm::vec3> colours;
  for (const EmissiveTriangle& triangle : scene.emissiveTriangles) {
    const glm::vec3 c = triangle.emission / std::max({triangle.emission.r, triangle.emission.g, triangle.emission.b});
    if (std::none_of(colours.begin(), colours.end(), [&](const glm::vec3& o) { return glm::distance(o, c) < 1e-3f; }))
      colours.push_back(c);
  }
  EXPECT_GE(colours.size(), 20u);
  // Roughness and metalness both span [0, 1].
  float minRough = 1, maxRough = 0, minMetal = 1, maxMetal = 0;
  for (const Material& m : scene.materials) {
    if (glm::any(glm::greaterThan(m.emissiveFactor, glm::vec3(0.0f)))) continue;
    minRough = std::min(minRough, m.roughnessFactor);
    maxRough = std::max(maxRough, m.roughnessFactor);
    minMetal = std::min(minMetal, m.metallicFactor);
    maxMetal = std::max(maxMetal, m.metallicFactor);
  }
  EXPECT_LE(minRough, 0.05f);
  EXPECT_GE(maxRough, 0.95f);
  EXPECT_LE(minMetal, 0.05f);
  EXPECT_GE(maxMetal, 0.95f);
  // At least one moving instance, and it really moves.
  const auto moving = std::find_if(scene.instances.begin(), scene.instances.end(),
                                   [](const Instance& i) { return i.motion.type != InstanceMotion::Type::None; });
  ASSERT_NE(moving, scene.instances.end());
  EXPECT_GT(glm::distance(glm::vec3(instanceTransformAt(*moving, 10.0f)[3]), glm::vec3(moving->worldFromObject[3])), 0.1f);
  // The floor is textured with an sRGB repeat-sampled texture made in code.
  bool texturedFloor = false;
  for (const Material& m : scene.materials) {
    if (m.baseColorTexture < 0) continue;
    const Texture& texture = scene.textures.at(size_t(m.baseColorTexture));
    texturedFloor = texture.srgb && texture.width > 0 && texture.rgba8.size() == size_t(texture.width) * texture.height * 4 &&
                    scene.samplers.at(texture.sampler).wrapS == Sampler::Wrap::Repeat;
  }
  EXPECT_TRUE(texturedFloor);
  ASSERT_EQ(scene.cameras.size(), 1u);
  EXPECT_NEAR(glm::dot(scene.cameras[0].forward, scene.cameras[0].up), 0.0f, 1e-5f);
  expectWindingMatchesNormals(scene);
  // The room's surfaces and the light panels face the inside of the room.
  const glm::vec3 roomCentre(0.0f, 2.0f, 0.0f);
  for (const Instance& instance : scene.instances) {
    const Mesh& mesh = scene.meshes[instance.mesh];
    if (mesh.name != "room" && mesh.name != "light panels") continue;
    for (const Primitive& primitive : mesh.primitives)
      for (const Vertex& v : primitive.vertices) EXPECT_GT(glm::dot(v.normal, roomCentre - v.position), 0.0f) << mesh.name;
  }
  // Everything is inside the room.
  const Bounds bounds = scene.bounds();
  EXPECT_GE(bounds.min.y, -1e-4f);
  EXPECT_LE(bounds.max.y, 4.0f + 1e-4f);
}

TEST(SceneBuiltin, ManyLightsHasExactlyNEmissiveTriangles) {
  LoadOptions options;
  options.builtinLights = 1000;
  const Scene scene = loadScene("builtin:many-lights", options);
  EXPECT_EQ(scene.emissiveTriangles.size(), 1000u);
  EXPECT_GT(scene.triangleCount(), 1000u);  // ground and occluders as well
  for (const EmissiveTriangle& triangle : scene.emissiveTriangles) {
    EXPECT_GT(triangle.area(), 0.0f);
    EXPECT_TRUE(triangle.doubleSided);
  }
  // Deterministic.
  const Scene again = loadScene("builtin:many-lights", options);
  EXPECT_EQ(again.emissiveTriangles[500].p0, scene.emissiveTriangles[500].p0);
  EXPECT_EQ(loadScene("builtin:many-lights").emissiveTriangles.size(), 100000u);  // the default N
  expectWindingMatchesNormals(scene);
}

TEST(SceneBuiltin, ManyLightsBuildsThePapersLargestScene) {
  // 3.4 million emissive triangles, as in the ReSTIR paper's largest scene. How long it takes
  // is measured by bench/cpu_bench.cpp (docs/performance.md), not asserted here.
  LoadOptions options;
  options.builtinLights = 3400000;
  const Scene scene = loadScene("builtin:many-lights", options);
  ASSERT_EQ(scene.emissiveTriangles.size(), 3400000u);
  size_t degenerate = 0;
  for (const EmissiveTriangle& triangle : scene.emissiveTriangles) degenerate += triangle.area() > 0.0f ? 0 : 1;
  EXPECT_EQ(degenerate, 0u);
  EXPECT_TRUE(scene.bounds().valid());
}

TEST(SceneBuiltin, PlaneMatchesItsDocumentedGeometry) {
  const Scene scene = loadScene("builtin:plane");
  ASSERT_EQ(scene.instances.size(), 1u);
  ASSERT_EQ(scene.triangleCount(), 2u);
  const Primitive& primitive = scene.meshes[scene.instances[0].mesh].primitives.at(0);
  for (const Vertex& v : primitive.vertices) {
    const glm::vec3 world = glm::vec3(scene.instances[0].worldFromObject * glm::vec4(v.position, 1.0f));
    EXPECT_EQ(world.z, 0.0f);
    EXPECT_EQ(std::abs(world.x), 5.0f);
    EXPECT_EQ(std::abs(world.y), 5.0f);
    EXPECT_EQ(v.normal, glm::vec3(0, 0, 1));
    EXPECT_EQ(v.tangent, glm::vec4(1, 0, 0, 1));
    EXPECT_EQ(v.uv, glm::vec2((world.x + 5.0f) / 10.0f, (5.0f - world.y) / 10.0f));  // (0,0) top-left
  }
  expectWindingMatchesNormals(scene);
  const Bounds bounds = scene.bounds();
  EXPECT_EQ(bounds.min, glm::vec3(-5, -5, 0));
  EXPECT_EQ(bounds.max, glm::vec3(5, 5, 0));
  const Material& material = scene.materials.at(primitive.material);
  EXPECT_EQ(material.baseColorFactor, glm::vec4(0.25f, 0.5f, 0.75f, 1.0f));
  EXPECT_EQ(material.roughnessFactor, 0.5f);
  EXPECT_EQ(material.metallicFactor, 0.0f);
  EXPECT_EQ(material.doubleSided, 0u);
  EXPECT_EQ(material.baseColorTexture, shared::kNoTexture);
  EXPECT_TRUE(scene.emissiveTriangles.empty());
  ASSERT_EQ(scene.cameras.size(), 1u);
  EXPECT_EQ(scene.cameras[0].position, glm::vec3(0, 0, 5));
  EXPECT_EQ(scene.cameras[0].forward, glm::vec3(0, 0, -1));
  EXPECT_EQ(scene.cameras[0].up, glm::vec3(0, 1, 0));
  EXPECT_NEAR(scene.cameras[0].yfov, glm::radians(45.0f), 1e-6f);
}

TEST(SceneBuiltin, HelpersMakeClosedOutwardFacingShapes) {
  Primitive sphere;
  appendUvSphere(sphere, glm::vec3(1, 2, 3), 2.0f, 16, 8);
  Primitive box;
  appendBox(box, glm::vec3(0.0f), glm::vec3(1, 2, 3));
  for (const Primitive* primitive : {&sphere, &box}) {
    // Divergence theorem: the signed volume is positive for outward-facing triangles.
    float volume = 0.0f;
    for (size_t t = 0; t < primitive->triangleCount(); ++t) {
      const glm::vec3 a = primitive->vertices[primitive->indices[3 * t]].position;
      const glm::vec3 b = primitive->vertices[primitive->indices[3 * t + 1]].position;
      const glm::vec3 c = primitive->vertices[primitive->indices[3 * t + 2]].position;
      volume += glm::dot(a, glm::cross(b, c)) / 6.0f;
    }
    EXPECT_GT(volume, 0.0f);
  }
  EXPECT_NEAR(sphere.vertices[20].position.x - 1.0f, 2.0f * sphere.vertices[20].normal.x, 1e-5f);
  EXPECT_EQ(box.triangleCount(), 12u);
  EXPECT_EQ(hsvToRgb(0.0f, 1.0f, 1.0f), glm::vec3(1, 0, 0));
  EXPECT_EQ(hsvToRgb(1.0f / 3.0f, 1.0f, 1.0f), glm::vec3(0, 1, 0));
}


TEST(SceneBuiltin, PointTriangleDistanceMatchesHandValues) {
  const glm::vec3 a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
  EXPECT_NEAR(pointTriangleDistance({0.5f, 0.5f, 3.0f}, a, b, c), 3.0f, 1e-6f);   // above the face
  EXPECT_NEAR(pointTriangleDistance({-1.0f, -1.0f, 0.0f}, a, b, c), std::sqrt(2.0f), 1e-6f);  // corner a
  EXPECT_NEAR(pointTriangleDistance({1.0f, -2.0f, 0.0f}, a, b, c), 2.0f, 1e-6f);  // edge ab
  EXPECT_NEAR(pointTriangleDistance({2.0f, 2.0f, 0.0f}, a, b, c), std::sqrt(2.0f), 1e-6f);  // edge bc
  EXPECT_NEAR(pointTriangleDistance({4.0f, 0.0f, 0.0f}, a, b, c), 2.0f, 1e-6f);   // corner b
}

TEST(SceneBuiltin, SmallLightsHasSmallLightsNearOccludersAndGlossySurfaces) {
  const Scene scene = loadScene("builtin:small-lights");
  // 2,840 quads: 5,680 emissive triangles, no punctual lights; small (6 cm squares).
  ASSERT_EQ(scene.emissiveTriangles.size(), 5680u);
  EXPECT_TRUE(scene.punctualLights.empty());
  size_t doubleSided = 0;
  std::vector<glm::vec3> colours;
  for (const EmissiveTriangle& triangle : scene.emissiveTriangles) {
    EXPECT_NEAR(triangle.area(), 0.5f * 0.06f * 0.06f, 1e-6f);
    doubleSided += triangle.doubleSided ? 1 : 0;
    const glm::vec3 c = triangle.emission / std::max({triangle.emission.r, triangle.emission.g, triangle.emission.b});
    if (std::none_of(colours.begin(), colours.end(), [&](const glm::vec3& o) { return glm::distance(o, c) < 1e-3f; }))
      colours.push_back(c);
  }
  EXPECT_EQ(doubleSided, 2u * 1800u);  // the hanging lights
  EXPECT_EQ(colours.size(), 9u);       // warm white and 8 hues
  // The floor is glossy metal; walls and ceiling rough dielectrics; pillars and boxes have both.
  const auto meshMaterials = [&](const std::string& name) {
    std::vector<Material> materials;
    for (const Mesh& mesh : scene.meshes)
      if (mesh.name == name)
        for (const Primitive& primitive : mesh.primitives) materials.push_back(scene.materials[primitive.material]);
    return materials;
  };
  const auto glossyMetal = [](const Material& m) { return m.metallicFactor == 1.0f && m.roughnessFactor <= 0.3f; };
  const auto roughDielectric = [](const Material& m) { return m.metallicFactor == 0.0f && m.roughnessFactor >= 0.6f; };
  ASSERT_EQ(meshMaterials("floor").size(), 1u);
  EXPECT_TRUE(glossyMetal(meshMaterials("floor")[0]));
  for (const char* name : {"walls", "ceiling"}) {
    ASSERT_FALSE(meshMaterials(name).empty()) << name;
    for (const Material& m : meshMaterials(name)) EXPECT_TRUE(roughDielectric(m)) << name;
  }
  for (const char* name : {"pillars", "boxes"}) {
    const std::vector<Material> m = meshMaterials(name);
    EXPECT_TRUE(std::any_of(m.begin(), m.end(), glossyMetal)) << name;
    EXPECT_TRUE(std::any_of(m.begin(), m.end(), roughDielectric)) << name;
  }
  // Every light triangle's centroid is at least 1.5 cm from every other surface (no light touches
  // or cuts one) and within 0.6 m of a pillar, box or wall, plus 3 cm: a centroid lies up to
  // 2.8 cm from the centre of its 6 cm quad.
  struct Triangle {
    glm::vec3 a, b, c;
    bool occluder;  // pillar, box or wall (not floor or ceiling)
  };
  std::vector<Triangle> surfaces;
  for (const Instance& instance : scene.instances) {
    const Mesh& mesh = scene.meshes[instance.mesh];
    if (mesh.name == "small lights") continue;
    ASSERT_EQ(instance.worldFromObject, glm::mat4(1.0f));
    const bool occluder = mesh.name != "floor" && mesh.name != "ceiling";
    for (const Primitive& primitive : mesh.primitives) {
      EXPECT_EQ(scene.materials[primitive.material].emissiveFactor, glm::vec3(0.0f)) << mesh.name;
      for (size_t t = 0; t < primitive.triangleCount(); ++t) {
        surfaces.push_back({primitive.vertices[primitive.indices[3 * t]].position,
                            primitive.vertices[primitive.indices[3 * t + 1]].position,
                            primitive.vertices[primitive.indices[3 * t + 2]].position, occluder});
      }
    }
  }
  size_t near = 0, clear = 0;
  for (const EmissiveTriangle& light : scene.emissiveTriangles) {
    const glm::vec3 centre = (light.p0 + light.p1 + light.p2) / 3.0f;
    float nearestSurface = std::numeric_limits<float>::max(), nearestOccluder = nearestSurface;
    for (const Triangle& s : surfaces) {
      const float d = pointTriangleDistance(centre, s.a, s.b, s.c);
      nearestSurface = std::min(nearestSurface, d);
      if (s.occluder) nearestOccluder = std::min(nearestOccluder, d);
    }
    near += nearestOccluder <= 0.6f + 0.03f ? 1 : 0;
    clear += nearestSurface >= 0.015f ? 1 : 0;
  }
  EXPECT_EQ(near, scene.emissiveTriangles.size());
  EXPECT_EQ(clear, scene.emissiveTriangles.size());
  // Everything is inside the closed hall, and the camera too.
  const Bounds bounds = scene.bounds();
  EXPECT_EQ(bounds.min, glm::vec3(-8, 0, -8));
  EXPECT_EQ(bounds.max, glm::vec3(8, 5, 6));
  ASSERT_EQ(scene.cameras.size(), 1u);
  EXPECT_TRUE(glm::all(glm::greaterThan(scene.cameras[0].position, bounds.min)));
  EXPECT_TRUE(glm::all(glm::lessThan(scene.cameras[0].position, bounds.max)));
  expectWindingMatchesNormals(scene);
  // Deterministic.
  EXPECT_EQ(loadScene("builtin:small-lights").emissiveTriangles[4000].p1, scene.emissiveTriangles[4000].p1);
}

TEST(SceneBuiltin, UnknownNameIsAnError) {
  try {
    makeBuiltinScene("nope");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("builtin:nope"), std::string::npos);
  }
}

}  // namespace
}  // namespace restir::scene
