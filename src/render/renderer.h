// The frame: scene update (TLAS), then each pass in order, with GPU timestamps around each.
// Headless and viewer front ends both drive this.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
#include "core/stats.h"
#include "passes/composite/composite_pass.h"
#include "passes/denoise/bilateral_pass.h"
#include "passes/denoise/svgf_pass.h"
#include "passes/gbuffer/gbuffer_pass.h"
#include "passes/indirect/indirect_pass.h"
#include "passes/reference/reference_pass.h"
#include "passes/restir/direct_lighting_pass.h"
#include "render/gpu_scene.h"
#include "render/gpu_timer.h"
#include "scene/scene.h"

namespace restir::render {

// What `--aov` selects: the beauty image or one G-buffer channel.
enum class Aov {
  Color, Position, Albedo, Normal, GeoNormal, Roughness, Metalness, Depth, Motion, Emission,
  Direct,      // direct lighting of the last frame (no emission, not accumulated)
  Shadowed,    // white where the pixel's chosen light sample is occluded
  ReservoirM,  // the final reservoir's confidence M
  ReservoirW,  // the final reservoir's contribution weight W
  Indirect,    // indirect lighting of the last frame (paths of 2+ reflections; not accumulated)
  Variance,    // SVGF's luminance variance (demodulated, before the a-trous levels); black without SVGF
  Denoised,    // the denoiser's output lighting (no emission); the raw lighting with --denoise none
};

// "color", "position", ... ; throws restir::Error(…, 2) for an unknown name.
Aov parseAov(const std::string& name);
std::vector<std::string> aovNames();

// realtime: G-buffer, direct lighting, indirect, composite. reference: the unbiased progressive
// path tracer (passes/reference), each render() adding one batch of samples per pixel.
enum class RenderMode { Realtime, Reference };

struct RendererSettings {
  uint32_t width = 256;
  uint32_t height = 256;
  bool jitter = false;  // sub-pixel jitter of primary rays (a per-frame R2 sequence); off = pixel centres
  passes::DirectLightingSettings direct;
  bool accumulate = false;  // running mean of frames while camera and scene stay still, and
                            // reprojected exponential accumulation while they move
  float historyWeight = 0.8f;  // accumulation while moving: weight of the reprojected history
                               // (0 = none; the frame weight settles at 1 - historyWeight)
  RenderMode mode = RenderMode::Realtime;
  passes::IndirectSettings indirect;  // paths of 2 .. indirect.bounces reflections (also the reference's bounces)
  uint32_t seed = 0;                  // hashed into the path tracers' random streams
  passes::DenoiseSettings denoise;  // filter of the lighting image before composite
};

struct FrameInput {
  scene::Camera camera;
  scene::Camera prevCamera;  // the camera of the frame before (equal to camera on the first frame)
  float frame = 0.0f;        // animation time, in frames
  uint32_t frameIndex = 0;   // counts rendered frames
};

shared::CameraData toCameraData(const scene::Camera& camera, uint32_t width, uint32_t height);

class Renderer {
 public:
  Renderer(const vk::Context& ctx, const scene::Scene& scene, const RendererSettings& settings);
  ~Renderer();

  // Changes settings that need no new resources (everything but width and height, which
  // need a new Renderer); restarts accumulation.
  void applySettings(const RendererSettings& settings);

  // Records, submits and waits for one frame; timings are appended to timings().
  void render(const FrameInput& input);
  // Reference mode: adds `samples` paths per pixel to the running mean in the colour target (a
  // camera different from the last call's restarts it). render() calls it with referenceBatchSize().
  void renderReference(const FrameInput& input, uint32_t samples);
  uint32_t referenceSamples() const { return m_reference ? m_reference->samples() : 0; }
  uint32_t referenceBatchSize() const;

  // Copies an AOV to the CPU: raw values (EXR); `displayAov` maps it for PNG viewing.
  ImageF readback(Aov aov) const;
  // The raw contents of one G-buffer target (all four channels as gbuffer_io.h defines them).
  ImageF readbackTarget(passes::GBufferTarget target) const;
  // Any rgba32f image the renderer owns (GENERAL layout), as it is.
  ImageF readbackImage(const vk::Image& image) const;

  // The beauty image (rgba32f storage image, GENERAL layout between frames): what a viewer
  // presents. Valid until the Renderer is destroyed.
  const vk::Image& outputImage() const { return m_gbuffer.target(passes::GBufferTarget::Color); }

  const std::vector<PassTiming>& timings() const { return m_timer.history(); }
  void clearTimings() { m_timer.clearHistory(); }
  const GpuScene& gpuScene() const { return m_scene; }
  const passes::DirectLightingPass& directLighting() const { return m_direct; }
  const passes::SvgfPass* svgfPass() const { return m_svgf.get(); }  // null until SVGF first runs
  // The accumulation image of the last accumulating frame (rgb mean, a frames of history).
  const vk::Image& accumulationImage() const { return m_composite.accumulationImage(); }
  uint32_t accumulatedFrames() const { return m_accumulated; }
  // Drops the denoiser's temporal history before the next frame (a camera cut the front end
  // knows of; jumps beyond DenoiseSettings::cutDistance / cutAngleDegrees are detected anyway).
  void resetHistory() { m_resetHistory = true; }
  const RendererSettings& settings() const { return m_settings; }

 private:
  // Begins m_cmd and records the TLAS update and the G-buffer (timer scopes "tlas", "gbuffer").
  void recordSceneAndGBuffer(const FrameInput& input, const shared::FrameConstants& frame);
  // Submits m_cmd, waits for it, and collects its timestamps.
  void submitAndCollect();

  // Makes the denoiser pass that settings().denoise selects, on first use (applySettings may
  // switch it).
  void prepareDenoiser();
  // Whether the camera jumped (DenoiseSettings::cutDistance / cutAngleDegrees) between frames.
  bool cameraCut(const shared::CameraData& previous, const shared::CameraData& current) const;

  const vk::Context& m_ctx;
  RendererSettings m_settings;
  GpuScene m_scene;
  GpuTimer m_timer;
  passes::GBufferPass m_gbuffer;
  passes::CompositePass m_composite;
  passes::DirectLightingPass m_direct;
  passes::IndirectPass m_indirect;
  std::unique_ptr<passes::ReferencePass> m_reference;  // made by the first renderReference
  std::unique_ptr<passes::BilateralPass> m_bilateral;  // with DenoiseMode::Bilateral
  std::unique_ptr<passes::SvgfPass> m_svgf;            // with DenoiseMode::Svgf
  bool m_resetHistory = false;
  float m_sceneDiagonal = 1.0f;  // of the scene's bounds: DenoiseSettings::cutDistance's unit
  uint32_t m_accumulated = 0;        // frames in the running mean of a still view
  bool m_accumulationHistory = false; // last frame wrote the accumulation image (either mode)
  shared::CameraData m_lastCamera{};  // to detect camera changes
  bool m_rendered = false;
  VkCommandPool m_pool = VK_NULL_HANDLE;
  VkCommandBuffer m_cmd = VK_NULL_HANDLE;
  VkFence m_fence = VK_NULL_HANDLE;
};

// Maps a raw AOV to a viewable image (normals to 0.5 n + 0.5, depth normalised by its maximum,
// motion as 0.5 + offset / 16 px, scalars as grey).
ImageF displayAov(Aov aov, const ImageF& raw);

// AOVs that hold radiance (colour, emission, direct, indirect, denoised): PNGs and the viewer
// tone-map them (ACES, sRGB); albedo is sRGB-encoded as it is; the rest go through displayAov.
inline bool isRadianceAov(Aov aov) {
  return aov == Aov::Color || aov == Aov::Emission || aov == Aov::Direct || aov == Aov::Indirect ||
         aov == Aov::Denoised;
}

}  // namespace restir::render
