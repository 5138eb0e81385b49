// The built-in scenes (no files): "default" (a lit room with a material sweep and 1,928 small
// lights), "many-lights" (N emissive triangles over a ground plane, up to millions), "plane"
// (an analytic test plane), "small-lights" (small lights among occluders over glossy
// surfaces) and "bleed" (a closed Lambertian room whose light falls on a red wall: colour
// bleeding for indirect-lighting tests). Reached through makeBuiltinScene / loadScene("builtin:NAME").
#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>
#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "core/error.h"
#include "scene/geometry.h"
#include "scene/loader.h"

namespace restir::scene {

namespace {

// Deterministic generator (splitmix64), so every run builds the same scene.
class Rng {
 public:
  explicit Rng(uint64_t seed) : m_state(seed) {}
  uint64_t nextU64() {
    uint64_t z = (m_state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  float uniform() { return static_cast<float>(nextU64() >> 40) * (1.0f / 16777216.0f); }  // [0,1)
  float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }

 private:
  uint64_t m_state;
};

Material makeMaterial(const glm::vec3& baseColor, float roughness, float metallic) {
  Material material = defaultMaterial();
  material.baseColorFactor = glm::vec4(baseColor, 1.0f);
  material.roughnessFactor = roughness;
  material.metallicFactor = metallic;
  return material;
}

Material makeEmitter(const glm::vec3& emission, bool doubleSided) {
  Material material = makeMaterial(glm::vec3(0.0f), 1.0f, 0.0f);
  material.emissiveFactor = emission;
  material.emissiveStrength = 1.0f;
  material.doubleSided = doubleSided ? 1u : 0u;
  return material;
}

uint32_t addMaterial(Scene& scene, const Material& material) {
  scene.materials.push_back(material);
  return static_cast<uint32_t>(scene.materials.size() - 1);
}

uint32_t addMesh(Scene& scene, Mesh mesh) {
  scene.meshes.push_back(std::move(mesh));
  return static_cast<uint32_t>(scene.meshes.size() - 1);
}

void addInstance(Scene& scene, const std::string& name, uint32_t mesh, const glm::mat4& worldFromObject,
                 const InstanceMotion& motion = {}) {
  Instance instance;
  instance.name = name;
  instance.mesh = mesh;
  instance.worldFromObject = worldFromObject;
  instance.motion = motion;
  scene.instances.push_back(instance);
}

Camera lookAtCamera(const std::string& name, const glm::vec3& position, const glm::vec3& target, float yfovDegrees) {
  Camera camera;
  camera.name = name;
  camera.position = position;
  camera.forward = glm::normalize(target - position);
  const glm::vec3 right = glm::normalize(glm::cross(camera.forward, glm::vec3(0, 1, 0)));
  camera.up = glm::cross(right, camera.forward);
  camera.yfov = glm::radians(yfovDegrees);
  return camera;
}

// ---- builtin:default ---------------------------------------------------------------------------
// Room: x in [-5,5], y in [0,4], z in [-5,5], open towards +z where the camera stands.
constexpr float kRoomHalfWidth = 5.0f;   // metres
constexpr float kRoomHeight = 4.0f;      // metres
constexpr uint32_t kPanelHues = 30;      // emissive panel colours (one material each)
constexpr float kPanelHalfSize = 0.06f;  // metres: panels are 12 cm squares
constexpr float kPanelRadiance = 3.0f;   // emissiveFactor value of the brightest channel
constexpr uint32_t kPointLights = 120;
constexpr uint32_t kSpotLights = 8;

Scene makeDefaultScene() {
  Scene scene;
  scene.source = "builtin:default";
  Rng rng(/* seed = */ 20240601);
  const float w = kRoomHalfWidth, h = kRoomHeight;

  // Room: one mesh, one primitive per surface material. Texture 0: the floor tiles.
  scene.samplers.push_back(Sampler{});
  scene.textures.push_back(makeCheckerTexture(256, 8, {200, 190, 170}, {60, 70, 90}));
  Material floorMaterial = makeMaterial(glm::vec3(1.0f), 0.6f, 0.0f);
  floorMaterial.baseColorTexture = 0;
  struct Wall {
    glm::vec3 center, halfU, halfV;
    float uvScale;
    Material material;
  };
  const Wall walls[] = {
      {{0, 0, 0}, {w, 0, 0}, {0, 0, w}, 5.0f, floorMaterial},                                          // floor, +Y
      {{0, h, 0}, {w, 0, 0}, {0, 0, -w}, 1.0f, makeMaterial(glm::vec3(0.8f), 0.9f, 0.0f)},             // ceiling, -Y
      {{0, h / 2, -w}, {w, 0, 0}, {0, -h / 2, 0}, 1.0f, makeMaterial(glm::vec3(0.7f), 0.8f, 0.0f)},    // back, +Z
      {{-w, h / 2, 0}, {0, 0, -w}, {0, -h / 2, 0}, 1.0f, makeMaterial({0.7f, 0.15f, 0.1f}, 0.8f, 0.0f)},  // left, +X
      {{w, h / 2, 0}, {0, 0, w}, {0, -h / 2, 0}, 1.0f, makeMaterial({0.1f, 0.6f, 0.15f}, 0.8f, 0.0f)},   // right, -X
  };
  Mesh room;
  room.name = "room";
  for (const Wall& wall : walls) {
    Primitive primitive;
    primitive.material = addMaterial(scene, wall.material);
    appendQuad(primitive, wall.center, wall.halfU, wall.halfV, wall.uvScale);
    room.primitives.push_back(std::move(primitive));
  }
  addInstance(scene, "room", addMesh(scene, std::move(room)), glm::mat4(1.0f));

  // Material sweep: 6 roughness columns x 3 metalness rows, spheres and boxes alternating.
  constexpr int kColumns = 6, kRows = 3;
  for (int row = 0; row < kRows; ++row) {
    for (int column = 0; column < kColumns; ++column) {
      const float roughness = static_cast<float>(column) / (kColumns - 1);
      const float metallic = static_cast<float>(row) / (kRows - 1);
      const glm::vec3 color = hsvToRgb(static_cast<float>(row * kColumns + column) / (kRows * kColumns), 0.6f, 0.9f);
      Mesh mesh;
      Primitive primitive;
      primitive.material = addMaterial(scene, makeMaterial(color, roughness, metallic));
      const bool sphere = (row + column) % 2 == 0;
      if (sphere) {
        appendUvSphere(primitive, glm::vec3(0.0f), 0.45f, 48, 24);
      } else {
        appendBox(primitive, glm::vec3(0.0f), glm::vec3(0.38f));
      }
      mesh.name = fmt::format("{} r{:.1f} m{:.1f}", sphere ? "sphere" : "box", roughness, metallic);
      mesh.primitives.push_back(std::move(primitive));
      const glm::vec3 position(-3.75f + 1.5f * column, sphere ? 0.45f : 0.38f, -3.5f + 1.5f * row);
      addInstance(scene, mesh.name, addMesh(scene, std::move(mesh)), glm::translate(glm::mat4(1.0f), position));
    }
  }

  // The moving object: a gold sphere orbiting the room's vertical axis, 0.02 rad per frame.
  {
    Mesh mesh;
    mesh.name = "orbiting sphere";
    Primitive primitive;
    primitive.material = addMaterial(scene, makeMaterial({1.0f, 0.78f, 0.34f}, 0.15f, 1.0f));
    appendUvSphere(primitive, glm::vec3(0.0f), 0.35f, 48, 24);
    mesh.primitives.push_back(std::move(primitive));
    InstanceMotion motion;
    motion.type = InstanceMotion::Type::Orbit;
    motion.center = glm::vec3(0.0f, 1.8f, -1.0f);
    motion.axis = glm::vec3(0, 1, 0);
    motion.radiansPerFrame = 0.02f;
    addInstance(scene, mesh.name, addMesh(scene, std::move(mesh)),
                glm::translate(glm::mat4(1.0f), glm::vec3(2.5f, 1.8f, -1.0f)), motion);
  }

  // 900 small emissive panels on the ceiling and the walls, 1 cm off the surface, in many hues.
  {
    Mesh mesh;
    mesh.name = "light panels";
    for (uint32_t hue = 0; hue < kPanelHues; ++hue) {
      Primitive primitive;
      primitive.material = addMaterial(
          scene, makeEmitter(kPanelRadiance * hsvToRgb(static_cast<float>(hue) / kPanelHues, 0.8f, 1.0f), false));
      mesh.primitives.push_back(std::move(primitive));
    }
    uint32_t panel = 0;
    auto addPanel = [&](const glm::vec3& center, const glm::vec3& halfU, const glm::vec3& halfV) {
      // Neighbouring panels get distant hues (7 and 30 are coprime: all hues are used).
      Primitive& primitive = mesh.primitives[(panel++ * 7) % kPanelHues];
      appendQuad(primitive, center, halfU, halfV);
    };
    const float s = kPanelHalfSize, offset = 0.01f;
    for (int i = 0; i < 20; ++i) {  // ceiling: 20 x 20, facing down
      for (int j = 0; j < 20; ++j)
        addPanel({-4.5f + 9.0f * i / 19.0f, h - offset, -4.5f + 9.0f * j / 19.0f}, {s, 0, 0}, {0, 0, -s});
    }
    for (int i = 0; i < 25; ++i) {  // back wall: 25 x 10, facing +Z
      for (int j = 0; j < 10; ++j)
        addPanel({-4.5f + 9.0f * i / 24.0f, 0.8f + 2.8f * j / 9.0f, -w + offset}, {s, 0, 0}, {0, -s, 0});
    }
    for (int side = 0; side < 2; ++side) {  // side walls: 25 x 5 each, facing the room
      const float x = side == 0 ? -w + offset : w - offset;
      const glm::vec3 halfU = side == 0 ? glm::vec3(0, 0, -s) : glm::vec3(0, 0, s);
      for (int i = 0; i < 25; ++i) {
        for (int j = 0; j < 5; ++j) addPanel({x, 1.2f + 2.4f * j / 4.0f, -4.5f + 9.0f * i / 24.0f}, halfU, {0, -s, 0});
      }
    }
    addInstance(scene, mesh.name, addMesh(scene, std::move(mesh)), glm::mat4(1.0f));
  }

  // Punctual lights: 120 coloured points scattered in the room and 8 spots over the objects.
  for (uint32_t i = 0; i < kPointLights; ++i) {
    PunctualLight light;
    light.type = PunctualLight::Type::Point;
    light.name = fmt::format("point {}", i);
    light.position = {rng.uniform(-4.5f, 4.5f), rng.uniform(0.3f, 3.7f), rng.uniform(-4.5f, 4.0f)};
    light.color = hsvToRgb(rng.uniform(), 0.7f, 1.0f);
    light.intensity = rng.uniform(0.2f, 1.0f);  // candela
    scene.punctualLights.push_back(light);
  }
  for (uint32_t i = 0; i < kSpotLights; ++i) {
    PunctualLight light;
    light.type = PunctualLight::Type::Spot;
    light.name = fmt::format("spot {}", i);
    light.position = {-3.5f + 7.0f * i / (kSpotLights - 1), h - 0.2f, -2.0f};
    light.direction = glm::normalize(glm::vec3(0.0f, -1.0f, -0.2f));
    light.color = hsvToRgb(static_cast<float>(i) / kSpotLights, 0.3f, 1.0f);
    light.intensity = 8.0f;  // candela
    light.innerConeAngle = 0.3f;
    light.outerConeAngle = 0.5f;
    scene.punctualLights.push_back(light);
  }

  scene.cameras.push_back(lookAtCamera("default", {0.0f, 2.0f, 4.7f}, {0.0f, 1.0f, -2.0f}, 60.0f));
  return scene;
}

// ---- builtin:many-lights -----------------------------------------------------------------------
constexpr uint32_t kManyLightsDefault = 100000;
constexpr uint32_t kManyLightHues = 16;        // light colours (one material and primitive each)
constexpr float kManyLightsHalfExtent = 50.0f;  // metres: lights cover x, z in [-50, 50]
constexpr float kManyLightRadius = 0.08f;      // metres: circumradius of each light triangle
constexpr float kManyLightRadiance = 10.0f;    // emissiveFactor of the brightest channel

Scene makeManyLightsScene(uint32_t lightCount) {
  Scene scene;
  scene.source = "builtin:many-lights";
  Rng rng(/* seed = */ 0x5EED0001ull + lightCount);

  // Ground and occluders.
  {
    Mesh mesh;
    mesh.name = "ground";
    Primitive primitive;
    primitive.material = addMaterial(scene, makeMaterial(glm::vec3(0.5f), 0.8f, 0.0f));
    appendQuad(primitive, glm::vec3(0.0f), {100, 0, 0}, {0, 0, 100}, 20.0f);
    mesh.primitives.push_back(std::move(primitive));
    addInstance(scene, mesh.name, addMesh(scene, std::move(mesh)), glm::mat4(1.0f));
  }
  {
    Mesh mesh;
    mesh.name = "occluders";
    Primitive primitive;
    primitive.material = addMaterial(scene, makeMaterial(glm::vec3(0.75f), 0.5f, 0.0f));
    for (int i = 0; i < 12; ++i) {
      const glm::vec3 half(rng.uniform(0.5f, 2.0f), rng.uniform(0.5f, 4.0f), rng.uniform(0.5f, 2.0f));
      appendBox(primitive, {rng.uniform(-40.0f, 40.0f), half.y, rng.uniform(-40.0f, 40.0f)}, half);
    }
    mesh.primitives.push_back(std::move(primitive));
    addInstance(scene, mesh.name, addMesh(scene, std::move(mesh)), glm::mat4(1.0f));
  }

  // Lights: small double-sided equilateral triangles, random position and orientation.
  Mesh lights;
  lights.name = "light triangles";
  lights.primitives.resize(kManyLightHues);
  for (uint32_t hue = 0; hue < kManyLightHues; ++hue) {
    Primitive& primitive = lights.primitives[hue];
    primitive.material = addMaterial(
        scene, makeEmitter(kManyLightRadiance * hsvToRgb(static_cast<float>(hue) / kManyLightHues, 0.75f, 1.0f), true));
    const size_t count = lightCount / kManyLightHues + (hue < lightCount % kManyLightHues ? 1 : 0);
    primitive.vertices.reserve(3 * count);
    primitive.indices.reserve(3 * count);
  }
  const float cos120 = -0.5f, sin120 = 0.8660254f;
  for (uint32_t i = 0; i < lightCount; ++i) {
    Primitive& primitive = lights.primitives[i % kManyLightHues];
    const glm::vec3 center(rng.uniform(-kManyLightsHalfExtent, kManyLightsHalfExtent), rng.uniform(0.2f, 6.0f),
                           rng.uniform(-kManyLightsHalfExtent, kManyLightsHalfExtent));
    // Uniform random normal on the sphere.
    const float z = rng.uniform(-1.0f, 1.0f), phi = rng.uniform(0.0f, glm::two_pi<float>());
    const float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    const glm::vec3 normal(r * std::cos(phi), r * std::sin(phi), z);
    const glm::vec3 axis = std::abs(normal.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    const glm::vec3 tangent = glm::normalize(glm::cross(axis, normal));
    const glm::vec3 bitangent = glm::cross(normal, tangent);
    // Corners at 0, 120 and 240 degrees around the normal: counter-clockwise seen from it.
    const glm::vec3 corners[3] = {tangent, cos120 * tangent + sin120 * bitangent, cos120 * tangent - sin120 * bitangent};
    const glm::vec2 uvs[3] = {{1.0f, 0.5f}, {0.25f, 0.07f}, {0.25f, 0.93f}};
    const uint32_t base = static_cast<uint32_t>(primitive.vertices.size());
    for (int k = 0; k < 3; ++k) {
      Vertex vertex;
      vertex.position = center + kManyLightRadius * corners[k];
      vertex.normal = normal;
      vertex.tangent = glm::vec4(tangent, 1.0f);
      vertex.uv = uvs[k];
      primitive.vertices.push_back(vertex);
      primitive.indices.push_back(base + static_cast<uint32_t>(k));
    }
  }
  addInstance(scene, lights.name, addMesh(scene, std::move(lights)), glm::mat4(1.0f));

  scene.cameras.push_back(lookAtCamera("overview", {0.0f, 35.0f, 75.0f}, {0.0f, 0.0f, 0.0f}, 50.0f));
  return scene;
}

// ---- builtin:small-lights ----------------------------------------------------------------------
// A closed hall, x in [-8, 8], y in [0, 5], z in [-8, 6] m (the camera stands inside, near +z):
// a glossy metal floor, rough dielectric walls and ceiling, 3 rows of 6 pillars and 15 boxes
// between them (glossy metal and rough dielectric alternating), and 2,840 small emissive quads
// (6 cm squares) close to them, so that most lights are hidden from most points by an occluder
// and every glossy surface reflects many of them.
constexpr float kHallHalfWidth = 8.0f;   // metres: walls at x = -8, +8
constexpr float kHallHeight = 5.0f;      // metres: ceiling at y = 5
constexpr float kHallBack = -8.0f;       // metres: back wall at z = -8
constexpr float kHallFront = 6.0f;       // metres: front wall at z = 6
constexpr float kSmallLightHalfSize = 0.03f;  // metres: half the side of each light quad
constexpr float kSmallLightGap = 0.02f;       // metres: lights on a surface sit this far off it
constexpr float kSmallLightRadiance = 20.0f;  // emissiveFactor of the brightest channel
constexpr uint32_t kSmallLightHues = 8;       // coloured lights' hues (the rest are warm white)
constexpr float kColouredFraction = 0.3f;     // share of the lights that are coloured
constexpr uint32_t kLightsPerPillarFace = 10;
constexpr uint32_t kLightsAroundBox = 8;
constexpr uint32_t kWallLightsBack = 40;      // per row, 2 rows
constexpr uint32_t kWallLightsSide = 30;      // per row and side wall, 2 rows
constexpr uint32_t kHangingLights = 1800;     // double-sided, near a pillar, random orientation
constexpr float kHangingMinGap = 0.1f;        // metres: from every pillar and box ...
constexpr float kHangingMaxGap = 0.6f;        // ... and at most this far from their own pillar

// Appends a w x h rectangle centred at `center` facing `normal`, `tangent` (unit, perpendicular
// to the normal) along its first half-extent.
void appendQuadFacing(Primitive& primitive, const glm::vec3& center, const glm::vec3& normal, const glm::vec3& tangent,
                      float halfU, float halfV) {
  // appendQuad faces cross(halfV, halfU); cross(cross(t, n), t) = n for orthonormal t, n.
  appendQuad(primitive, center, halfU * tangent, halfV * glm::cross(tangent, normal));
}

struct Box {
  glm::vec3 center, half;
  // Distance from p to the box (0 inside).
  float distance(const glm::vec3& p) const { return glm::length(glm::max(glm::abs(p - center) - half, glm::vec3(0.0f))); }
};

Scene makeSmallLightsScene() {
  Scene scene;
  scene.source = "builtin:small-lights";
  Rng rng(/* seed = */ 0x5A11'1167ull);
  const float w = kHallHalfWidth, h = kHallHeight;
  const glm::vec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  const float midZ = 0.5f * (kHallBack + kHallFront), halfDepth = 0.5f * (kHallFront - kHallBack);

  const Material glossyFloor = makeMaterial({0.9f, 0.9f, 0.92f}, 0.2f, 1.0f);
  const Material glossyCopper = makeMaterial({0.95f, 0.64f, 0.54f}, 0.25f, 1.0f);
  const Material glossySilver = makeMaterial({0.95f, 0.95f, 0.95f}, 0.1f, 1.0f);
  const Material roughWhite = makeMaterial(glm::vec3(0.8f), 0.75f, 0.0f);
  const Material roughClay = makeMaterial({0.7f, 0.35f, 0.2f}, 0.6f, 0.0f);
  auto addSurface = [&](const std::string& name, const Material& material, const glm::vec3& center,
                        const glm::vec3& normal, const glm::vec3& tangent, float halfU, float halfV) {
    Mesh mesh;
    mesh.name = name;
    Primitive primitive;
    primitive.material = addMaterial(scene, material);
    appendQuadFacing(primitive, center, normal, tangent, halfU, halfV);
    mesh.primitives.push_back(std::move(primitive));
    addInstance(scene, name, addMesh(scene, std::move(mesh)), glm::mat4(1.0f));
  };
  addSurface("floor", glossyFloor, {0, 0, midZ}, y, x, w, halfDepth);
  addSurface("ceiling", makeMaterial(glm::vec3(0.5f), 0.9f, 0.0f), {0, h, midZ}, -y, x, w, halfDepth);
  {
    Mesh walls;
    walls.name = "walls";
    struct Wall {
      glm::vec3 center, normal, tangent;
      float halfU;
      Material material;
    };
    const Wall list[] = {
        {{0, h / 2, kHallBack}, z, x, w, makeMaterial(glm::vec3(0.7f), 0.8f, 0.0f)},
        {{0, h / 2, kHallFront}, -z, x, w, makeMaterial(glm::vec3(0.7f), 0.8f, 0.0f)},
        {{-w, h / 2, midZ}, x, z, halfDepth, makeMaterial({0.6f, 0.3f, 0.2f}, 0.7f, 0.0f)},
        {{w, h / 2, midZ}, -x, z, halfDepth, makeMaterial({0.25f, 0.4f, 0.6f}, 0.7f, 0.0f)},
    };
    for (const Wall& wall : list) {
      Primitive primitive;
      primitive.material = addMaterial(scene, wall.material);
      appendQuadFacing(primitive, wall.center, wall.normal, wall.tangent, wall.halfU, h / 2);
      walls.primitives.push_back(std::move(primitive));
    }
    addInstance(scene, walls.name, addMesh(scene, std::move(walls)), glm::mat4(1.0f));
  }

  // Occluders: pillars 0.6 x 4 x 0.6 m at x = -6 .. 6 (six columns, the middle aisle free) in
  // rows z = -6, -3, 0; boxes 0.7 m on a side between neighbouring pillars.
  std::vector<Box> pillars, boxes;
  for (int row = 0; row < 3; ++row) {
    const float rowZ = -6.0f + 3.0f * row;
    for (int column = 0; column < 6; ++column) pillars.push_back({{-6.0f + 2.4f * column, 2.0f, rowZ}, {0.3f, 2.0f, 0.3f}});
    for (int column = 0; column < 5; ++column) boxes.push_back({{-4.8f + 2.4f * column, 0.35f, rowZ}, glm::vec3(0.35f)});
  }
  auto addOccluders = [&](const std::string& name, const std::vector<Box>& list, const Material& a, const Material& b) {
    Mesh mesh;
    mesh.name = name;
    mesh.primitives.resize(2);
    mesh.primitives[0].material = addMaterial(scene, a);
    mesh.primitives[1].material = addMaterial(scene, b);
    for (size_t i = 0; i < list.size(); ++i) appendBox(mesh.primitives[i % 2], list[i].center, list[i].half);
    addInstance(scene, name, addMesh(scene, std::move(mesh)), glm::mat4(1.0f));
  };
  addOccluders("pillars", pillars, glossyCopper, roughWhite);
  addOccluders("boxes", boxes, glossySilver, roughClay);

  // Lights: primitive c (single-sided) and kSmallLightHues + 1 + c (double-sided) hold colour c:
  // 0 warm white, 1 .. kSmallLightHues saturated hues.
  Mesh lights;
  lights.name = "small lights";
  for (int doubleSided = 0; doubleSided < 2; ++doubleSided) {
    for (uint32_t c = 0; c <= kSmallLightHues; ++c) {
      const glm::vec3 colour = c == 0 ? glm::vec3(1.0f, 0.85f, 0.65f)
                                      : hsvToRgb(static_cast<float>(c - 1) / kSmallLightHues, 0.85f, 1.0f);
      Primitive primitive;
      primitive.material = addMaterial(scene, makeEmitter(kSmallLightRadiance * colour, doubleSided != 0));
      lights.primitives.push_back(std::move(primitive));
    }
  }
  auto lightPrimitive = [&](bool doubleSided) -> Primitive& {
    const uint32_t colour = rng.uniform() < kColouredFraction ? 1 + uint32_t(rng.uniform() * kSmallLightHues) % kSmallLightHues : 0;
    return lights.primitives[colour + (doubleSided ? kSmallLightHues + 1 : 0)];
  };
  const float s = kSmallLightHalfSize, gap = kSmallLightGap;
  // On the four faces of every pillar, a column facing out.
  for (const Box& pillar : pillars) {
    const glm::vec3 normals[4] = {x, -x, z, -z};
    for (const glm::vec3& n : normals) {
      const glm::vec3 faceCenter = pillar.center + n * (glm::dot(glm::abs(n), pillar.half) + gap);
      for (uint32_t k = 0; k < kLightsPerPillarFace; ++k) {
        const float lightY = 0.3f + 3.4f * static_cast<float>(k) / (kLightsPerPillarFace - 1);
        appendQuadFacing(lightPrimitive(false), {faceCenter.x, lightY, faceCenter.z}, n, y, s, s);
      }
    }
  }
  // On the floor around every box, facing up: corners and edge midpoints of a square 0.15 m
  // outside the box.
  for (const Box& box : boxes) {
    for (uint32_t k = 0; k < kLightsAroundBox; ++k) {
      const float angle = glm::two_pi<float>() * static_cast<float>(k) / kLightsAroundBox;
      glm::vec3 offset(std::cos(angle), 0.0f, std::sin(angle));
      offset /= std::max(std::abs(offset.x), std::abs(offset.z));  // onto the square's outline
      const glm::vec3 center = box.center + offset * (box.half.x + 0.15f);
      appendQuadFacing(lightPrimitive(false), {center.x, gap, center.z}, y, x, s, s);
    }
  }
  // Two rows along the back wall and along each side wall, facing into the hall.
  for (int row = 0; row < 2; ++row) {
    const float rowY = 1.0f + 2.0f * row;
    for (uint32_t k = 0; k < kWallLightsBack; ++k) {
      const float lightX = -7.5f + 15.0f * static_cast<float>(k) / (kWallLightsBack - 1);
      appendQuadFacing(lightPrimitive(false), {lightX, rowY, kHallBack + gap}, z, x, s, s);
    }
    for (int side = 0; side < 2; ++side) {
      const float sign = side == 0 ? -1.0f : 1.0f;
      for (uint32_t k = 0; k < kWallLightsSide; ++k) {
        const float lightZ = kHallBack + 0.5f + (halfDepth * 2 - 1.0f) * static_cast<float>(k) / (kWallLightsSide - 1);
        appendQuadFacing(lightPrimitive(false), {sign * (w - gap), rowY, lightZ}, -sign * x, z, s, s);
      }
    }
  }
  // Hanging: double-sided, random orientation, within kHangingMaxGap of a pillar's surface and
  // at least kHangingMinGap from every pillar and box.
  for (uint32_t i = 0; i < kHangingLights; ++i) {
    const Box& pillar = pillars[size_t(rng.uniform() * float(pillars.size())) % pillars.size()];
    glm::vec3 center;
    for (;;) {
      const glm::vec3 reach = pillar.half + glm::vec3(kHangingMaxGap);
      center = pillar.center + glm::vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)) * reach;
      center.y = std::clamp(center.y, 0.2f, 4.5f);
      const float d = pillar.distance(center);
      if (d < kHangingMinGap || d > kHangingMaxGap) continue;
      bool clear = true;
      for (const std::vector<Box>* list : {&pillars, &boxes})
        for (const Box& b : *list) clear = clear && b.distance(center) >= kHangingMinGap;
      if (clear) break;
    }
    const float nz = rng.uniform(-1.0f, 1.0f), phi = rng.uniform(0.0f, glm::two_pi<float>());
    const float r = std::sqrt(std::max(0.0f, 1.0f - nz * nz));
    const glm::vec3 normal(r * std::cos(phi), r * std::sin(phi), nz);
    const glm::vec3 axis = std::abs(normal.x) < 0.9f ? x : y;
    appendQuadFacing(lightPrimitive(true), center, normal, glm::normalize(glm::cross(axis, normal)), s, s);
  }
  addInstance(scene, lights.name, addMesh(scene, std::move(lights)), glm::mat4(1.0f));

  scene.cameras.push_back(lookAtCamera("hall", {0.0f, 1.8f, 5.0f}, {0.0f, 1.0f, -4.0f}, 60.0f));
  return scene;
}

// ---- builtin:plane -----------------------------------------------------------------------------
Scene makePlaneScene() {
  Scene scene;
  scene.source = "builtin:plane";
  Mesh mesh;
  mesh.name = "plane";
  Primitive primitive;
  primitive.material = addMaterial(scene, makeMaterial({0.25f, 0.5f, 0.75f}, 0.5f, 0.0f));
  // u along +X, v along -Y: uv (0,0) at (-5, 5, 0), front face +Z.
  appendQuad(primitive, glm::vec3(0.0f), {5.0f, 0.0f, 0.0f}, {0.0f, -5.0f, 0.0f});
  mesh.primitives.push_back(std::move(primitive));
  addInstance(scene, mesh.name, addMesh(scene, std::move(mesh)), glm::mat4(1.0f));
  Camera camera;
  camera.name = "front";
  camera.position = {0.0f, 0.0f, 5.0f};
  camera.forward = {0.0f, 0.0f, -1.0f};
  camera.up = {0.0f, 1.0f, 0.0f};
  camera.yfov = glm::radians(45.0f);
  scene.cameras.push_back(camera);
  return scene;
}

// ---- builtin:bleed -----------------------------------------------------------------------------
// A closed room x in [-2,2], y in [0,3], z in [-2,2] (m), every surface Lambertian (roughness 1,
// metalness 0): white floor, ceiling, back and front walls, a saturated red left wall and a green
// right wall, a white block, and one single-sided emissive square (0.6 m, radiance 12) on the
// ceiling 0.5 m from the red wall, so most of the light reaches the rest of the room after a
// reflection off the red wall. The camera stands inside, near the front wall.
Scene makeBleedScene() {
  Scene scene;
  scene.source = "builtin:bleed";
  const float w = 2.0f, h = 3.0f;
  const Material white = makeMaterial(glm::vec3(0.8f), 1.0f, 0.0f);
  struct Wall {
    glm::vec3 center, halfU, halfV;
    Material material;
  };
  const Wall walls[] = {
      {{0, 0, 0}, {w, 0, 0}, {0, 0, w}, white},                                                   // floor, +Y
      {{0, h, 0}, {w, 0, 0}, {0, 0, -w}, white},                                                  // ceiling, -Y
      {{0, h / 2, -w}, {w, 0, 0}, {0, -h / 2, 0}, white},                                         // back, +Z
      {{0, h / 2, w}, {-w, 0, 0}, {0, -h / 2, 0}, white},                                         // front, -Z
      {{-w, h / 2, 0}, {0, 0, -w}, {0, -h / 2, 0}, makeMaterial({0.85f, 0.08f, 0.05f}, 1.0f, 0.0f)},  // left, +X
      {{w, h / 2, 0}, {0, 0, w}, {0, -h / 2, 0}, makeMaterial({0.08f, 0.7f, 0.1f}, 1.0f, 0.0f)},      // right, -X
  };
  Mesh room;
  room.name = "room";
  for (const Wall& wall : walls) {
    Primitive primitive;
    primitive.material = addMaterial(scene, wall.material);
    appendQuad(primitive, wall.center, wall.halfU, wall.halfV);
    room.primitives.push_back(std::move(primitive));
  }
  addInstance(scene, "room", addMesh(scene, std::move(room)), glm::mat4(1.0f));

  Mesh block;
  block.name = "block";
  Primitive blockPrimitive;
  blockPrimitive.material = addMaterial(scene, white);
  appendBox(blockPrimitive, glm::vec3(0.0f), glm::vec3(0.4f, 0.8f, 0.4f));
  block.primitives.push_back(std::move(blockPrimitive));
  addInstance(scene, "block", addMesh(scene, std::move(block)),
              glm::translate(glm::mat4(1.0f), glm::vec3(0.3f, 0.8f, -0.8f)));

  Mesh light;
  light.name = "ceiling light";
  Primitive lightPrimitive;
  lightPrimitive.material = addMaterial(scene, makeEmitter(glm::vec3(12.0f), false));
  appendQuad(lightPrimitive, {-1.5f, h - 0.01f, -0.5f}, {0.3f, 0, 0}, {0, 0, -0.3f});  // facing down
  light.primitives.push_back(std::move(lightPrimitive));
  addInstance(scene, "ceiling light", addMesh(scene, std::move(light)), glm::mat4(1.0f));

  scene.cameras.push_back(lookAtCamera("inside", {0.6f, 1.6f, 1.9f}, {-0.3f, 1.0f, -2.0f}, 60.0f));
  return scene;
}

}  // namespace

std::vector<std::string> builtinSceneNames() { return {"default", "many-lights", "plane", "small-lights", "bleed"}; }

// builtin:default     the room described at makeDefaultScene: 1,800 emissive triangles (900
//                     panels in 30 hues) + 120 point + 8 spot lights, a textured floor, 18
//                     objects sweeping roughness 0..1 x metalness 0..1, one orbiting sphere.
// builtin:many-lights options.builtinLights (0 = 100,000) small double-sided emissive triangles
//                     in 16 colours over x, z in [-50, 50] m, y in [0.2, 6] m, above a 200 m
//                     ground plane with 12 box occluders. Deterministic (seeded by N).
// builtin:plane       analytic test scene: one single-sided square, side 10 m, centred at the
//                     origin in the z = 0 plane facing +Z (normal (0,0,1)), base colour
//                     (0.25, 0.5, 0.75), roughness 0.5, metallic 0; uv (0,0) at (-5,5,0), (1,1)
//                     at (5,-5,0). Camera at (0,0,5) looking down -Z, up +Y, yfov 45 degrees,
//                     aspect from the image. No lights: tests add the PunctualLight they need.
// builtin:small-lights the hall described at makeSmallLightsScene: glossy metal floor, rough
//                     dielectric walls and ceiling, 18 pillars and 15 boxes (glossy metal and
//                     rough dielectric), 2,840 small emissive quads (5,680 triangles; 70 % warm
//                     white, 30 % in 8 hues), each within 0.6 m of a pillar, box or wall.
// builtin:bleed       the closed Lambertian room of makeBleedScene: one emissive ceiling square
//                     next to a red wall, a green wall, a white block (colour bleeding).
Scene makeBuiltinScene(const std::string& name, const LoadOptions& options) {
  Scene scene;
  if (name == "default") {
    scene = makeDefaultScene();
  } else if (name == "many-lights") {
    scene = makeManyLightsScene(options.builtinLights ? options.builtinLights : kManyLightsDefault);
  } else if (name == "plane") {
    scene = makePlaneScene();
  } else if (name == "small-lights") {
    scene = makeSmallLightsScene();
  } else if (name == "bleed") {
    scene = makeBleedScene();
  } else {
    throw Error(fmt::format("builtin:{}: unknown built-in scene (known: default, many-lights, plane, small-lights, bleed)", name));
  }
  if (options.sortTriangles) sortTrianglesMorton(scene);
  collectEmissiveTriangles(scene);
  return scene;
}

}  // namespace restir::scene
