// Camera motion over frames (camera_path.h): JSON keyframes interpolated linearly, or an exact
// orbit around the scene. Used by the app's --camera-path (a file, or "orbit") and by benchmarks.
#include "scene/camera_path.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include <fmt/format.h>
#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/json_limits.h"
#include "core/safe_file.h"

namespace restir::scene {

namespace {

using nlohmann::json;

glm::vec3 readVec3(const json& object, const char* key, const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end()) throw Error(fmt::format("{}: missing \"{}\"", where, key));
  if (!it->is_array() || it->size() != 3)
    throw Error(fmt::format("{}: \"{}\" must be an array of 3 numbers", where, key));
  glm::vec3 value;
  for (int i = 0; i < 3; ++i) {
    const json& element = (*it)[size_t(i)];
    if (!element.is_number() || !std::isfinite(element.get<double>()))
      throw Error(fmt::format("{}: \"{}\" must be an array of 3 numbers", where, key));
    value[i] = element.get<float>();
  }
  return value;
}

float readNumber(const json& object, const char* key, const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end()) throw Error(fmt::format("{}: missing \"{}\"", where, key));
  if (!it->is_number() || !std::isfinite(it->get<double>()))
    throw Error(fmt::format("{}: \"{}\" must be a number", where, key));
  return it->get<float>();
}

glm::vec3 perpendicularUp(const glm::vec3& forward, const glm::vec3& up) {
  glm::vec3 result = up - forward * glm::dot(forward, up);
  if (glm::length(result) < 1e-6f) {
    // up is parallel to the view direction: any perpendicular will do.
    const glm::vec3 axis = std::abs(forward.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, -1);
    result = axis - forward * glm::dot(forward, axis);
  }
  return glm::normalize(result);
}

}  // namespace

CameraPath CameraPath::fromFile(const std::string& path) {
  const std::string name = std::filesystem::path(path).filename().string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error(name + ": file not found");
  // A regular file of at most 64 MiB (a FIFO or /dev/zero would never end).
  std::vector<unsigned char> bytes;
  std::string why;
  if (!readRegularFile(path, uint64_t(64) << 20, bytes, why)) throw Error(name + ": cannot read the file (" + why + ")");
  return fromJson(std::string(bytes.begin(), bytes.end()), name);
}

CameraPath CameraPath::fromJson(const std::string& text, const std::string& nameForErrors) {
  if (const std::string deep = jsonDepthError(text); !deep.empty()) throw Error(nameForErrors + ": " + deep);
  json document;
  try {
    document = json::parse(text);
  } catch (const json::exception& e) {
    std::string what = e.what();
    if (what.rfind("[json.exception.", 0) == 0 && what.find("] ") != std::string::npos)
      what = what.substr(what.find("] ") + 2);
    throw Error(nameForErrors + ": malformed JSON: " + what);
  }
  if (!document.is_object() || !document.contains("keyframes"))
    throw Error(nameForErrors + ": missing \"keyframes\"");
  const json& keys = document["keyframes"];
  if (!keys.is_array() || keys.empty())
    throw Error(nameForErrors + ": \"keyframes\" must be a non-empty array");
  CameraPath path;
  for (size_t i = 0; i < keys.size(); ++i) {
    const std::string where = fmt::format("{}: keyframe {}", nameForErrors, i);
    const json& key = keys[i];
    if (!key.is_object()) throw Error(where + ": must be an object");
    Keyframe keyframe;
    keyframe.frame = readNumber(key, "frame", where);
    keyframe.position = readVec3(key, "position", where);
    keyframe.target = readVec3(key, "target", where);
    if (key.contains("up")) keyframe.up = readVec3(key, "up", where);
    if (key.contains("yfov_degrees")) {
      const float degrees = readNumber(key, "yfov_degrees", where);
      if (degrees <= 0.0f || degrees >= 180.0f) throw Error(where + ": \"yfov_degrees\" must be in (0, 180)");
      keyframe.yfov = glm::radians(degrees);
    }
    if (glm::length(keyframe.target - keyframe.position) < 1e-6f)
      throw Error(where + ": \"target\" equals \"position\"");
    if (glm::length(keyframe.up) < 1e-6f) throw Error(where + ": \"up\" is zero");
    path.m_keys.push_back(keyframe);
  }
  std::stable_sort(path.m_keys.begin(), path.m_keys.end(),
                   [](const Keyframe& a, const Keyframe& b) { return a.frame < b.frame; });
  return path;
}

CameraPath CameraPath::orbit(const Camera& base, const Bounds& bounds, float framesPerTurn) {
  CameraPath path;
  path.m_orbit.enabled = true;
  path.m_orbit.center = bounds.valid() ? bounds.center() : glm::vec3(0.0f);
  path.m_orbit.offset = base.position - path.m_orbit.center;
  if (glm::length(path.m_orbit.offset) < 1e-6f) path.m_orbit.offset = glm::vec3(0.0f, 0.0f, 1.0f);
  path.m_orbit.up = perpendicularUp(glm::normalize(-path.m_orbit.offset), base.up);
  path.m_orbit.framesPerTurn = framesPerTurn > 0.0f ? framesPerTurn : 120.0f;
  const int samples = std::max(1, static_cast<int>(std::ceil(path.m_orbit.framesPerTurn)));
  for (int i = 0; i <= samples; ++i) {
    const Camera camera = path.at(base, static_cast<float>(i));
    Keyframe keyframe;
    keyframe.frame = static_cast<float>(i);
    keyframe.position = camera.position;
    keyframe.target = path.m_orbit.center;
    keyframe.up = camera.up;
    path.m_keys.push_back(keyframe);
  }
  return path;
}

Camera CameraPath::at(const Camera& base, float frame) const {
  Camera camera = base;
  if (m_orbit.enabled) {
    // Rotate the frame-0 offset and up about +Y through the centre.
    const float angle = glm::two_pi<float>() * frame / m_orbit.framesPerTurn;
    const glm::mat3 rotation(glm::rotate(glm::mat4(1.0f), angle, glm::vec3(0, 1, 0)));
    camera.position = m_orbit.center + rotation * m_orbit.offset;
    camera.forward = glm::normalize(m_orbit.center - camera.position);
    camera.up = perpendicularUp(camera.forward, rotation * m_orbit.up);
    return camera;
  }
  if (m_keys.empty()) return camera;
  // Segment [a, b] holding `frame`, clamped at both ends.
  size_t b = 0;
  while (b < m_keys.size() && m_keys[b].frame <= frame) ++b;
  const Keyframe& first = m_keys[b == 0 ? 0 : b - 1];
  const Keyframe& second = m_keys[std::min(b, m_keys.size() - 1)];
  const float span = second.frame - first.frame;
  const float t = span > 0.0f ? std::clamp((frame - first.frame) / span, 0.0f, 1.0f) : 0.0f;
  const glm::vec3 position = glm::mix(first.position, second.position, t);
  const glm::vec3 target = glm::mix(first.target, second.target, t);
  const glm::vec3 up = glm::mix(first.up, second.up, t);
  camera.position = position;
  const glm::vec3 view = target - position;
  camera.forward = glm::length(view) > 1e-9f ? glm::normalize(view) : glm::normalize(first.target - first.position);
  camera.up = perpendicularUp(camera.forward, glm::length(up) > 1e-9f ? up : glm::vec3(0, 1, 0));
  const float yfovA = first.yfov > 0.0f ? first.yfov : base.yfov;
  const float yfovB = second.yfov > 0.0f ? second.yfov : base.yfov;
  camera.yfov = glm::mix(yfovA, yfovB, t);
  return camera;
}

}  // namespace restir::scene
