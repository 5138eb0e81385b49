// CPU-side scene: what the glTF loader and the built-in scene generators produce, and what
// render::GpuScene uploads. No Vulkan here.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "../../shaders/shared/scene_types.h"
#include "scene/environment_map.h"

namespace restir::scene {

using shared::Material;
using shared::Vertex;

struct Bounds {
  glm::vec3 min{1e30f};
  glm::vec3 max{-1e30f};
  void extend(const glm::vec3& p) { min = glm::min(min, p); max = glm::max(max, p); }
  bool valid() const { return min.x <= max.x; }
  glm::vec3 center() const { return 0.5f * (min + max); }
  glm::vec3 extent() const { return max - min; }
};

// One glTF primitive (triangles), indices always 32-bit after loading.
struct Primitive {
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;  // 3 per triangle, counter-clockwise = front face (glTF)
  uint32_t material = 0;          // index into Scene::materials (a default material is appended when needed)
  size_t triangleCount() const { return indices.size() / 3; }
};

struct Mesh {
  std::string name;
  std::vector<Primitive> primitives;
};

// Rigid motion of an instance over frames (built-in animations). Applied as
// worldFromObject(frame) = motionFrom(frame) * baseWorldFromObject.
struct InstanceMotion {
  enum class Type { None, Orbit, Linear };
  Type type = Type::None;
  glm::vec3 center{0.0f};        // Orbit: centre of the circle (world space)
  glm::vec3 axis{0, 1, 0};       // Orbit: rotation axis (unit)
  float radiansPerFrame = 0.0f;  // Orbit: angular speed
  glm::vec3 velocity{0.0f};      // Linear: world-space units per frame
};

struct Instance {
  std::string name;
  uint32_t mesh = 0;
  glm::mat4 worldFromObject{1.0f};  // at frame 0
  InstanceMotion motion;
};

// worldFromObject of an instance at a given frame (frame 0 = the base transform).
glm::mat4 instanceTransformAt(const Instance& instance, float frame);

struct Sampler {
  enum class Wrap { Repeat, MirroredRepeat, ClampToEdge };
  enum class Filter { Nearest, Linear };
  Wrap wrapS = Wrap::Repeat;
  Wrap wrapT = Wrap::Repeat;
  Filter magFilter = Filter::Linear;
  Filter minFilter = Filter::Linear;
  bool operator==(const Sampler&) const = default;
};

// An RGBA8 texture. The loader makes one Texture per (glTF texture, colour space) used.
struct Texture {
  std::string name;
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<uint8_t> rgba8;  // width * height * 4, row 0 = top of the image
  bool srgb = false;           // decode as sRGB (baseColor, emissive) or linear (data)
  uint32_t sampler = 0;        // index into Scene::samplers
};

// KHR_lights_punctual, in glTF units.
struct PunctualLight {
  enum class Type { Point, Spot, Directional };
  Type type = Type::Point;
  std::string name;
  glm::vec3 position{0.0f};          // world space (point, spot)
  glm::vec3 direction{0, 0, -1};     // world space, unit: the direction light travels (spot, directional)
  glm::vec3 color{1.0f};             // linear RGB
  float intensity = 1.0f;            // candela (point, spot) or lux (directional)
  float range = 0.0f;                // 0 = infinite
  float innerConeAngle = 0.0f;       // radians (spot)
  float outerConeAngle = 0.785398f;  // radians (spot), glTF default pi/4
};

// A triangle whose material emits, collected as an area light (world space at frame 0).
struct EmissiveTriangle {
  glm::vec3 p0, p1, p2;        // world space, counter-clockwise = front face
  glm::vec2 uv0, uv1, uv2;     // for the emissive texture
  glm::vec3 emission{0.0f};    // emissiveFactor * emissiveStrength (linear radiance, W/(m^2 sr) scale)
  int emissiveTexture = shared::kNoTexture;
  bool doubleSided = false;
  uint32_t instance = 0;       // Scene::instances index
  uint32_t primitive = 0;      // primitive index within the mesh (= BLAS geometry index)
  uint32_t triangle = 0;       // triangle index within the primitive (after sorting)
  float area() const;
};

struct Camera {
  std::string name;
  glm::vec3 position{0.0f};
  glm::vec3 forward{0, 0, -1};  // unit
  glm::vec3 up{0, 1, 0};        // unit, orthogonal to forward
  bool orthographic = false;
  float yfov = 0.785398f;       // radians (perspective)
  float aspect = 0.0f;          // width / height from the file; 0 = use the image's
  float xmag = 1.0f, ymag = 1.0f;  // half extents (orthographic)
  float znear = 0.01f;
  float zfar = 0.0f;            // 0 = infinite
};

// How the environment's directions are drawn: from its per-texel alias table (density
// proportional to filtered luminance x solid angle), or uniformly over the sphere (the same
// table with weights = solid angle only: density 1 / (4 pi); for comparisons).
enum class EnvironmentSampling { Importance, Uniform };

struct Scene {
  std::string source;  // file path or builtin name
  std::vector<Mesh> meshes;
  std::vector<Instance> instances;
  std::vector<Material> materials;
  std::vector<Texture> textures;
  std::vector<Sampler> samplers;
  std::vector<PunctualLight> punctualLights;
  std::vector<EmissiveTriangle> emissiveTriangles;
  std::vector<Camera> cameras;  // in glTF order; may be empty
  std::vector<std::string> warnings;
  // Constant radiance arriving from every direction (--environment L or R,G,B; glTF has no
  // environment). Zero: none. Used when environmentMap is empty (the GPU then holds it as a 1x1
  // map). Background pixels show the environment; it lights the scene as a light of its own.
  glm::vec3 environment{0.0f};
  // An HDR map (--environment PATH.hdr|.exr) with its rotation and intensity; replaces `environment`.
  std::shared_ptr<EnvironmentMap> environmentMap;
  // Whether primary rays that miss see the environment (--environment-visible); it lights either way.
  bool environmentVisible = true;
  EnvironmentSampling environmentSampling = EnvironmentSampling::Importance;  // --environment-sampling

  size_t triangleCount() const;  // over instances
  Bounds bounds() const;         // world space at frame 0
};

// A camera that frames the bounding box: looks down -Z at the centre, yfov 45 degrees.
Camera framingCamera(const Bounds& bounds);

}  // namespace restir::scene
