// The options of the rendering front ends (render, bench, view), declared once in visit()
// (core/settings.h). FrameSettings is everything a frame depends on: the stats/bench JSON records
// it as `settings` and `restir render --print-settings` prints it, so either reproduces a frame.
#pragma once

#include <cstdint>
#include <string>

#include "core/settings.h"
#include "frame/aov.h"
#include "frame/renderer_settings.h"
#include "scene/scene.h"

namespace restir::app {

inline constexpr settings::Choice<scene::EnvironmentSampling> kEnvironmentSamplingChoices[] = {
    {"importance", scene::EnvironmentSampling::Importance}, {"uniform", scene::EnvironmentSampling::Uniform}};

// The scene and how it is seen: changing any of these loads the scene again, except the
// environment's rotation, intensity and visibility (Apply::Live: the viewer applies them with
// applyEnvironmentLive and Renderer::updateEnvironment).
struct SceneOptions {
  std::string scene = "builtin:default";
  uint32_t lights = 0;       // builtin:many-lights emissive triangle count (0 = the scene's default)
  std::string environment;   // "" = none; "L" (grey) or "R,G,B" constant radiance, or an .hdr/.exr map
  float environmentRotation = 0.0f;   // degrees about +Y, right-handed (docs/environment.md)
  float environmentIntensity = 1.0f;  // multiplies the environment's radiance
  bool environmentVisible = true;     // primary rays that miss see it (off: black background, same lighting)
  scene::EnvironmentSampling environmentSampling = scene::EnvironmentSampling::Importance;
  int32_t camera = -1;       // glTF camera index, -1 = the first camera or one framing the scene
  std::string cameraPath;    // a JSON keyframe file, "orbit", or "" (still)
  bool allowOutsideUris = false;  // the scene's buffer and image URIs may name files outside its folder

  template <typename V>
  void visit(V& v) {
    using settings::Apply;
    v(scene, {"scene", "builtin:default|builtin:many-lights|builtin:plane or a .gltf/.glb file", {}, Apply::Reload});
    v(lights, {"lights", "builtin:many-lights: number of emissive triangles (0 = its default)", {}, Apply::Reload},
      settings::Range<uint32_t>{0, 100000000});
    v(environment, {"environment", "Environment: constant radiance L (grey) or R,G,B, or an equirectangular .hdr/.exr "
                                   "map of radiance (+Y up); it lights the scene (a light of its own) and is the "
                                   "background; empty = none",
                    {}, Apply::Reload});
    v(environmentRotation, {"environment-rotation", "Turns the environment about +Y, right-handed (at 90 the map's "
                                                    "centre column looks along -X)",
                            "degrees", Apply::Live},
      settings::Range<float>{-360.0f, 360.0f});
    v(environmentIntensity, {"environment-intensity", "Multiplies the environment's radiance (its light and background)",
                             {}, Apply::Live},
      settings::Range<float>{0.0f, 1.0e6f});
    v(environmentVisible, {"environment-visible", "Show the environment where primary rays miss (off: black background; "
                                                  "it lights the scene either way)",
                           {}, Apply::Live});
    v(environmentSampling, {"environment-sampling", "Environment directions: importance (the map's texel table) or "
                                                    "uniform over the sphere (for comparisons)",
                            {}, Apply::Reload},
      settings::Choices<scene::EnvironmentSampling>(kEnvironmentSamplingChoices));
    v(camera, {"camera", "glTF camera index (-1: the first camera, else one framing the scene)", {}, Apply::Reload},
      settings::Range<int32_t>{-1, 1 << 20});
    v(cameraPath, {"camera-path", "Camera motion: a JSON keyframe file, or 'orbit'; empty = still", {}, Apply::Reload});
    v(allowOutsideUris, {"allow-outside-uris", "Let the scene's buffer and image URIs name files outside its folder "
                                               "(by default they must stay inside it)",
                         {}, Apply::Reload});
  }
  bool operator==(const SceneOptions&) const = default;
};

// Whether going from `before` to `after` needs the scene loaded again: a SceneOptions setting
// other than the Apply::Live ones differs.
bool sceneReloadNeeded(const SceneOptions& before, const SceneOptions& after);

// How a frame is shown (PNG output, the viewer); the renderer does not depend on it.
struct OutputOptions {
  render::Aov aov = render::Aov::Color;
  float exposure = 0.0f;  // stops, for PNG output and the viewer

  template <typename V>
  void visit(V& v) {
    v(aov, {"aov", "Buffer to write or show"}, settings::Choices<render::Aov>(render::kAovChoices));
    v(exposure, {"exposure", "Exposure for PNG output and the viewer", "stops"}, settings::Range<float>{-64.0f, 64.0f});
  }
  bool operator==(const OutputOptions&) const = default;
};

struct FrameSettings {
  SceneOptions scene;
  render::RendererSettings renderer;
  OutputOptions output;

  template <typename V>
  void visit(V& v) {
    v.group("scene", "Scene", scene);
    v.group("renderer", "Renderer", renderer);
    v.group("output", "Output", output);
  }
};

// Device and logging: fixed for the program's run.
struct RunOptions {
  std::string device;
  bool validate = false;
  bool quiet = false;

  template <typename V>
  void visit(V& v) {
    using settings::Apply;
    v(device, {"device", "Vulkan device: index or name substring (see `restir devices`)", {}, Apply::Launch});
    v(validate, {"validate", "Enable the Khronos validation layer; validation errors fail the run", {}, Apply::Launch});
    v(quiet, {"quiet", "Print errors only", {}, Apply::Launch});
  }
};

// `restir render`: renders `frames` frames (or `spp` reference samples) headless and writes the last.
struct RenderCommandOptions {
  FrameSettings frame;
  RunOptions run;
  uint32_t frames = 1;
  uint32_t spp = 64;
  std::string out = "out/render.png";
  std::string stats;  // JSON path, empty = none
  int32_t freezeFrame = -1;  // render every frame as this frame of the camera path and animation (-1 = off)
  bool printSettings = false;

  RenderCommandOptions() {
    frame.renderer.width = 1280;
    frame.renderer.height = 720;
  }
  template <typename V>
  void visit(V& v) {
    using settings::Apply;
    frame.visit(v);
    v(frames, {"frames", "Frames to render; the last one is written", {}, Apply::Launch},
      settings::Range<uint32_t>{1, 1000000});
    v(spp, {"spp", "Reference mode: samples per pixel", {}, Apply::Launch}, settings::Range<uint32_t>{1, 1u << 24});
    v(out, {"out", "Output file: .png (tone-mapped sRGB) or .exr (linear float)", {}, Apply::Launch});
    v(stats, {"stats", "Write per-pass GPU times and the settings (JSON) to this file", {}, Apply::Launch});
    v(freezeFrame, {"freeze-frame", "Render every frame as frame N: its --camera-path camera and animation time, a "
                                    "still view (with --accumulate: a converged reference of frame N of a moving "
                                    "run); -1 = off",
                    {}, Apply::Launch},
      settings::Range<int32_t>{-1, 1000000});
    v(printSettings, {"print-settings", "Print every setting of the frame as command-line flags and exit", {},
                      Apply::Launch});
    run.visit(v);
  }
};

// `restir bench`: `warmup` frames unmeasured, then `frames` measured, per-pass statistics as JSON.
struct BenchCommandOptions {
  FrameSettings frame;
  RunOptions run;
  uint32_t frames = 100;
  uint32_t warmup = 10;
  std::string json = "out/bench.json";
  bool traceLimits = false;  // also measure the bare traces (meta.trace_limits)

  BenchCommandOptions() {
    frame.renderer.width = 1920;
    frame.renderer.height = 1080;
  }
  template <typename V>
  void visit(V& v) {
    using settings::Apply;
    frame.visit(v);
    v(frames, {"frames", "Measured frames", {}, Apply::Launch}, settings::Range<uint32_t>{1, 1000000});
    v(warmup, {"warmup", "Unmeasured frames first", {}, Apply::Launch}, settings::Range<uint32_t>{0, 100000});
    v(json, {"json", "Statistics file (JSON)", {}, Apply::Launch});
    v(traceLimits, {"trace-limits", "Then trace each kind of bare ray (--trace-only primary, shadow, random) as many "
                                    "frames: their rays per second in meta.trace_limits", {}, Apply::Launch});
    run.visit(v);
  }
};

// `restir view`: the interactive viewer (app/viewer/); width and height are the window's.
struct ViewCommandOptions {
  FrameSettings frame;
  RunOptions run;
  uint32_t frames = 0;     // scripted: render this many frames, then exit (0 = interactive)
  std::string screenshot;  // after the frames: the window (PNG) and the linear output (.exr beside it)
  std::string script;      // a file of viewer commands (viewer/script.h), run after the frames
  bool noPanel = false;    // start with the settings panel hidden
  bool noVsync = false;    // present without vertical sync (MAILBOX, else IMMEDIATE); V toggles it

  ViewCommandOptions() {
    frame.renderer.width = 1280;
    frame.renderer.height = 720;
  }
  template <typename V>
  void visit(V& v) {
    using settings::Apply;
    frame.visit(v);
    v(frames, {"frames", "Scripted: render N frames, then exit (0 = interactive)", {}, Apply::Launch},
      settings::Range<uint32_t>{0, 1000000});
    v(screenshot, {"screenshot", "Scripted: then write the window to this .png and the linear output to the .exr "
                                 "beside it", {}, Apply::Launch});
    v(script, {"script", "Run viewer commands from this file (frame, set, key, screenshot, resize, quit)", {},
               Apply::Launch});
    v(noPanel, {"no-panel", "Hide the settings panel (F1 toggles it)", {}, Apply::Launch});
    v(noVsync, {"no-vsync", "Present without waiting for vertical sync (MAILBOX or IMMEDIATE); V toggles it", {},
                Apply::Launch});
    run.visit(v);
  }
};

}  // namespace restir::app
