// The Renderer: the frame as a list of passes (src/passes/*, render/pass.h) over the resources
// it owns (the GPU scene with its lights, the G-buffer, the shared frame images), recorded in
// order with a barrier between passes and GPU timestamps inside each. Headless and viewer front
// ends both drive it.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
#include "frame/aov.h"
#include "frame/renderer_settings.h"
#include "core/stats.h"
#include "passes/composite/composite_pass.h"
#include "passes/denoise/bilateral_pass.h"
#include "passes/denoise/svgf_pass.h"
#include "passes/gbuffer/gbuffer_pass.h"
#include "passes/indirect/indirect_pass.h"
#include "passes/reference/reference_pass.h"
#include "passes/restir/direct_lighting_pass.h"
#include "passes/restir_gi/restir_gi_pass.h"
#include "passes/trace_only/trace_only_pass.h"
#include "render/gbuffer.h"
#include "render/gpu_scene.h"
#include "render/gpu_timer.h"
#include "render/pass.h"
#include "scene/scene.h"

namespace restir::render {

struct FrameInput {
  scene::Camera camera;
  scene::Camera prevCamera;  // the camera of the frame before (equal to camera on the first frame)
  float frame = 0.0f;        // animation time, in frames
  uint32_t frameIndex = 0;   // counts rendered frames
};

shared::CameraData toCameraData(const scene::Camera& camera, uint32_t width, uint32_t height);

// A pass of the frame with what it declares, as Renderer::frameGraph() lists them.
struct FramePassInfo {
  std::string name;
  PassIo io;
};

// Throws restir::Error naming the pass when a pass reads a resource no earlier pass of the frame
// wrote (last frame's G-buffer is history and always readable; the denoised image is read only
// when a denoiser ran before).
void checkFrameOrder(const std::vector<FramePassInfo>& frame);

class Renderer {
 public:
  // `aovs`: the AOV-only images to allocate (aovImagesFor: only what a front end will read back;
  // the default keeps them all). readback() of an AOV whose image was not allocated throws.
  Renderer(const vk::Context& ctx, const scene::Scene& scene, const RendererSettings& settings,
           const AovImages& aovs = AovImages{});
  ~Renderer();

  // Changes settings that need no new resources (everything but width and height, which
  // need a new Renderer); restarts accumulation.
  void applySettings(const RendererSettings& settings);

  // The environment's rotation, intensity or visibility changed in the scene this Renderer was
  // built from (it reads that Scene by reference; app::applyEnvironmentLive changes them):
  // rewrites the GPU's environment description, its light record and the light power table
  // (GpuScene::updateEnvironment), and drops every pass's history and accumulation, so the
  // next frame is the one a new Renderer would render. The maps, tables, geometry and pipelines
  // stay. Returns false, changing nothing, when the environment's light appears or vanishes
  // (intensity to or from 0): make a new Renderer then.
  bool updateEnvironment();

  // Records, submits and waits for one frame; timings are appended to timings().
  void render(const FrameInput& input);
  // Reference mode: adds `samples` paths per pixel to the running mean in the colour target (a
  // camera different from the last call's restarts it). render() calls it with referenceBatchSize().
  void renderReference(const FrameInput& input, uint32_t samples);
  uint32_t referenceSamples() const { return m_reference.samples(); }
  uint32_t referenceBatchSize() const;

  // Copies an AOV to the CPU: raw values (EXR); `displayAov` maps it for PNG viewing.
  ImageF readback(Aov aov) const;
  // One G-buffer target decoded from its packed storage (shared/gbuffer_pack.h) into the four
  // float channels render/gbuffer.h lists for GBufferTarget.
  ImageF readbackTarget(GBufferTarget target) const;
  // Any colour image the renderer owns (GENERAL layout; rgba32f or rgba16f), as floats.
  ImageF readbackImage(const vk::Image& image) const;

  // The beauty image (rgba16f storage image, GENERAL layout between frames): what a viewer
  // presents. Valid until the Renderer is destroyed.
  const vk::Image& outputImage() const { return m_gbuffer.colorTarget(); }

  enum class Frame { Realtime, Reference, TraceOnly };
  // A frame's passes in recording order: each pass's name and declared reads and writes.
  // Checked at construction: a pass reads only what an earlier pass of its frame wrote, or last
  // frame's history.
  std::vector<FramePassInfo> frameGraph(Frame frame = Frame::Realtime) const;
  // --trace-only: the bare-trace pass's output (x > 0 where a ray was traced).
  const vk::Image& traceOnlyImage() const { return m_traceOnly.output(); }

  // Ray counting (shared/ray_counters.h): while on, every ray a frame traces is counted in its
  // pass's slot, at the cost of one atomic per ray (time frames with it off).
  void setRayCounting(bool on) { m_countRays = on; }
  // The rays traced since the last call (or construction) by the timing scope of the pass that
  // traced them (the bare traces as "trace-only"), slots with none left out; zeroes the counters.
  std::map<std::string, uint64_t> takeRayCounts();

  const std::vector<PassTiming>& timings() const { return m_timer.history(); }
  void clearTimings() { m_timer.clearHistory(); }
  const GpuScene& gpuScene() const { return m_scene; }
  const passes::SvgfPass* svgfPass() const { return m_svgf.allocated() ? &m_svgf : nullptr; }  // null until SVGF first runs
  // The accumulation image of the last accumulating frame (rgb mean, a frames of history).
  const vk::Image& accumulationImage() const { return m_composite.accumulationImage(); }
  uint32_t accumulatedFrames() const { return m_composite.accumulatedFrames(); }
  // Drops the temporal history (denoiser, accumulation) before the next frame: a camera cut the
  // front end knows of; jumps beyond DenoiseSettings::cutDistance / cutAngleDegrees are detected anyway.
  void resetHistory() { m_resetHistory = true; }
  const RendererSettings& settings() const { return m_settings; }

 private:
  // Records `passes` (those enabled) into m_cmd after the G-buffer's frame began, each followed
  // by a barrier, then submits, waits and collects the timestamps.
  void recordAndSubmit(const std::vector<Pass*>& passes, FrameContext& frame, const shared::FrameConstants& constants);
  // Whether the camera jumped (DenoiseSettings::cutDistance / cutAngleDegrees) between frames.
  bool cameraCut(const shared::CameraData& previous, const shared::CameraData& current) const;
  shared::FrameConstants frameConstants(const FrameInput& input, bool jitter) const;
  std::vector<FramePassInfo> describe(const std::vector<Pass*>& passes) const;
  // An image's texels as 32-bit words (1, 2 or 4 a texel, by format).
  std::vector<uint32_t> readbackWords(const vk::Image& image) const;

  const vk::Context& m_ctx;
  RendererSettings m_settings;
  AovImages m_aovs;
  GpuScene m_scene;
  GpuTimer m_timer;
  GBuffer m_gbuffer;
  FrameImages m_images;
  PassResources m_resources;
  std::unique_ptr<Pass> m_sceneUpdate;  // the TLAS rebuild, timer scope "tlas"
  passes::GBufferPass m_gbufferPass;
  passes::DirectLightingPass m_direct;
  passes::IndirectPass m_indirect;
  passes::RestirGiPass m_restirGi;
  passes::BilateralPass m_bilateral;
  passes::SvgfPass m_svgf;
  passes::CompositePass m_composite;
  passes::ReferencePass m_reference;
  passes::TraceOnlyPass m_traceOnly;
  std::vector<Pass*> m_realtimeFrame;   // the real-time frame, in order
  std::vector<Pass*> m_referenceFrame;  // the reference frame, in order
  std::vector<Pass*> m_traceFrame;      // --trace-only: the bare traces
  bool m_resetHistory = false;
  bool m_countRays = false;
  float m_sceneDiagonal = 1.0f;  // of the scene's bounds: DenoiseSettings::cutDistance's unit
  shared::CameraData m_lastCamera{};  // to detect camera changes
  bool m_rendered = false;
  VkCommandPool m_pool = VK_NULL_HANDLE;
  VkCommandBuffer m_cmd = VK_NULL_HANDLE;
  VkFence m_fence = VK_NULL_HANDLE;
};

// Maps a raw AOV to a viewable image (normals to 0.5 n + 0.5, depth normalised by its maximum,
// motion as 0.5 + offset / 16 px, scalars as grey).
ImageF displayAov(Aov aov, const ImageF& raw);

}  // namespace restir::render
