// The subcommands of the restir executable.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "passes/denoise/denoise_settings.h"
#include "passes/restir/direct_lighting_pass.h"
#include "render/renderer.h"

namespace restir::app {

struct RenderOptions {
  std::string scene = "builtin:default";
  uint32_t width = 1280;
  uint32_t height = 720;
  uint32_t frames = 1;
  std::string out = "out/render.png";
  std::string aov = "color";
  float exposure = 0.0f;
  std::string stats;       // JSON path, empty = none
  int camera = -1;         // glTF camera index, -1 = first camera or a framing camera
  std::string cameraPath;  // JSON keyframes file, "orbit", or empty
  std::string device;
  bool validate = false;
  uint32_t lights = 0;     // builtin:many-lights emissive triangle count (0 = default)
  bool jitter = false;
  bool quiet = false;
  passes::DirectLightingSettings direct;
  bool accumulate = false;
  float historyWeight = 0.8f;  // --history-weight: reprojected accumulation while moving
  std::vector<float> environment;  // --environment: 1 (grey) or 3 (RGB) radiance values; empty = none
  render::RenderMode renderMode = render::RenderMode::Realtime;  // --mode
  passes::IndirectSettings indirect;  // --bounces, --indirect-candidates, --rr-start, --clamp, --indirect
  uint32_t spp = 64;                  // --spp: reference mode's samples per pixel
  uint32_t seed = 0;                  // --seed
  int freezeFrame = -1;               // --freeze-frame: render every frame as this frame (-1 = off; render only)
  passes::DenoiseSettings denoise;
};

// Names of the enum-valued flags, for CLI11's transform and the stats JSON.
template <typename E>
using EnumNames = std::vector<std::pair<std::string, E>>;
inline const EnumNames<passes::DirectMode> kDirectModes = {{"preview", passes::DirectMode::Preview},
                                                           {"uniform", passes::DirectMode::Uniform},
                                                           {"power", passes::DirectMode::Power},
                                                           {"ris", passes::DirectMode::Ris},
                                                           {"restir", passes::DirectMode::Restir}};
inline const EnumNames<passes::ReuseMode> kReuseModes = {{"none", passes::ReuseMode::None},
                                                         {"temporal", passes::ReuseMode::Temporal},
                                                         {"spatial", passes::ReuseMode::Spatial},
                                                         {"spatiotemporal", passes::ReuseMode::Spatiotemporal}};
inline const EnumNames<passes::LightSource> kLightSources = {{"uniform", passes::LightSource::Uniform},
                                                             {"power", passes::LightSource::Power}};
inline const EnumNames<render::RenderMode> kRenderModes = {{"realtime", render::RenderMode::Realtime},
                                                          {"reference", render::RenderMode::Reference}};
inline const EnumNames<passes::BiasMode> kBiasModes = {{"biased", passes::BiasMode::Biased},
                                                       {"unbiased", passes::BiasMode::Unbiased}};
inline const EnumNames<passes::DenoiseMode> kDenoiseModes = {{"none", passes::DenoiseMode::None},
                                                             {"bilateral", passes::DenoiseMode::Bilateral},
                                                             {"svgf", passes::DenoiseMode::Svgf}};
template <typename E>
std::string enumName(const EnumNames<E>& names, E value) {
  for (const auto& [n, v] : names) {
    if (v == value) return n;
  }
  return "?";
}

int runRender(const RenderOptions& options);

// `restir bench`: renders `warmup` frames unmeasured, then options.frames measured frames, and
// writes per-pass GPU-time statistics (median, mean, min, max, p90) as JSON to `json`.
struct BenchOptions {
  RenderOptions render;
  uint32_t warmup = 10;
  std::string json = "out/bench.json";
};
int runBench(const BenchOptions& options);
int runDevices();
// `restir compare`: prints relMSE, RMSE, PSNR, the means and the worst-pixel statistics
// (core/metrics.h); optionally writes the heat map (PNG) and the numbers as JSON.
int runCompare(const std::string& test, const std::string& reference, const std::string& heatmap,
               const std::string& json);

}  // namespace restir::app
