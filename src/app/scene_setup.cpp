// Scene loading and settings shared by the front ends (see scene_setup.h).
#include "app/scene_setup.h"

#include <chrono>

#include <fmt/format.h>

#include "core/error.h"
#include "core/log.h"
#include "scene/loader.h"

namespace restir::app {

Setup loadSetup(const RenderOptions& options) {
  Setup setup;
  const auto loadStart = std::chrono::steady_clock::now();
  scene::LoadOptions loadOptions;
  loadOptions.builtinLights = options.lights;
  loadOptions.allowOutsideUris = options.allowOutsideUris;
  if (options.lights > 0 && options.scene != "builtin:many-lights") {
    log::warn("--lights {}: only builtin:many-lights takes a light count; ignored for {}", options.lights, options.scene);
  }
  setup.scene = scene::loadScene(options.scene, loadOptions);
  for (const auto& w : setup.scene.warnings) log::warn("{}", w);
  if (options.environment.size() == 2) throw Error("--environment: give one value (grey) or three (R,G,B)", 2);
  if (options.environment.size() == 1) setup.scene.environment = glm::vec3(options.environment[0]);
  if (options.environment.size() == 3) {
    setup.scene.environment = glm::vec3(options.environment[0], options.environment[1], options.environment[2]);
  }
  if (setup.scene.emissiveTriangles.empty() && setup.scene.punctualLights.empty() &&
      setup.scene.environment == glm::vec3(0.0f)) {
    log::warn("{}: the scene has no lights; it renders black unless lit by --environment (e.g. --environment 1)",
              options.scene);
  }
  setup.loadSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - loadStart).count();
  const scene::Scene& scene = setup.scene;
  if (options.camera >= 0) {
    if (size_t(options.camera) >= scene.cameras.size()) {
      throw Error(fmt::format("--camera {}: the scene has {} camera(s)", options.camera, scene.cameras.size()), 2);
    }
    setup.base = scene.cameras[size_t(options.camera)];
  } else {
    setup.base = scene.cameras.empty() ? scene::framingCamera(scene.bounds()) : scene.cameras.front();
  }
  if (options.cameraPath == "orbit") {
    setup.path = scene::CameraPath::orbit(setup.base, scene.bounds());
  } else if (!options.cameraPath.empty()) {
    setup.path = scene::CameraPath::fromFile(options.cameraPath);
  }
  return setup;
}

vk::ContextOptions contextOptions(const RenderOptions& options) {
  vk::ContextOptions ctxOptions;
  ctxOptions.validation = options.validate;
  ctxOptions.device = options.device;
  return ctxOptions;
}

render::RendererSettings rendererSettings(const RenderOptions& options) {
  render::RendererSettings settings;
  settings.width = options.width;
  settings.height = options.height;
  settings.jitter = options.jitter;
  settings.direct = options.direct;
  settings.accumulate = options.accumulate;
  settings.historyWeight = options.historyWeight;
  settings.mode = options.renderMode;
  settings.indirect = options.indirect;
  settings.seed = options.seed;
  settings.denoise = options.denoise;
  return settings;
}

void checkValidation(const vk::Context& ctx) {
  if (ctx.validationEnabled() && ctx.validationErrorCount() > 0) {
    throw Error(fmt::format("{} Vulkan validation error(s) (see above)", ctx.validationErrorCount()));
  }
}

}  // namespace restir::app
