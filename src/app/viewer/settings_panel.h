// The viewer's settings: the frame's settings (app/options.h) plus the viewer's own controls,
// all declared with visit() (core/settings.h). The panel draws a widget per declaration and a
// script's `set NAME VALUE` reaches any of them by name; the viewer compares settings before and
// after an edit to decide what to rebuild (viewer.cpp).
#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "app/options.h"
#include "core/stats.h"
#include "scene/scene.h"

namespace restir::app {

// What only the viewer has: presentation and the camera-path player.
struct ViewerControls {
  bool vsync = true;
  bool showPanel = true;
  bool playing = true;       // with --camera-path: the animation time advances a frame per frame
  float pathFrame = 0.0f;    // the animation and camera-path time
  float cameraSpeed = 1.0f;  // scene units per second (mirrors FlyCamera)

  template <typename V>
  void visit(V& v) {
    using settings::Range;
    v(vsync, {"vsync", "Wait for vertical sync (FIFO); off = MAILBOX or IMMEDIATE (key V)"});
    v(showPanel, {"panel", "Show this panel (key F1)"});
    v(playing, {"play", "Advance the animation and camera-path time by a frame per frame"});
    v(pathFrame, {"time", "Animation and camera-path time", "frames"}, Range<float>{0.0f, 1e9f});
    v(cameraSpeed, {"camera-speed", "Free camera speed (mouse wheel)", "units/s"}, Range<float>{1e-4f, 1e6f});
  }
  bool operator==(const ViewerControls&) const = default;
};

struct ViewerSettings {
  FrameSettings frame;  // frame.renderer's width and height follow the window
  ViewerControls controls;
  bool followPath = true;  // state: false once the free camera moves; R re-attaches

  template <typename V>
  void visit(V& v) {
    frame.visit(v);
    v.group("viewer", "Viewer", controls);
  }
};

// Actions the panel's buttons ask for (settings changes are found by comparison).
struct PanelActions {
  bool resetCamera = false;
  bool screenshot = false;
};

// The last frames' times, for the graphs (at most kHistoryFrames per series).
struct FrameHistory {
  static constexpr size_t kHistoryFrames = 200;
  struct Series {
    std::string name;
    std::deque<float> milliseconds;
  };
  std::vector<Series> passes;  // GPU time per pass, in the Renderer's order
  std::deque<float> frameMilliseconds;  // wall time between frames
  uint64_t frameCount = 0;
  // Appends the newest entry of each of the Renderer's timings.
  void add(const std::vector<PassTiming>& timings, float frameMs);
};

// Read-only facts the panel shows.
struct PanelInfo {
  std::string scene;
  uint64_t triangles = 0;
  size_t emissiveTriangles = 0;
  size_t punctualLights = 0;
  std::string device;
  std::string driver;
  bool validation = false;
  uint32_t validationErrors = 0;
  uint32_t width = 0, height = 0;  // render size (the window's framebuffer)
  bool hasPath = false;
  float pathLength = 0.0f;  // frames
  scene::Camera camera;
  const FrameHistory* history = nullptr;
};

// Draws the panel (inside an ImGui frame) at panel_layout.h's rectangle: one widget per setting
// (ranges as declared), the scene and device facts, camera actions and the timing graphs.
PanelActions drawSettingsPanel(ViewerSettings& settings, const PanelInfo& info);

// A script's `set NAME VALUE` (script.cpp), NAME any setting's name (as on the command line, e.g. `set
// candidates 8`, `set aov normal`, `set time 12`, `set vsync off`). Throws restir::Error (exit
// code 2) naming the problem: an unknown name, or a value the command line would reject.
void setFromText(ViewerSettings& settings, const std::string& name, const std::string& value);

}  // namespace restir::app
