// Scene loading and settings shared by the front ends (see scene_setup.h).
#include "app/scene_setup.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <functional>
#include <memory>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"
#include "core/log.h"
#include "scene/loader.h"

namespace restir::app {

glm::vec3 parseEnvironment(const std::string& text) {
  if (text.empty()) return glm::vec3(0.0f);
  std::vector<float> values;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    float v = 0.0f;
    const std::string part = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::string error = settings::parse(part, v, settings::Range<float>{0.0f, 3.0e38f});
    if (!error.empty()) throw Error(fmt::format("--environment {}: {}", text, error), 2);
    values.push_back(v);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (values.size() == 1) return glm::vec3(values[0]);
  if (values.size() == 3) return glm::vec3(values[0], values[1], values[2]);
  throw Error(fmt::format("--environment {}: give one value (grey) or three (R,G,B)", text), 2);
}

bool isEnvironmentMapPath(const std::string& text) {
  if (text.size() < 4) return false;
  std::string ext = text.substr(text.size() - 4);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".hdr" || ext == ".exr";
}

namespace {

// Lists a settings struct's fields in declaration order: where each lives, when it applies, and
// how to set it from the same field of another instance.
struct FieldList {
  struct Field {
    settings::Apply apply;
    const void* address;
    std::function<void(const void*)> assignFrom;  // *this field = *(the same type at the pointer)
  };
  std::vector<Field> fields;
  template <typename T, typename... Extra>
  void operator()(T& field, const settings::Info& info, Extra&&...) {
    fields.push_back({info.apply, &field, [&field](const void* other) { field = *static_cast<const T*>(other); }});
  }
};

}  // namespace

bool sceneReloadNeeded(const SceneOptions& before, const SceneOptions& after) {
  // `before` with after's live settings: equal to `after` exactly when nothing else differs.
  SceneOptions merged = before;
  SceneOptions source = after;
  FieldList to, from;
  merged.visit(to);
  source.visit(from);
  for (size_t i = 0; i < to.fields.size(); ++i) {
    if (to.fields[i].apply == settings::Apply::Live) to.fields[i].assignFrom(from.fields[i].address);
  }
  return !(merged == after);
}

void applyEnvironmentLive(const SceneOptions& options, scene::Scene& scene) {
  if (scene.environmentMap) {
    scene.environmentMap->setRotationDegrees(options.environmentRotation);
    scene.environmentMap->setIntensity(options.environmentIntensity);
  } else if (!options.environment.empty()) {
    scene.environment = parseEnvironment(options.environment) * options.environmentIntensity;
  }
  scene.environmentVisible = options.environmentVisible;
}

Setup loadSetup(const SceneOptions& options) {
  Setup setup;
  // Bad values and unreadable maps fail before the scene loads.
  const bool mapFile = isEnvironmentMapPath(options.environment);
  if (!mapFile) parseEnvironment(options.environment);  // its value is set by applyEnvironmentLive
  std::shared_ptr<scene::EnvironmentMap> map;
  if (mapFile) {
    map = std::make_shared<scene::EnvironmentMap>(scene::loadEnvironmentMap(options.environment));
  } else if (options.environmentRotation != 0.0f && !options.environment.empty()) {
    log::warn("--environment-rotation: a constant environment looks the same turned; ignored");
  }
  const auto loadStart = std::chrono::steady_clock::now();
  scene::LoadOptions loadOptions;
  loadOptions.builtinLights = options.lights;
  loadOptions.allowOutsideUris = options.allowOutsideUris;
  if (options.lights > 0 && options.scene != "builtin:many-lights") {
    log::warn("--lights {}: only builtin:many-lights takes a light count; ignored for {}", options.lights, options.scene);
  }
  setup.scene = scene::loadScene(options.scene, loadOptions);
  for (const auto& w : setup.scene.warnings) log::warn("{}", w);
  setup.scene.environmentMap = map;
  applyEnvironmentLive(options, setup.scene);
  setup.scene.environmentSampling = options.environmentSampling;
  const bool environmentLights = map ? !map->black() : setup.scene.environment != glm::vec3(0.0f);
  if (setup.scene.emissiveTriangles.empty() && setup.scene.punctualLights.empty() && !environmentLights) {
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

vk::ContextOptions contextOptions(const RunOptions& options) {
  vk::ContextOptions ctxOptions;
  ctxOptions.validation = options.validate;
  ctxOptions.device = options.device;
  return ctxOptions;
}

void checkValidation(const vk::Context& ctx) {
  if (ctx.validationEnabled() && ctx.validationErrorCount() > 0) {
    throw Error(fmt::format("{} Vulkan validation error(s) (see above)", ctx.validationErrorCount()));
  }
}

}  // namespace restir::app
