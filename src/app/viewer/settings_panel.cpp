// The viewer's settings panel (Dear ImGui) and the script's `set` command (see settings_panel.h).
#include "app/viewer/settings_panel.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <fmt/format.h>
#include <imgui.h>

#include "app/viewer/panel_layout.h"
#include "app/commands.h"
#include "core/error.h"

namespace restir::app {
namespace {

// ImGui::PlotLines reads a contiguous array.
std::vector<float> toVector(const std::deque<float>& values) { return {values.begin(), values.end()}; }

float meanOf(const std::deque<float>& values) {
  if (values.empty()) return 0.0f;
  double sum = 0.0;
  for (float v : values) sum += v;
  return float(sum / double(values.size()));
}

void plot(const char* label, const std::deque<float>& values) {
  const std::vector<float> v = toVector(values);
  const float top = v.empty() ? 1.0f : std::max(1e-3f, *std::max_element(v.begin(), v.end()));
  const std::string overlay = fmt::format("{:.3f} ms (mean {:.3f})", v.empty() ? 0.0f : v.back(), meanOf(values));
  ImGui::PlotLines(label, v.data(), int(v.size()), 0, overlay.c_str(), 0.0f, top * 1.1f, ImVec2(0, 40));
}

void drawSceneGroup(const PanelInfo& info) {
  if (!ImGui::CollapsingHeader("Scene", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::TextWrapped("%s", info.scene.c_str());
  ImGui::Text("%llu triangles", static_cast<unsigned long long>(info.triangles));
  ImGui::Text("%zu emissive triangles, %zu punctual lights", info.emissiveTriangles, info.punctualLights);
}

void drawCameraGroup(ViewerSettings& s, const PanelInfo& info, SettingsChange& change) {
  if (!ImGui::CollapsingHeader("Camera", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const glm::vec3 p = info.camera.position, f = info.camera.forward;
  ImGui::Text("position %.3f %.3f %.3f", double(p.x), double(p.y), double(p.z));
  ImGui::Text("forward  %.3f %.3f %.3f", double(f.x), double(f.y), double(f.z));
  change.cameraSpeed |= ImGui::DragFloat("speed", &s.cameraSpeed, s.cameraSpeed * 0.01f, 1e-4f, 1e6f, "%.3g/s",
                                         ImGuiSliderFlags_Logarithmic);
  if (ImGui::Button("reset (R)")) change.resetCamera = true;
  ImGui::TextDisabled("WASD/QE move, right mouse look, wheel speed");
  if (!info.hasPath) return;
  ImGui::Separator();
  ImGui::Checkbox("follow camera path", &s.followPath);
  ImGui::SameLine();
  if (ImGui::Button(s.playing ? "pause" : "play")) s.playing = !s.playing;
  ImGui::SliderFloat("frame", &s.pathFrame, 0.0f, std::max(info.pathLength, 1.0f), "%.1f");
}

void drawGBufferGroup(ViewerSettings& s, SettingsChange& change) {
  if (!ImGui::CollapsingHeader("G-buffer", ImGuiTreeNodeFlags_DefaultOpen)) return;
  change.renderer |= ImGui::Checkbox("jitter primary rays", &s.renderer.jitter);
}

template <typename E>
bool enumCombo(const char* label, E& value, const EnumNames<E>& names) {
  bool changed = false;
  const std::string current = enumName(names, value);
  if (ImGui::BeginCombo(label, current.c_str())) {
    for (const auto& [name, v] : names) {
      if (ImGui::Selectable(name.c_str(), v == value)) {
        changed = v != value;
        value = v;
      }
    }
    ImGui::EndCombo();
  }
  return changed;
}

bool sliderU32(const char* label, uint32_t& value, uint32_t lo, uint32_t hi) {
  int v = int(value);
  const bool changed = ImGui::SliderInt(label, &v, int(lo), int(hi));
  value = uint32_t(v);
  return changed;
}

// ReSTIR direct lighting (passes::DirectLightingSettings): every field, as the CLI flags.
void drawLightingGroup(ViewerSettings& s, SettingsChange& change) {
  if (!ImGui::CollapsingHeader("Direct lighting (ReSTIR)", ImGuiTreeNodeFlags_DefaultOpen)) return;
  auto& d = s.renderer.direct;
  bool c = false;
  c |= enumCombo("mode", d.mode, kDirectModes);
  c |= enumCombo("reuse", d.reuse, kReuseModes);
  c |= enumCombo("light source", d.source, kLightSources);
  c |= enumCombo("bias", d.bias, kBiasModes);
  c |= sliderU32("candidates", d.candidates, 1, 128);
  c |= ImGui::Checkbox("visibility reuse", &d.visibilityReuse);
  c |= ImGui::SliderFloat("temporal cap", &d.temporalCap, 0.0f, 50.0f, "%.0f x M");
  c |= ImGui::SliderFloat("depth threshold", &d.depthThreshold, 0.0f, 1.0f, "%.2f");
  c |= ImGui::SliderFloat("normal threshold", &d.normalThresholdDegrees, 0.0f, 180.0f, "%.0f deg");
  c |= sliderU32("spatial neighbours", d.spatialNeighbors, 0, shared::kMaxSpatialNeighbors);
  c |= ImGui::SliderFloat("spatial radius", &d.spatialRadius, 0.0f, 128.0f, "%.0f px");
  c |= sliderU32("spatial iterations", d.spatialIterations, 1, 8);
  c |= ImGui::Checkbox("spatial feedback", &d.spatialFeedback);
  c |= ImGui::Checkbox("Lambert only", &d.lambertOnly);
  c |= ImGui::Checkbox("accumulate", &s.renderer.accumulate);
  c |= ImGui::SliderFloat("history weight (moving)", &s.renderer.historyWeight, 0.0f, 0.99f, "%.2f");
  change.live |= c;
}

// Indirect paths (passes::IndirectSettings).
void drawIndirectGroup(ViewerSettings& s, SettingsChange& change) {
  if (!ImGui::CollapsingHeader("Indirect lighting", ImGuiTreeNodeFlags_DefaultOpen)) return;
  auto& g = s.renderer.indirect;
  bool c = false;
  c |= ImGui::Checkbox("indirect paths", &g.enabled);
  c |= sliderU32("bounces (incl. direct)", g.bounces, 1, 16);
  c |= sliderU32("light candidates", g.candidates, 1, 64);
  c |= sliderU32("Russian roulette from", g.rrStart, 2, 16);
  c |= ImGui::DragFloat("firefly clamp (0 = off)", &g.clamp, 0.1f, 0.0f, 1e6f, "%.2f");
  change.live |= c;
}

// Denoisers (passes::DenoiseSettings).
void drawDenoiseGroup(ViewerSettings& s, SettingsChange& change) {
  if (!ImGui::CollapsingHeader("Denoise", ImGuiTreeNodeFlags_DefaultOpen)) return;
  auto& d = s.renderer.denoise;
  bool c = false;
  c |= enumCombo("denoiser", d.mode, kDenoiseModes);
  if (ImGui::TreeNode("bilateral")) {
    c |= sliderU32("radius", d.bilateral.radius, 1, 8);
    c |= ImGui::SliderFloat("sigma spatial", &d.bilateral.sigmaSpatial, 0.1f, 16.0f, "%.2f px");
    c |= ImGui::SliderFloat("sigma position", &d.bilateral.sigmaPosition, 0.001f, 0.5f, "%.3f x depth");
    c |= ImGui::SliderFloat("normal power", &d.bilateral.normalPower, 0.0f, 256.0f, "%.0f");
    c |= ImGui::Checkbox("demodulate albedo", &d.bilateral.demodulate);
    ImGui::TreePop();
  }
  if (ImGui::TreeNode("SVGF")) {
    c |= ImGui::SliderFloat("colour alpha", &d.svgf.temporalAlpha, 0.01f, 1.0f, "%.2f");
    c |= ImGui::SliderFloat("moments alpha", &d.svgf.momentsAlpha, 0.01f, 1.0f, "%.2f");
    c |= ImGui::SliderFloat("max history", &d.svgf.maxHistory, 1.0f, 256.0f, "%.0f frames");
    c |= sliderU32("a-trous iterations", d.svgf.iterations, 1, 8);
    c |= ImGui::SliderFloat("sigma depth", &d.svgf.sigmaDepth, 0.01f, 8.0f, "%.2f");
    c |= ImGui::SliderFloat("normal power##svgf", &d.svgf.normalPower, 1.0f, 256.0f, "%.0f");
    c |= ImGui::SliderFloat("sigma luminance", &d.svgf.sigmaLuminance, 0.1f, 16.0f, "%.2f");
    ImGui::TreePop();
  }
  change.live |= c;
}

void drawOutputGroup(ViewerSettings& s, SettingsChange& change) {
  if (!ImGui::CollapsingHeader("Output", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const std::string current = aovName(s.aov);
  if (ImGui::BeginCombo("AOV", current.c_str())) {
    for (const auto& name : render::aovNames()) {
      if (ImGui::Selectable(name.c_str(), name == current)) s.aov = render::parseAov(name);
    }
    ImGui::EndCombo();
  }
  ImGui::TextDisabled(s.aov == render::Aov::Color ? "GPU path" : "mapped on the CPU each frame");
  ImGui::SliderFloat("exposure", &s.exposure, -10.0f, 10.0f, "%.2f stops");
  if (ImGui::Button("screenshot (F12)")) change.screenshot = true;
}

void drawDeviceGroup(ViewerSettings& s, const PanelInfo& info, SettingsChange& change) {
  if (!ImGui::CollapsingHeader("Device", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::TextWrapped("%s", info.device.c_str());
  ImGui::TextWrapped("%s", info.driver.c_str());
  if (info.validation) ImGui::Text("validation on: %u error(s)", info.validationErrors);
  change.swapchain |= ImGui::Checkbox("vsync (V)", &s.vsync);
}

void drawTimingGroup(const PanelInfo& info) {
  if (!ImGui::CollapsingHeader("Timing", ImGuiTreeNodeFlags_DefaultOpen) || !info.history) return;
  const FrameHistory& h = *info.history;
  ImGui::Text("%ux%u, frame %llu", info.width, info.height, static_cast<unsigned long long>(h.frameCount));
  plot("frame", h.frameMilliseconds);
  for (const auto& pass : h.passes) plot(pass.name.c_str(), pass.milliseconds);
}

bool parseSwitch(const std::string& name, const std::string& value) {
  if (value == "on" || value == "1" || value == "true") return true;
  if (value == "off" || value == "0" || value == "false") return false;
  throw Error(fmt::format("set {}: expected on or off, got '{}'", name, value), 2);
}

}  // namespace

std::string aovName(render::Aov aov) {
  for (const auto& name : render::aovNames()) {
    if (render::parseAov(name) == aov) return name;
  }
  return "color";
}

SettingsChange& SettingsChange::operator|=(const SettingsChange& o) {
  renderer |= o.renderer;
  live |= o.live;
  swapchain |= o.swapchain;
  cameraSpeed |= o.cameraSpeed;
  resetCamera |= o.resetCamera;
  screenshot |= o.screenshot;
  return *this;
}

void FrameHistory::add(const std::vector<PassTiming>& timings, float frameMs) {
  auto push = [](std::deque<float>& d, float v) {
    d.push_back(v);
    while (d.size() > kHistoryFrames) d.pop_front();
  };
  for (const auto& t : timings) {
    auto it = std::find_if(passes.begin(), passes.end(), [&](const Series& s) { return s.name == t.name; });
    if (it == passes.end()) it = passes.insert(passes.end(), Series{t.name, {}});
    if (!t.milliseconds.empty()) push(it->milliseconds, float(t.milliseconds.back()));
  }
  push(frameMilliseconds, frameMs);
  ++frameCount;
}

SettingsChange drawSettingsPanel(ViewerSettings& settings, const PanelInfo& info) {
  SettingsChange change;
  const PanelRect rect = panelRect(info.width, info.height);
  ImGui::SetNextWindowPos(ImVec2(float(rect.x), float(rect.y)), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(float(rect.width), float(rect.height)), ImGuiCond_Always);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse;
  if (ImGui::Begin("restir", nullptr, flags)) {
    drawSceneGroup(info);
    drawCameraGroup(settings, info, change);
    drawGBufferGroup(settings, change);
    drawLightingGroup(settings, change);
    drawIndirectGroup(settings, change);
    drawDenoiseGroup(settings, change);
    drawOutputGroup(settings, change);
    drawDeviceGroup(settings, info, change);
    drawTimingGroup(info);
  }
  ImGui::End();
  return change;
}

SettingsChange setFromText(ViewerSettings& settings, const std::string& name, const std::string& value) {
  SettingsChange change;
  auto number = [&](const char* what) {
    char* end = nullptr;
    const float v = std::strtof(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !std::isfinite(v)) {
      throw Error(fmt::format("set {}: expected {}, got '{}'", name, what, value), 2);
    }
    return v;
  };
  if (name == "exposure") {
    settings.exposure = number("a number of stops");
  } else if (name == "time") {
    settings.pathFrame = number("an animation time in frames");
  } else if (name == "play") {
    settings.playing = parseSwitch(name, value);
  } else if (name == "aov") {
    settings.aov = render::parseAov(value);
  } else if (name == "jitter") {
    settings.renderer.jitter = parseSwitch(name, value);
    change.renderer = true;
  } else if (name == "direct" || name == "reuse" || name == "bias" || name == "candidates" ||
             name == "accumulate") {
    auto& d = settings.renderer.direct;
    auto pick = [&](const auto& names, auto& field) {
      for (const auto& [n, v] : names) {
        if (n == value) {
          field = v;
          return;
        }
      }
      throw Error(fmt::format("set {}: unknown value '{}'", name, value), 2);
    };
    if (name == "direct") pick(kDirectModes, d.mode);
    if (name == "reuse") pick(kReuseModes, d.reuse);
    if (name == "bias") pick(kBiasModes, d.bias);
    if (name == "candidates") d.candidates = std::max(1u, uint32_t(number("a candidate count")));
    if (name == "accumulate") settings.renderer.accumulate = parseSwitch(name, value);
    change.live = true;
  } else if (name == "denoise") {
    bool found = false;
    for (const auto& [n, v] : kDenoiseModes) {
      if (n == value) settings.renderer.denoise.mode = v, found = true;
    }
    if (!found) throw Error(fmt::format("set denoise: unknown value '{}'", value), 2);
    change.live = true;
  } else if (name == "bounces") {
    settings.renderer.indirect.bounces = std::max(1u, uint32_t(number("a bounce count")));
    change.live = true;
  } else if (name == "vsync") {
    settings.vsync = parseSwitch(name, value);
    change.swapchain = true;
  } else if (name == "panel") {
    settings.showPanel = parseSwitch(name, value);
  } else {
    throw Error(fmt::format("set: unknown setting '{}' (exposure, time, play, aov, jitter, direct, reuse, bias, candidates, accumulate, denoise, bounces, vsync, panel)", name), 2);
  }
  return change;
}

}  // namespace restir::app
