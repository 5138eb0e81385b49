// What every front end does before its first frame: load the scene, pick the camera and its
// path, and turn the command-line options into Context and Renderer settings.
// Used by `restir render`, `restir bench` and the viewer (`restir view`).
#pragma once

#include <optional>

#include "app/options.h"
#include "frame/renderer.h"
#include "scene/camera_path.h"
#include "scene/scene.h"
#include "vk/context.h"

namespace restir::app {

struct Setup {
  scene::Scene scene;
  scene::Camera base;  // --camera, else the scene's first camera, else one framing the scene
  std::optional<scene::CameraPath> path;
  double loadSeconds = 0.0;
  scene::Camera cameraAt(float frame) const { return path ? path->at(base, frame) : base; }
};

// Throws restir::Error (exit code 2 for a bad --camera index or --environment value; 1 or 2 for an
// environment map that cannot be read, scene::loadEnvironmentMap).
Setup loadSetup(const SceneOptions& options);
// Sets the environment settings a front end may change between frames (rotation, intensity,
// visibility: SceneOptions' Apply::Live ones) on a scene loaded by loadSetup with the same
// other options: the map's rotation and intensity, or the constant's radiance x intensity, and
// Scene::environmentVisible. Renderer::updateEnvironment then brings the GPU copy up to date.
void applyEnvironmentLive(const SceneOptions& options, scene::Scene& scene);
vk::ContextOptions contextOptions(const RunOptions& options);
// --environment: "" (none, black), "L" or "R,G,B" (finite, non-negative radiance). Throws
// restir::Error (exit code 2) for anything else.
glm::vec3 parseEnvironment(const std::string& text);
// Whether --environment names a map file (ends in .hdr or .exr, any case) rather than a radiance.
bool isEnvironmentMapPath(const std::string& text);
// Throws restir::Error when validation is on and reported errors.
void checkValidation(const vk::Context& ctx);

}  // namespace restir::app
