// GPU test support: one validated Vulkan context per test program, scenes made in code, and
// pinhole-camera maths in double precision (independent of the shaders' float code).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "core/error.h"
#include "frame/renderer.h"
#include "scene/geometry.h"
#include "scene/scene.h"
#include "vk/context.h"

namespace restir::test {

// The process-wide context, validation on. Tests check that its error count does not grow.
// RESTIR_TEST_VALIDATION=0 turns the layer off, only for measurements that run a disabled
// quality test on a machine without it (the GPU machine: bench/gi_quality.sh); the suite never sets it.
inline vk::Context& gpuContext() {
  static std::unique_ptr<vk::Context> ctx = [] {
    vk::ContextOptions options;
    const char* validation = std::getenv("RESTIR_TEST_VALIDATION");
    options.validation = !(validation && std::string(validation) == "0");
    return std::make_unique<vk::Context>(options);
  }();
  return *ctx;
}

// Fails the test if the validation layer reported an error while it ran.
class GpuTest : public ::testing::Test {
 protected:
  void SetUp() override { m_errorsBefore = gpuContext().validationErrorCount(); }
  void TearDown() override {
    EXPECT_EQ(gpuContext().validationErrorCount(), m_errorsBefore) << "Vulkan validation errors during the test";
  }
  vk::Context& ctx() { return gpuContext(); }

 private:
  uint32_t m_errorsBefore = 0;
};

inline scene::Material makeMaterial(glm::vec4 baseColor, float roughness, float metallic) {
  scene::Material m = scene::defaultMaterial();
  m.baseColorFactor = baseColor;
  m.roughnessFactor = roughness;
  m.metallicFactor = metallic;
  return m;
}

// A scene with one quad per call to addQuad (each its own mesh and instance).
struct TestScene {
  scene::Scene scene;
  TestScene() { scene.source = "test scene"; }
  uint32_t addQuad(glm::vec3 center, glm::vec3 halfU, glm::vec3 halfV, const scene::Material& material,
                   const glm::mat4& worldFromObject = glm::mat4(1.0f)) {
    scene::Mesh mesh;
    mesh.name = "quad";
    scene::Primitive prim;
    scene::appendQuad(prim, center, halfU, halfV);
    prim.material = uint32_t(scene.materials.size());
    scene.materials.push_back(material);
    mesh.primitives.push_back(std::move(prim));
    scene.meshes.push_back(std::move(mesh));
    scene::Instance inst;
    inst.name = "quad";
    inst.mesh = uint32_t(scene.meshes.size() - 1);
    inst.worldFromObject = worldFromObject;
    scene.instances.push_back(inst);
    return uint32_t(scene.instances.size() - 1);
  }
};

inline scene::Camera lookAt(glm::vec3 position, glm::vec3 target, float yfovRadians, glm::vec3 up = {0, 1, 0}) {
  scene::Camera c;
  c.position = position;
  c.forward = glm::normalize(target - position);
  c.up = glm::normalize(up - c.forward * glm::dot(up, c.forward));
  c.yfov = yfovRadians;
  return c;
}

// Double-precision pinhole camera with the renderer's pixel convention (see shared/camera.h).
struct DCamera {
  glm::dvec3 position, forward, right, up;
  double tanHalf, aspect;
  DCamera(const scene::Camera& c, uint32_t w, uint32_t h) {
    position = glm::dvec3(c.position);
    forward = glm::normalize(glm::dvec3(c.forward));
    right = glm::normalize(glm::cross(forward, glm::dvec3(c.up)));
    up = glm::cross(right, forward);
    tanHalf = std::tan(0.5 * double(c.yfov));
    aspect = double(w) / double(h);
  }
  glm::dvec3 ray(glm::dvec2 pixel, glm::dvec2 res) const {
    double x = 2.0 * pixel.x / res.x - 1.0, y = 2.0 * pixel.y / res.y - 1.0;
    return glm::normalize(forward + right * (x * tanHalf * aspect) - up * (y * tanHalf));
  }
  glm::dvec2 project(glm::dvec3 p, glm::dvec2 res) const {
    glm::dvec3 v = p - position;
    double z = glm::dot(v, forward);
    double x = glm::dot(v, right) / (z * tanHalf * aspect), y = -glm::dot(v, up) / (z * tanHalf);
    return {(x + 1.0) * 0.5 * res.x, (y + 1.0) * 0.5 * res.y};
  }
};

// Intersection of a ray with the plane dot(n, p) = d; returns false when parallel/behind.
inline bool intersectPlane(glm::dvec3 o, glm::dvec3 dir, glm::dvec3 n, double d, glm::dvec3& hit) {
  double denom = glm::dot(n, dir);
  if (std::abs(denom) < 1e-12) return false;
  double t = (d - glm::dot(n, o)) / denom;
  if (t <= 0.0) return false;
  hit = o + t * dir;
  return true;
}

// ---- Image statistics ---------------------------------------------------------------------

inline double rgbMean(const float* p) { return (double(p[0]) + p[1] + p[2]) / 3.0; }

// Mean over pixels of the RGB mean.
inline double imageMean(const ImageF& img) {
  double sum = 0.0;
  for (uint32_t y = 0; y < img.height; ++y)
    for (uint32_t x = 0; x < img.width; ++x) sum += rgbMean(img.at(x, y));
  return sum / (double(img.width) * img.height);
}

inline bool allFinite(const ImageF& img) {
  return std::all_of(img.rgba.begin(), img.rgba.end(), [](float v) { return std::isfinite(v); });
}

// ---- Temporal reuse on a moving instance ----------------------------------------------------

// A white floor filling the view, moving towards the camera 20 units above it by 2.5 units a
// frame: each frame its depth is 12.5-20 % smaller than last frame's, beyond the reuse depth
// tests' 10 %, unless they undo the instance's motion. Lit by a point light behind the camera.
struct ApproachingFloorScene {
  TestScene t;
  uint32_t floor = 0;
  scene::Camera camera = lookAt({0, 0, 20}, {0, 0, 0}, glm::radians(45.0f));
  static constexpr float kSpeed = 2.5f;  // units per frame, towards the camera
  ApproachingFloorScene() {
    floor = t.addQuad({0, 0, 0}, {50, 0, 0}, {0, -50, 0}, makeMaterial({0.8f, 0.8f, 0.8f, 1}, 1, 0));
    t.scene.instances[floor].motion.type = scene::InstanceMotion::Type::Linear;
    t.scene.instances[floor].motion.velocity = glm::vec3(0, 0, kSpeed);
    scene::PunctualLight light;
    light.position = {0, 0, 25};
    light.intensity = 100.0f;
    t.scene.punctualLights.push_back(light);
  }
};

// ---- Disocclusion (Denoise.SvgfDoesNotGhostBehindMovingQuad, Accumulation.NoGhostBehindMovingQuad)

// A green quad moving across a white plane at 0.12 units per frame, lit by one point light at
// the camera (no visible shadows, so what differs between frames is history).
struct MovingQuadScene {
  TestScene t;
  uint32_t plane = 0, mover = 0;
  scene::Camera camera;
  // The scene with the quad static where it is at frame f (for the reference of that frame).
  scene::Scene frozenAt(uint32_t f) const {
    scene::Scene s = t.scene;
    s.instances[mover].motion = scene::InstanceMotion{};
    s.instances[mover].worldFromObject = glm::translate(glm::mat4(1.0f), float(f) * t.scene.instances[mover].motion.velocity);
    return s;
  }
};

inline MovingQuadScene movingQuadScene() {
  MovingQuadScene m;
  m.plane = m.t.addQuad({0, 0, -1}, {20, 0, 0}, {0, -20, 0}, makeMaterial({0.8f, 0.8f, 0.8f, 1}, 1, 0));
  m.mover = m.t.addQuad({-1.2f, 0, 0.5f}, {0.4f, 0, 0}, {0, -0.4f, 0}, makeMaterial({0.2f, 0.9f, 0.2f, 1}, 1, 0));
  m.t.scene.instances[m.mover].motion.type = scene::InstanceMotion::Type::Linear;
  m.t.scene.instances[m.mover].motion.velocity = glm::vec3(0.12f, 0, 0);
  scene::PunctualLight light;
  light.position = {0, 0, 4};
  light.intensity = 10.0f;
  m.t.scene.punctualLights.push_back(light);
  m.camera = lookAt({0, 0, 4}, {0, 0, 0}, glm::radians(45.0f));
  return m;
}

// Errors on the plane pixels the quad covered 1-4 frames before the last, relative to the
// plane's mean in `truth` (green channel): `signedGreen` is the mean signed error in green (a
// ghost of the quad is positive), `absolute` the mean absolute error over RGB. `coverage` holds
// each frame's motion target (z = instance id).
struct DisocclusionError {
  int uncovered = 0;
  double signedGreen = 0.0;
  double absolute = 0.0;
};

inline DisocclusionError disocclusionError(const MovingQuadScene& m, const std::vector<ImageF>& coverage,
                                           const ImageF& result, const ImageF& truth) {
  const size_t frames = coverage.size();
  const ImageF& last = coverage.back();
  double planeMean = 0.0;
  int planePixels = 0;
  for (uint32_t y = 0; y < last.height; ++y)
    for (uint32_t x = 0; x < last.width; ++x)
      if (uint32_t(last.at(x, y)[2]) == m.plane) {
        planeMean += truth.at(x, y)[1];
        ++planePixels;
      }
  planeMean /= std::max(planePixels, 1);
  DisocclusionError e;
  for (uint32_t y = 0; y < last.height; ++y) {
    for (uint32_t x = 0; x < last.width; ++x) {
      if (uint32_t(last.at(x, y)[2]) != m.plane) continue;
      bool wasCovered = false;
      for (size_t back = 1; back <= 4 && back < frames; ++back)
        wasCovered |= int(coverage[frames - 1 - back].at(x, y)[2]) == int(m.mover);
      if (!wasCovered) continue;
      ++e.uncovered;
      for (int c = 0; c < 3; ++c) e.absolute += std::abs(double(result.at(x, y)[c]) - truth.at(x, y)[c]) / planeMean / 3.0;
      e.signedGreen += (double(result.at(x, y)[1]) - truth.at(x, y)[1]) / planeMean;
    }
  }
  if (e.uncovered > 0) {
    e.absolute /= e.uncovered;
    e.signedGreen /= e.uncovered;
  }
  return e;
}

}  // namespace restir::test
