// Scene entry point and the passes every loaded scene goes through: Morton triangle sorting,
// tangent generation and emissive-triangle collection (declared in loader.h).
#include "scene/loader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "core/error.h"
#include "scene/geometry.h"

namespace restir::scene {

namespace {

// Spreads the low 10 bits of v so that there are two zero bits between each.
uint32_t expandBits10(uint32_t v) {
  v &= 0x3ffu;
  v = (v | (v << 16)) & 0x030000ffu;
  v = (v | (v << 8)) & 0x0300f00fu;
  v = (v | (v << 4)) & 0x030c30c3u;
  v = (v | (v << 2)) & 0x09249249u;
  return v;
}

// 30-bit Morton code of a point with coordinates in [0,1]. Out-of-range values clamp; a NaN
// (which no loaded position produces: the loader rejects non-finite ones) maps to 0 rather than
// reaching an undefined float-to-integer conversion.
uint32_t morton3(const glm::dvec3& unit) {
  auto quantize = [](double v) {
    const double scaled = v * 1024.0;
    return scaled > 0.0 ? uint32_t(std::min(scaled, 1023.0)) : 0u;
  };
  return (expandBits10(quantize(unit.x)) << 2) | (expandBits10(quantize(unit.y)) << 1) | expandBits10(quantize(unit.z));
}

// A triangle's centroid in double precision: three corners near +-3.4e38 would overflow a
// float sum, and the box extent (max - min) up to twice that.
glm::dvec3 centroidOf(const std::vector<Vertex>& vertices, const uint32_t* corner) {
  return (glm::dvec3(vertices[corner[0]].position) + glm::dvec3(vertices[corner[1]].position) +
          glm::dvec3(vertices[corner[2]].position)) / 3.0;
}

void sortPrimitive(Primitive& primitive, std::vector<uint64_t>& keys, std::vector<uint32_t>& sorted) {
  const size_t triangles = primitive.triangleCount();
  if (triangles < 2) return;
  const std::vector<Vertex>& vertices = primitive.vertices;
  const std::vector<uint32_t>& indices = primitive.indices;
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (size_t t = 0; t < triangles; ++t) {
    const glm::dvec3 centroid = centroidOf(vertices, &indices[3 * t]);
    lo = glm::min(lo, centroid);
    hi = glm::max(hi, centroid);
  }
  const glm::dvec3 extent = hi - lo;
  const glm::dvec3 scale(extent.x > 0.0 ? 1.0 / extent.x : 0.0, extent.y > 0.0 ? 1.0 / extent.y : 0.0,
                         extent.z > 0.0 ? 1.0 / extent.z : 0.0);
  keys.resize(triangles);
  for (size_t t = 0; t < triangles; ++t) {
    const glm::dvec3 centroid = centroidOf(vertices, &indices[3 * t]);
    // (code, original index): sorting the 64-bit keys is a stable sort by code.
    keys[t] = (uint64_t(morton3((centroid - lo) * scale)) << 32) | uint64_t(t);
  }
  std::sort(keys.begin(), keys.end());
  sorted.resize(indices.size());
  for (size_t t = 0; t < triangles; ++t) {
    const size_t source = size_t(keys[t] & 0xffffffffu);
    sorted[3 * t] = indices[3 * source];
    sorted[3 * t + 1] = indices[3 * source + 1];
    sorted[3 * t + 2] = indices[3 * source + 2];
  }
  primitive.indices.swap(sorted);
}

glm::vec3 anyPerpendicular(const glm::vec3& n) {
  const glm::vec3 axis = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  return glm::normalize(glm::cross(axis, n));
}

}  // namespace

Scene loadScene(const std::string& spec, const LoadOptions& options) {
  const std::string prefix = "builtin:";
  if (spec.rfind(prefix, 0) == 0) return makeBuiltinScene(spec.substr(prefix.size()), options);
  std::string extension = std::filesystem::path(spec).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension != ".gltf" && extension != ".glb")
    throw Error(std::filesystem::path(spec).filename().string() + ": unsupported scene format '" + extension +
                "' (expected .gltf, .glb or builtin:NAME)");
  return loadGltf(spec, options);
}

void sortTrianglesMorton(Scene& scene) {
  std::vector<uint64_t> keys;
  std::vector<uint32_t> sorted;
  for (Mesh& mesh : scene.meshes) {
    for (Primitive& primitive : mesh.primitives) sortPrimitive(primitive, keys, sorted);
  }
  // The triangle indices stored in emissive triangles refer to the old order.
  if (!scene.emissiveTriangles.empty()) collectEmissiveTriangles(scene);
}

void generateTangents(Primitive& primitive) {
  // Per-triangle dP/du and dP/dv from the UV gradients (Lengyel), summed per vertex weighted by
  // the triangle's position-space area (the unnormalised cross products carry that weight).
  std::vector<glm::vec3> sumU(primitive.vertices.size(), glm::vec3(0.0f));
  std::vector<glm::vec3> sumV(primitive.vertices.size(), glm::vec3(0.0f));
  const std::vector<uint32_t>& indices = primitive.indices;
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    const Vertex& a = primitive.vertices[indices[t]];
    const Vertex& b = primitive.vertices[indices[t + 1]];
    const Vertex& c = primitive.vertices[indices[t + 2]];
    const glm::vec3 e1 = b.position - a.position, e2 = c.position - a.position;
    const glm::vec2 d1 = b.uv - a.uv, d2 = c.uv - a.uv;
    const float det = d1.x * d2.y - d2.x * d1.y;
    if (std::abs(det) < 1e-20f || !std::isfinite(det)) continue;
    // dP/du and dP/dv scaled by |det| so that each triangle counts by its area, not its UV size.
    const float area = glm::length(glm::cross(e1, e2));
    const float weight = area / std::abs(det) / std::abs(det);
    const glm::vec3 dPdu = (e1 * d2.y - e2 * d1.y) * (det * weight);
    const glm::vec3 dPdv = (e2 * d1.x - e1 * d2.x) * (det * weight);
    for (uint32_t index : {indices[t], indices[t + 1], indices[t + 2]}) {
      sumU[index] += dPdu;
      sumV[index] += dPdv;
    }
  }
  for (size_t i = 0; i < primitive.vertices.size(); ++i) {
    Vertex& vertex = primitive.vertices[i];
    const glm::vec3 n = vertex.normal;
    // Gram-Schmidt against the normal.
    glm::vec3 tangent = sumU[i] - n * glm::dot(n, sumU[i]);
    const float length = glm::length(tangent);
    if (length > 1e-20f && std::isfinite(length)) {
      tangent /= length;
    } else {
      tangent = anyPerpendicular(n);
    }
    vertex.tangent = glm::vec4(tangent, tangentHandedness(n, tangent, sumV[i]));
  }
}

void collectEmissiveTriangles(Scene& scene) {
  scene.emissiveTriangles.clear();
  size_t total = 0;
  for (const Instance& instance : scene.instances) {
    for (const Primitive& primitive : scene.meshes[instance.mesh].primitives) {
      const Material& material = scene.materials[primitive.material];
      if (glm::any(glm::greaterThan(material.emissiveFactor * material.emissiveStrength, glm::vec3(0.0f))))
        total += primitive.triangleCount();
    }
  }
  scene.emissiveTriangles.reserve(total);
  for (uint32_t instanceIndex = 0; instanceIndex < scene.instances.size(); ++instanceIndex) {
    const Instance& instance = scene.instances[instanceIndex];
    const glm::mat4& world = instance.worldFromObject;
    // A mirroring transform turns counter-clockwise triangles clockwise: swap two corners so the
    // world-space winding still marks the front face.
    const bool mirrored = glm::determinant(glm::mat3(world)) < 0.0f;
    const Mesh& mesh = scene.meshes[instance.mesh];
    for (uint32_t primitiveIndex = 0; primitiveIndex < mesh.primitives.size(); ++primitiveIndex) {
      const Primitive& primitive = mesh.primitives[primitiveIndex];
      const Material& material = scene.materials[primitive.material];
      const glm::vec3 emission = material.emissiveFactor * material.emissiveStrength;
      if (!glm::any(glm::greaterThan(emission, glm::vec3(0.0f)))) continue;
      for (uint32_t t = 0; t < primitive.triangleCount(); ++t) {
        const Vertex& v0 = primitive.vertices[primitive.indices[3 * t]];
        const Vertex& v1 = primitive.vertices[primitive.indices[3 * t + (mirrored ? 2 : 1)]];
        const Vertex& v2 = primitive.vertices[primitive.indices[3 * t + (mirrored ? 1 : 2)]];
        EmissiveTriangle triangle;
        triangle.p0 = glm::vec3(world * glm::vec4(v0.position, 1.0f));
        triangle.p1 = glm::vec3(world * glm::vec4(v1.position, 1.0f));
        triangle.p2 = glm::vec3(world * glm::vec4(v2.position, 1.0f));
        triangle.uv0 = v0.uv;
        triangle.uv1 = v1.uv;
        triangle.uv2 = v2.uv;
        triangle.emission = emission;
        triangle.emissiveTexture = material.emissiveTexture;
        triangle.doubleSided = material.doubleSided != 0;
        triangle.instance = instanceIndex;
        triangle.primitive = primitiveIndex;
        triangle.triangle = t;
        scene.emissiveTriangles.push_back(triangle);
      }
    }
  }
}

}  // namespace restir::scene
