// The viewer's settings panel (Dear ImGui) and the script's `set` command (see settings_panel.h).
#include "app/viewer/settings_panel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <fmt/format.h>
#include <imgui.h>

#include "app/viewer/panel_layout.h"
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
  if (!ImGui::CollapsingHeader("Scene statistics", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::TextWrapped("%s", info.scene.c_str());
  ImGui::Text("%llu triangles", static_cast<unsigned long long>(info.triangles));
  ImGui::Text("%zu emissive triangles, %zu punctual lights", info.emissiveTriangles, info.punctualLights);
}

// Camera facts and actions (the speed and path time are settings, drawn with the others).
void drawCameraGroup(ViewerSettings& s, const PanelInfo& info, PanelActions& actions) {
  if (!ImGui::CollapsingHeader("Camera", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const glm::vec3 p = info.camera.position, f = info.camera.forward;
  ImGui::Text("position %.3f %.3f %.3f", double(p.x), double(p.y), double(p.z));
  ImGui::Text("forward  %.3f %.3f %.3f", double(f.x), double(f.y), double(f.z));
  if (ImGui::Button("reset (R)")) actions.resetCamera = true;
  ImGui::TextDisabled("WASD/QE move, right mouse look, wheel speed");
  if (!info.hasPath) return;
  ImGui::Checkbox("follow camera path", &s.followPath);
  ImGui::Text("path length %.0f frames", double(info.pathLength));
}

// One widget per declaration, labelled with the setting's name (as on the command line) and its
// help as a tooltip, ranges as declared. Top-level groups are collapsing headers, nested ones
// tree nodes; the image size is shown, not edited (it follows the window).
class PanelVisitor {
 public:
  template <typename S>
  void group(std::string_view key, std::string_view title, S& nested) {
    const std::string label(title);
    ImGui::PushID(std::string(key).c_str());
    if (m_depth == 0) {
      if (ImGui::CollapsingHeader(label.c_str(), ImGuiTreeNodeFlags_DefaultOpen)) {
        ++m_depth;
        nested.visit(*this);
        --m_depth;
      }
    } else if (ImGui::TreeNodeEx(label.c_str(), m_depth == 1 ? ImGuiTreeNodeFlags_DefaultOpen : 0)) {
      ++m_depth;
      nested.visit(*this);
      --m_depth;
      ImGui::TreePop();
    }
    ImGui::PopID();
  }
  void operator()(uint32_t& field, const settings::Info& info, settings::Range<uint32_t> r) {
    if (readOnly(info, settings::format(field))) return;
    if (r.hi - r.lo <= 4096u) {
      ImGui::SliderScalar(label(info), ImGuiDataType_U32, &field, &r.lo, &r.hi, format(info, "%u").c_str());
    } else {
      ImGui::InputScalar(label(info), ImGuiDataType_U32, &field);
      field = std::clamp(field, r.lo, r.hi);
    }
    tooltip(info, settings::rangeText(r));
  }
  void operator()(int32_t& field, const settings::Info& info, settings::Range<int32_t> r) {
    if (readOnly(info, settings::format(field))) return;
    if (int64_t(r.hi) - r.lo <= 4096) {
      ImGui::SliderScalar(label(info), ImGuiDataType_S32, &field, &r.lo, &r.hi, format(info, "%d").c_str());
    } else {
      ImGui::InputScalar(label(info), ImGuiDataType_S32, &field);
      field = std::clamp(field, r.lo, r.hi);
    }
    tooltip(info, settings::rangeText(r));
  }
  void operator()(float& field, const settings::Info& info, settings::Range<float> r) {
    if (readOnly(info, settings::format(field))) return;
    const std::string fmt = format(info, "%.3g");
    if (r.hi - r.lo <= 1000.0f) {
      ImGui::SliderFloat(label(info), &field, r.lo, r.hi, fmt.c_str());
    } else {  // wide ranges: drag in steps of 1 % of the value, clamped to the range
      ImGui::DragFloat(label(info), &field, std::max(1e-3f, std::abs(field) * 0.01f), r.lo, r.hi, fmt.c_str(),
                       ImGuiSliderFlags_AlwaysClamp);
    }
    field = std::clamp(field, r.lo, r.hi);
    tooltip(info, settings::rangeText(r));
  }
  void operator()(bool& field, const settings::Info& info) {
    if (readOnly(info, settings::format(field))) return;
    ImGui::Checkbox(label(info), &field);
    tooltip(info, "on|off");
  }
  template <typename E>
  void operator()(E& field, const settings::Info& info, settings::Choices<E> choices) {
    if (readOnly(info, settings::formatChoice(field, choices))) return;
    const std::string current = settings::formatChoice(field, choices);
    if (ImGui::BeginCombo(label(info), current.c_str())) {
      for (const auto& c : choices) {
        if (ImGui::Selectable(std::string(c.name).c_str(), c.value == field)) field = c.value;
      }
      ImGui::EndCombo();
    }
    tooltip(info, settings::choicesText(choices));
  }
  // Text settings (scene file, camera path, environment) take effect when Enter is pressed.
  void operator()(std::string& field, const settings::Info& info) {
    if (readOnly(info, field)) return;
    char buffer[1024];
    std::snprintf(buffer, sizeof(buffer), "%s", field.c_str());
    if (ImGui::InputText(label(info), buffer, sizeof(buffer), ImGuiInputTextFlags_EnterReturnsTrue)) field = buffer;
    tooltip(info, "text; Enter applies");
  }

 private:
  const char* label(const settings::Info& info) {
    m_label = std::string(info.name);
    return m_label.c_str();
  }
  static std::string format(const settings::Info& info, const char* number) {
    return info.unit.empty() ? std::string(number) : fmt::format("{} {}", number, info.unit);
  }
  // The image size follows the window and launch options are fixed: shown, not edited.
  bool readOnly(const settings::Info& info, const std::string& value) {
    if (info.apply != settings::Apply::Resize && info.apply != settings::Apply::Launch) return false;
    ImGui::Text("%s: %s%s%s", std::string(info.name).c_str(), value.c_str(), info.unit.empty() ? "" : " ",
                std::string(info.unit).c_str());
    return true;
  }
  static void tooltip(const settings::Info& info, const std::string& values) {
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s [%s]", std::string(info.help).c_str(), values.c_str());
  }
  int m_depth = 0;
  std::string m_label;
};

void drawDeviceGroup(const PanelInfo& info, PanelActions& actions) {
  if (!ImGui::CollapsingHeader("Device and output", ImGuiTreeNodeFlags_DefaultOpen)) return;
  ImGui::TextWrapped("%s", info.device.c_str());
  ImGui::TextWrapped("%s", info.driver.c_str());
  if (info.validation) ImGui::Text("validation on: %u error(s)", info.validationErrors);
  if (ImGui::Button("screenshot (F12)")) actions.screenshot = true;
}

void drawTimingGroup(const PanelInfo& info) {
  if (!ImGui::CollapsingHeader("Timing", ImGuiTreeNodeFlags_DefaultOpen) || !info.history) return;
  const FrameHistory& h = *info.history;
  ImGui::Text("%ux%u, frame %llu", info.width, info.height, static_cast<unsigned long long>(h.frameCount));
  plot("frame", h.frameMilliseconds);
  for (const auto& pass : h.passes) plot(pass.name.c_str(), pass.milliseconds);
}

}  // namespace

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

PanelActions drawSettingsPanel(ViewerSettings& settings, const PanelInfo& info) {
  PanelActions actions;
  const PanelRect rect = panelRect(info.width, info.height);
  ImGui::SetNextWindowPos(ImVec2(float(rect.x), float(rect.y)), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(float(rect.width), float(rect.height)), ImGuiCond_Always);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse;
  if (ImGui::Begin("restir", nullptr, flags)) {
    drawSceneGroup(info);
    drawCameraGroup(settings, info, actions);
    PanelVisitor widgets;
    settings.visit(widgets);
    drawDeviceGroup(info, actions);
    drawTimingGroup(info);
  }
  ImGui::End();
  return actions;
}

}  // namespace restir::app
