// The pass interface. A pass is one folder under src/passes/: its class (deriving from Pass),
// its shaders and its _io.h. It is built from PassResources (the device, the scene with its
// lights, the G-buffer and the frame's shared images), declares what it reads and writes, and
// records its work for a frame into FrameContext's command buffer, timing itself with the
// context's timer. The Renderer (src/frame/renderer.cpp) holds the frame as a list of passes,
// records those enabled in order and places a barrier between them.
#pragma once

#include <string_view>
#include <vector>

#include "render/gbuffer.h"
#include "render/gpu_scene.h"
#include "render/gpu_timer.h"
#include "shared/bindings.h"

namespace restir::render {

struct RendererSettings;  // src/frame/renderer_settings.h: every pass's settings, grouped

// The frame's shared resources, by what they hold: what passes declare they read and write.
enum class Resource : uint32_t {
  Tlas,         // the TLAS and instance records with this frame's transforms
  GBuffer,      // this frame's G-buffer targets and frame constants (GBuffer::currentSet)
  PrevGBuffer,  // last frame's surfaces (history: never written during a frame)
  Lighting,     // FrameImages::lighting
  DirectAov,    // FrameImages::direct
  IndirectAov,  // FrameImages::indirect
  Denoised,     // a denoiser's output, which composite reads instead of the lighting
  Color,        // the G-buffer's colour target: the beauty image
};
const char* resourceName(Resource r);

struct PassIo {
  std::vector<Resource> reads;
  std::vector<Resource> writes;
};

// Which AOV-only images the caller asked for (what Renderer's constructor is given): an image
// nobody asked for is a 1 x 1 placeholder that its shaders do not write (they store only inside
// imageSize), so a frame does not carry the memory of debug views it never shows.
struct AovImages {
  bool direct = true;       // FrameImages::direct: AOV "direct"
  bool indirect = true;     // FrameImages::indirect: AOV "indirect"
  bool directDebug = true;  // DirectLightingPass::debugImage: AOVs "shadowed", "reservoir-m", "reservoir-w"
  bool giDebug = true;      // RestirGiPass::debugImage: AOVs "gi-reservoir-m", "gi-reservoir-w", "gi-sample-distance", "gi-sample-radiance"
  bool variance = true;     // SvgfPass::varianceImage: AOV "variance"
  static AovImages none() { return {false, false, false, false, false}; }
};

// The render-size images several passes share (rgba16f storage images, GENERAL layout), owned by
// the Renderer so that no pass depends on another for them. Radiance is stored as half floats
// (largest finite 65504; writers clamp to it, so a firefly cannot become an infinity).
class FrameImages {
 public:
  FrameImages(const vk::Context& ctx, uint32_t width, uint32_t height, const AovImages& aovs);
  const vk::Image& lighting() const { return m_lighting; }  // reflected radiance: direct writes it, indirect adds to it; no emission
  const vk::Image& direct() const { return m_direct; }      // AOV "direct": this frame's direct lighting (1 x 1 unless asked for)
  const vk::Image& indirect() const { return m_indirect; }  // AOV "indirect": this frame's paths of 2+ reflections (1 x 1 unless asked for)
  uint64_t bytes() const;

 private:
  vk::Image m_lighting, m_direct, m_indirect;
};

// What every pass is built from.
struct PassResources {
  const vk::Context& ctx;
  const GpuScene& scene;
  const GBuffer& gbuffer;
  const FrameImages& images;
  AovImages aovs;  // the AOV-only images to allocate (the others are 1 x 1 placeholders)

  // The set layouts of a pass's pipelines, in kSet* order: scene, G-buffer, previous G-buffer,
  // then the pass's own when it has one.
  std::vector<VkDescriptorSetLayout> setLayouts(VkDescriptorSetLayout pass = VK_NULL_HANDLE) const;
  // The sets to bind for this frame, in the same order.
  std::vector<VkDescriptorSet> sets(VkDescriptorSet pass = VK_NULL_HANDLE) const;
  uint32_t width() const { return gbuffer.width(); }
  uint32_t height() const { return gbuffer.height(); }
};

// How the direct-lighting pass's light samples combine with the indirect pass's first BRDF ray
// (multiple importance sampling of the one-reflection paths): derived once per frame from the
// settings, read by both passes, so the two sides use the same weights.
struct DirectMis {
  bool enabled = false;                     // the indirect pass runs: shade weights light samples by the power heuristic
  uint32_t source = 0xFFFFFFFFu;            // the light samples' source distribution (kSource*); kInvalidLight when off
  float lightBoost = 1.0f;                  // DirectLightingSettings::misLightBoost
};

// One frame as the passes see it.
struct FrameContext {
  VkCommandBuffer cmd;
  GpuTimer& timer;
  const RendererSettings& settings;
  uint32_t frameIndex;        // counts rendered frames: seeds the random streams
  float animationTime = 0.0f; // in frames: instance transforms are evaluated at this time
  bool still = false;         // camera and instances as last frame: accumulation keeps a running mean
  bool historyCut = false;    // camera cut or Renderer::resetHistory(): temporal filters restart
  DirectMis directMis;
  uint32_t referenceSamples = 0;            // reference mode: samples per pixel this frame adds
  const vk::Image* composited = nullptr;    // what composite reads: FrameImages::lighting, or a denoiser's output
};

class Pass {
 public:
  virtual ~Pass() = default;
  virtual std::string_view name() const = 0;
  // Whether the pass runs this frame; a pass of the frame list that does not is told by skipped().
  virtual bool enabled(const RendererSettings& settings) const = 0;
  virtual PassIo io() const = 0;
  virtual void record(FrameContext& frame) = 0;
  virtual void skipped() {}
  // Forget temporal state (a new renderer size, a camera cut the front end knows of).
  virtual void resetHistory() {}
};

}  // namespace restir::render
