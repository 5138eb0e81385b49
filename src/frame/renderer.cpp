// The frames as lists of passes, their recording and submission, and AOV readback.
#include "frame/renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "core/error.h"
#include "shared/gbuffer_pack.h"
#include "shared/ray_counters.h"
#include "vk/check.h"

namespace restir::render {
namespace {

// The G-buffer target an AOV reads (Count: an image of a pass instead).
GBufferTarget targetOf(Aov aov) {
  switch (aov) {
    case Aov::Color: return GBufferTarget::Color;
    case Aov::Position:
    case Aov::Depth: return GBufferTarget::Position;
    case Aov::Albedo: return GBufferTarget::Albedo;
    case Aov::Normal:
    case Aov::Roughness: return GBufferTarget::Normal;
    case Aov::GeoNormal:
    case Aov::Metalness: return GBufferTarget::GeoNormal;
    case Aov::Motion: return GBufferTarget::Motion;
    case Aov::Emission: return GBufferTarget::Emission;
    default: return GBufferTarget::Count;
  }
}

// The R2 low-discrepancy sequence (Roberts 2018), centred on zero.
glm::vec2 jitterOf(uint32_t frameIndex) {
  const double g = 1.32471795724474602596;
  double x = std::fmod(0.5 + double(frameIndex) / g, 1.0);
  double y = std::fmod(0.5 + double(frameIndex) / (g * g), 1.0);
  return glm::vec2(float(x) - 0.5f, float(y) - 0.5f);
}

}  // namespace

shared::CameraData toCameraData(const scene::Camera& camera, uint32_t width, uint32_t height) {
  shared::CameraData c{};
  glm::vec3 forward = glm::normalize(camera.forward);
  glm::vec3 right = glm::normalize(glm::cross(forward, camera.up));
  glm::vec3 up = glm::cross(right, forward);
  c.position = camera.position;
  c.forward = forward;
  c.right = right;
  c.up = up;
  c.tanHalfFovY = std::tan(0.5f * camera.yfov);
  c.aspect = float(width) / float(height);
  c.orthographic = camera.orthographic ? 1u : 0u;
  c.orthoHalfHeight = camera.ymag;
  return c;
}

namespace {

// The TLAS and instance records of this frame's transforms (GpuScene::recordUpdate), as the
// frame's first pass.
class SceneUpdatePass : public Pass {
 public:
  explicit SceneUpdatePass(GpuScene& scene) : m_scene(scene) {}
  std::string_view name() const override { return "tlas"; }
  bool enabled(const RendererSettings&) const override { return true; }
  PassIo io() const override { return {{}, {Resource::Tlas}}; }
  void record(FrameContext& frame) override {
    const auto scope = frame.timer.scope(frame.cmd, "tlas");
    m_scene.recordUpdate(frame.cmd, frame.animationTime);
  }

 private:
  GpuScene& m_scene;
};

// Between two passes: every shader or transfer write before is visible to every read after.
void passBarrier(VkCommandBuffer cmd) {
  const VkPipelineStageFlags stages = VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR |
                                      VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT |
                                      VK_PIPELINE_STAGE_ACCELERATION_STRUCTURE_BUILD_BIT_KHR;
  vk::memoryBarrier(cmd, stages,
                    VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_WRITE_BIT |
                        VK_ACCESS_ACCELERATION_STRUCTURE_WRITE_BIT_KHR,
                    stages,
                    VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT |
                        VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_ACCELERATION_STRUCTURE_READ_BIT_KHR);
}

}  // namespace

// A frame is consistent when each pass reads only what an earlier pass of the list writes
// (or history, never written during a frame).
void checkFrameOrder(const std::vector<FramePassInfo>& frame) {
  std::vector<Resource> written;
  for (const FramePassInfo& pass : frame) {
    for (Resource r : pass.io.reads) {
      const bool history = r == Resource::PrevGBuffer;
      const bool optional = r == Resource::Denoised;  // only when a denoiser ran before
      if (!history && !optional && std::find(written.begin(), written.end(), r) == written.end()) {
        throw Error(fmt::format("frame order: pass '{}' reads '{}' before any pass writes it", pass.name,
                                resourceName(r)));
      }
    }
    written.insert(written.end(), pass.io.writes.begin(), pass.io.writes.end());
  }
}

Renderer::Renderer(const vk::Context& ctx, const scene::Scene& scene, const RendererSettings& settings,
                   const AovImages& aovs)
    : m_ctx(ctx),
      m_settings(settings),
      m_aovs(aovs),
      m_scene(ctx, scene),
      m_timer(ctx),
      m_gbuffer(ctx, settings.width, settings.height),
      m_images(ctx, settings.width, settings.height, aovs),
      m_resources{ctx, m_scene, m_gbuffer, m_images, aovs},
      m_sceneUpdate(std::make_unique<SceneUpdatePass>(m_scene)),
      m_gbufferPass(m_resources),
      m_direct(m_resources),
      m_indirect(m_resources),
      m_restirGi(m_resources),
      m_bilateral(m_resources),
      m_svgf(m_resources),
      m_composite(m_resources),
      m_reference(m_resources),
      m_traceOnly(m_resources) {
  m_gbuffer.setInstances(m_scene.instanceRecords());
  // The G-buffer keeps 24 bits of instance and 16 of material slot (shared/gbuffer_pack.h).
  if (scene.instances.size() >= shared::kGBufferMaxInstances || scene.materials.size() >= shared::kGBufferMaxMaterials) {
    throw Error(fmt::format("scene {}: {} instances and {} materials; the G-buffer holds at most {} and {}", scene.source,
                            scene.instances.size(), scene.materials.size(), shared::kGBufferMaxInstances - 1,
                            shared::kGBufferMaxMaterials - 1));
  }
  // The frames, in recording order.
  m_realtimeFrame = {m_sceneUpdate.get(), &m_gbufferPass, &m_direct, &m_indirect, &m_restirGi, &m_bilateral, &m_svgf, &m_composite};
  m_referenceFrame = {m_sceneUpdate.get(), &m_gbufferPass, &m_reference};
  m_traceFrame = {m_sceneUpdate.get(), &m_gbufferPass, &m_traceOnly};
  for (Frame f : {Frame::Realtime, Frame::Reference, Frame::TraceOnly}) checkFrameOrder(frameGraph(f));

  const auto bounds = scene.bounds();
  m_sceneDiagonal = bounds.valid() ? glm::length(bounds.extent()) : 1.0f;
  VkCommandPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  poolInfo.queueFamilyIndex = ctx.queueFamily();
  vk::check(vkCreateCommandPool(ctx.device(), &poolInfo, nullptr, &m_pool), "vkCreateCommandPool");
  VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  alloc.commandPool = m_pool;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  vk::check(vkAllocateCommandBuffers(ctx.device(), &alloc, &m_cmd), "vkAllocateCommandBuffers");
  VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  vk::check(vkCreateFence(ctx.device(), &fenceInfo, nullptr, &m_fence), "vkCreateFence");
}

Renderer::~Renderer() {
  vkDeviceWaitIdle(m_ctx.device());
  vkDestroyFence(m_ctx.device(), m_fence, nullptr);
  vkDestroyCommandPool(m_ctx.device(), m_pool, nullptr);
}

std::vector<FramePassInfo> Renderer::describe(const std::vector<Pass*>& passes) const {
  std::vector<FramePassInfo> infos;
  for (const Pass* p : passes) infos.push_back({std::string(p->name()), p->io()});
  return infos;
}

std::vector<FramePassInfo> Renderer::frameGraph(Frame frame) const {
  return describe(frame == Frame::Reference ? m_referenceFrame : frame == Frame::TraceOnly ? m_traceFrame : m_realtimeFrame);
}

bool Renderer::cameraCut(const shared::CameraData& previous, const shared::CameraData& current) const {
  const float cosAngle = glm::dot(previous.forward, current.forward);
  return glm::length(current.position - previous.position) > m_settings.denoise.cutDistance * m_sceneDiagonal ||
         cosAngle < std::cos(glm::radians(m_settings.denoise.cutAngleDegrees));
}

void Renderer::applySettings(const RendererSettings& settings) {
  if (settings.width != m_settings.width || settings.height != m_settings.height) {
    throw Error("Renderer::applySettings: the size cannot change (make a new Renderer)");
  }
  m_settings = settings;
  m_composite.resetHistory();  // accumulated under the old settings
}

bool Renderer::updateEnvironment() {
  if (!m_scene.updateEnvironment()) return false;
  for (const std::vector<Pass*>* frame : {&m_realtimeFrame, &m_referenceFrame, &m_traceFrame}) {
    for (Pass* pass : *frame) pass->resetHistory();
  }
  m_resetHistory = true;
  return true;
}

shared::FrameConstants Renderer::frameConstants(const FrameInput& input, bool jitter) const {
  shared::FrameConstants frame{};
  frame.camera = toCameraData(input.camera, m_settings.width, m_settings.height);
  frame.prevCamera = toCameraData(input.prevCamera, m_settings.width, m_settings.height);
  frame.resolution = glm::vec2(float(m_settings.width), float(m_settings.height));
  frame.jitter = jitter ? jitterOf(input.frameIndex) : glm::vec2(0.0f);
  frame.frameIndex = input.frameIndex;
  frame.environmentBackground = glm::vec3(m_scene.scene().environmentVisible ? 1.0f : 0.0f);
  frame.countRays = m_countRays ? 1u : 0u;
  return frame;
}

void Renderer::recordAndSubmit(const std::vector<Pass*>& passes, FrameContext& frame,
                               const shared::FrameConstants& constants) {
  vk::check(vkResetCommandBuffer(m_cmd, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  vk::check(vkBeginCommandBuffer(m_cmd, &begin), "vkBeginCommandBuffer");
  m_timer.beginFrame(m_cmd);
  m_gbuffer.beginFrame(m_cmd, constants);
  for (Pass* pass : passes) {
    if (!pass->enabled(m_settings)) {
      pass->skipped();
      continue;
    }
    pass->record(frame);
    passBarrier(m_cmd);
  }
  vk::check(vkEndCommandBuffer(m_cmd), "vkEndCommandBuffer");

  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &m_cmd;
  vk::check(vkResetFences(m_ctx.device(), 1, &m_fence), "vkResetFences");
  vk::check(vkQueueSubmit(m_ctx.queue(), 1, &submit, m_fence), "vkQueueSubmit");
  vk::check(vkWaitForFences(m_ctx.device(), 1, &m_fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  m_timer.collect();
}

void Renderer::render(const FrameInput& input) {
  if (m_settings.mode == RenderMode::Reference) {
    renderReference(input, referenceBatchSize());
    return;
  }
  const shared::FrameConstants constants = frameConstants(input, m_settings.jitter);
  FrameContext frame{m_cmd, m_timer, m_settings, input.frameIndex};
  frame.animationTime = input.frame;
  // Still: the camera did not move (the first frame is still when it says its camera did not
  // move) and no instance is animated. A cut: resetHistory() or a jump of the camera.
  frame.still = (!m_rendered || std::memcmp(&constants.camera, &m_lastCamera, sizeof(m_lastCamera)) == 0) &&
                std::memcmp(&constants.prevCamera, &constants.camera, sizeof(m_lastCamera)) == 0 &&
                !m_scene.hasMotion();
  frame.historyCut = m_resetHistory || (m_rendered && cameraCut(m_lastCamera, constants.camera));
  m_resetHistory = false;
  // With indirect paths, direct lighting combines light sampling (shade) with the first BRDF ray
  // of the indirect pass by MIS.
  frame.directMis.enabled = m_settings.indirect.active();
  frame.directMis.source = frame.directMis.enabled
                               ? m_settings.direct.sourceDistribution(m_scene.lights().hasPowerTable())
                               : shared::kInvalidLight;
  frame.directMis.lightBoost = m_settings.direct.misLightBoost();

  recordAndSubmit(m_settings.traceOnly != passes::TraceOnly::Off ? m_traceFrame : m_realtimeFrame, frame, constants);
  m_lastCamera = constants.camera;
  m_rendered = true;
}

uint32_t Renderer::referenceBatchSize() const {
  const uint64_t pixels = uint64_t(m_settings.width) * m_settings.height;
  return uint32_t(std::clamp<uint64_t>(shared::kReferencePathsPerDispatch / std::max<uint64_t>(pixels, 1), 1,
                                       shared::kMaxReferenceBatch));
}

void Renderer::renderReference(const FrameInput& input, uint32_t samples) {
  FrameInput still = input;
  still.prevCamera = input.camera;
  const shared::FrameConstants constants = frameConstants(still, /*jitter=*/false);
  if (m_rendered && std::memcmp(&constants.camera, &m_lastCamera, sizeof(m_lastCamera)) != 0) m_reference.resetHistory();
  FrameContext frame{m_cmd, m_timer, m_settings, input.frameIndex};
  frame.animationTime = input.frame;
  frame.referenceSamples = samples;
  recordAndSubmit(m_referenceFrame, frame, constants);  // the G-buffer also gives the reference pass its frame constants
  m_lastCamera = constants.camera;
  m_rendered = true;
}

std::vector<uint32_t> Renderer::readbackWords(const vk::Image& image) const {
  const uint32_t w = image.width(), h = image.height();
  uint32_t words = 0;  // 32-bit words per texel
  switch (image.format()) {
    case VK_FORMAT_R32G32B32A32_SFLOAT:
    case VK_FORMAT_R32G32B32A32_UINT: words = 4; break;
    case VK_FORMAT_R16G16B16A16_SFLOAT:
    case VK_FORMAT_R32G32_UINT: words = 2; break;
    case VK_FORMAT_R32_UINT: words = 1; break;
    default: throw Error(fmt::format("readback: image format {} not supported", int(image.format())));
  }
  vk::Buffer staging(m_ctx, VkDeviceSize(w) * h * words * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                     vk::MemoryUsage::Readback, "readback");
  m_ctx.submitAndWait([&](VkCommandBuffer cmd) {
    vk::transitionImage(cmd, image.handle(), VK_IMAGE_LAYOUT_GENERAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
    VkBufferImageCopy region{};
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {w, h, 1};
    vkCmdCopyImageToBuffer(cmd, image.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, staging.handle(), 1, &region);
    vk::transitionImage(cmd, image.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_GENERAL);
    vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                      VK_ACCESS_HOST_READ_BIT);
  });
  std::vector<uint32_t> out(size_t(w) * h * words);
  std::memcpy(out.data(), staging.mapped(), out.size() * sizeof(uint32_t));
  return out;
}

ImageF Renderer::readbackTarget(GBufferTarget target) const {
  if (target == GBufferTarget::Color) return readbackImage(m_gbuffer.colorTarget());
  const uint32_t w = m_gbuffer.width(), h = m_gbuffer.height();
  ImageF out(w, h);
  using namespace shared;
  auto texel4 = [](const std::vector<uint32_t>& words, size_t p) {
    return uvec4(words[p * 4], words[p * 4 + 1], words[p * 4 + 2], words[p * 4 + 3]);
  };
  auto put = [&](size_t p, vec3 v, float a) {
    out.rgba[p * 4 + 0] = v.x;
    out.rgba[p * 4 + 1] = v.y;
    out.rgba[p * 4 + 2] = v.z;
    out.rgba[p * 4 + 3] = a;
  };
  const size_t n = size_t(w) * h;
  if (target == GBufferTarget::Emission) {
    const std::vector<uint32_t> shading = readbackWords(m_gbuffer.image(GBufferImage::Shading));
    for (size_t p = 0; p < n; ++p) {
      const uvec2 t(shading[p * 2], shading[p * 2 + 1]);
      put(p, gbufferShadingEmission(t), float(gbufferShadingMaterialSlot(t)));
    }
    return out;
  }
  if (target == GBufferTarget::Motion) {
    // Rebuilt as gbuffer_access.glsl's gbufferMotion does on the GPU, with the same function.
    const std::vector<uint32_t> surface = readbackWords(m_gbuffer.image(GBufferImage::Surface));
    const std::vector<uint32_t> material = readbackWords(m_gbuffer.image(GBufferImage::Material));
    const vec2 resolution{float(w), float(h)};
    for (size_t p = 0; p < n; ++p) {
      const float depth = gbufferSurfaceDepth(texel4(surface, p));
      const uint instance = gbufferMaterialInstance(uvec2(material[p * 2], material[p * 2 + 1]));
      const bool hit = depth > 0.0f && instance != kGBufferNoInstance;
      const mat4 prevWorldFromWorld = hit ? m_scene.instanceRecord(instance).prevWorldFromWorld : mat4(1.0f);
      const vec2 samplePos(float(p % w) + 0.5f + m_gbuffer.jitter().x, float(p / w) + 0.5f + m_gbuffer.jitter().y);
      const vec2 m = gbufferMotionVector(m_gbuffer.camera(), m_gbuffer.motionCamera(), samplePos, resolution, depth,
                                         prevWorldFromWorld);
      put(p, vec3(m.x, m.y, instance == kGBufferNoInstance ? -1.0f : float(instance)), 0.0f);
    }
    return out;
  }
  if (target == GBufferTarget::Albedo) {
    const std::vector<uint32_t> material = readbackWords(m_gbuffer.image(GBufferImage::Material));
    for (size_t p = 0; p < n; ++p) {
      const uvec2 m(material[p * 2], material[p * 2 + 1]);
      put(p, gbufferMaterialBaseColor(m), gbufferMaterialAlpha(m));
    }
    return out;
  }
  const std::vector<uint32_t> surface = readbackWords(m_gbuffer.image(GBufferImage::Surface));
  const vec2 resolution{float(w), float(h)};
  for (size_t p = 0; p < n; ++p) {
    const uvec4 t = texel4(surface, p);
    const float depth = gbufferSurfaceDepth(t);
    const bool hit = depth > 0.0f;
    switch (target) {
      case GBufferTarget::Position: {
        const vec2 samplePos(float(p % w) + 0.5f + m_gbuffer.jitter().x, float(p / w) + 0.5f + m_gbuffer.jitter().y);
        put(p, hit ? gbufferReconstructPosition(m_gbuffer.camera(), samplePos, resolution, depth) : vec3(0.0f), depth);
        break;
      }
      case GBufferTarget::Normal: put(p, hit ? gbufferSurfaceNormal(t) : vec3(0.0f), gbufferSurfaceRoughness(t)); break;
      default: put(p, hit ? gbufferSurfaceGeoNormal(t) : vec3(0.0f), gbufferSurfaceMetalness(t)); break;
    }
  }
  return out;
}

ImageF Renderer::readbackImage(const vk::Image& image) const {
  const std::vector<uint32_t> words = readbackWords(image);
  ImageF raw(image.width(), image.height());
  switch (image.format()) {
    case VK_FORMAT_R32G32B32A32_SFLOAT: std::memcpy(raw.rgba.data(), words.data(), raw.rgba.size() * sizeof(float)); break;
    case VK_FORMAT_R16G16B16A16_SFLOAT:
      for (size_t i = 0; i < words.size(); ++i) {
        const glm::vec2 v = glm::unpackHalf2x16(words[i]);
        raw.rgba[i * 2] = v.x;
        raw.rgba[i * 2 + 1] = v.y;
      }
      break;
    default: throw Error(fmt::format("readback: image format {} is not a colour image", int(image.format())));
  }
  return raw;
}

std::map<std::string, uint64_t> Renderer::takeRayCounts() {
  // Timing scope of each slot, in shared/ray_counters.h's order.
  static constexpr std::array<const char*, shared::kRayCounterSlots> kScopes = {
      "gbuffer", "initial", "temporal", "spatial", "shade", "indirect", "reference",
      "gi-initial", "gi-temporal", "gi-spatial", "gi-shade", "trace-only"};
  const vk::Buffer& counters = m_scene.rayCounters();
  vk::Buffer staging(m_ctx, counters.size(), VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUsage::Readback,
                     "ray counter readback");
  m_ctx.submitAndWait([&](VkCommandBuffer cmd) {
    vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR, VK_ACCESS_SHADER_WRITE_BIT,
                      VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
    VkBufferCopy region{0, 0, counters.size()};
    vkCmdCopyBuffer(cmd, counters.handle(), staging.handle(), 1, &region);
    vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                      VK_ACCESS_TRANSFER_WRITE_BIT);
    vkCmdFillBuffer(cmd, counters.handle(), 0, VK_WHOLE_SIZE, 0);
    vk::memoryBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                      VK_PIPELINE_STAGE_HOST_BIT | VK_PIPELINE_STAGE_RAY_TRACING_SHADER_BIT_KHR,
                      VK_ACCESS_HOST_READ_BIT | VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
  });
  std::array<uint32_t, shared::kRayCounterSlots> raw{};
  std::memcpy(raw.data(), staging.mapped(), sizeof(raw));
  std::map<std::string, uint64_t> counts;
  for (uint32_t s = 0; s < shared::kRayCounterSlots; ++s) {
    if (raw[s] > 0) counts[kScopes[s]] = raw[s];
  }
  return counts;
}

ImageF Renderer::readback(Aov aov) const {
  const AovImages needed = aovImagesFor(aov);
  if ((needed.direct && !m_aovs.direct) || (needed.indirect && !m_aovs.indirect) ||
      (needed.directDebug && !m_aovs.directDebug) || (needed.giDebug && !m_aovs.giDebug) ||
      (needed.variance && !m_aovs.variance)) {
    throw Error(fmt::format("AOV {}: its image was not allocated (the Renderer was made without it)",
                            settings::formatChoice(aov, settings::Choices<Aov>(kAovChoices))));
  }
  if (aov == Aov::Variance || aov == Aov::Denoised) {
    const passes::DenoiseMode mode = m_settings.denoise.mode;
    const bool bilateral = mode == passes::DenoiseMode::Bilateral && m_bilateral.output().handle() != VK_NULL_HANDLE;
    const bool svgf = mode == passes::DenoiseMode::Svgf && m_svgf.allocated();
    const vk::Image& denoised = bilateral ? m_bilateral.output() : svgf ? m_svgf.output() : m_images.lighting();
    ImageF raw = aov == Aov::Denoised ? readbackImage(denoised)
                 : svgf               ? readbackImage(m_svgf.varianceImage())
                                      : ImageF(m_settings.width, m_settings.height);
    for (size_t p = 0; p < size_t(raw.width) * raw.height; ++p) {
      if (aov == Aov::Variance) raw.rgba[p * 4 + 1] = raw.rgba[p * 4 + 2] = raw.rgba[p * 4 + 0];
      raw.rgba[p * 4 + 3] = 1.0f;
    }
    return raw;
  }
  if (const int channel = giDebugChannel(aov); channel >= 0) {
    // One channel of the GI pass's debug image (aov.h), black until the pass first ran.
    ImageF raw = m_restirGi.allocated() ? readbackImage(m_restirGi.debugImage()) : ImageF(m_settings.width, m_settings.height);
    for (size_t p = 0; p < size_t(raw.width) * raw.height; ++p) {
      const float v = raw.rgba[p * 4 + size_t(channel)];
      raw.rgba[p * 4 + 0] = raw.rgba[p * 4 + 1] = raw.rgba[p * 4 + 2] = v;
      raw.rgba[p * 4 + 3] = 1.0f;
    }
    return raw;
  }
  if (targetOf(aov) == GBufferTarget::Count) {
    ImageF raw = readbackImage(aov == Aov::Direct     ? m_images.direct()
                               : aov == Aov::Indirect ? m_images.indirect()
                                                      : m_direct.debugImage());
    const int channel = directDebugChannel(aov);  // -1: direct and indirect, all channels
    for (size_t p = 0; p < size_t(raw.width) * raw.height; ++p) {
      if (channel >= 0) {
        const float v = raw.rgba[p * 4 + size_t(channel)];
        raw.rgba[p * 4 + 0] = raw.rgba[p * 4 + 1] = raw.rgba[p * 4 + 2] = v;
      }
      raw.rgba[p * 4 + 3] = 1.0f;
    }
    return raw;
  }
  ImageF raw = readbackTarget(targetOf(aov));
  const uint32_t w = raw.width, h = raw.height;

  // Select the channels of AOVs that share a target.
  auto scalar = [&](int channel) {
    for (size_t p = 0; p < size_t(w) * h; ++p) {
      float v = raw.rgba[p * 4 + size_t(channel)];
      raw.rgba[p * 4 + 0] = v;
      raw.rgba[p * 4 + 1] = v;
      raw.rgba[p * 4 + 2] = v;
      raw.rgba[p * 4 + 3] = 1.0f;
    }
  };
  switch (aov) {
    case Aov::Roughness:
    case Aov::Metalness:
    case Aov::Depth: scalar(3); break;
    case Aov::Position:
      for (size_t p = 0; p < size_t(w) * h; ++p) raw.rgba[p * 4 + 3] = raw.rgba[p * 4 + 3] > 0.0f ? 1.0f : 0.0f;
      break;
    case Aov::Normal:
    case Aov::GeoNormal:
    case Aov::Emission:
    case Aov::Color:
      for (size_t p = 0; p < size_t(w) * h; ++p) raw.rgba[p * 4 + 3] = 1.0f;
      break;
    case Aov::Motion:
      for (size_t p = 0; p < size_t(w) * h; ++p) {
        raw.rgba[p * 4 + 2] = 0.0f;
        raw.rgba[p * 4 + 3] = 1.0f;
      }
      break;
    case Aov::Albedo: break;
    default: break;
  }
  return raw;
}

ImageF displayAov(Aov aov, const ImageF& raw) {
  ImageF out = raw;
  const size_t n = size_t(raw.width) * raw.height;
  switch (aov) {
    case Aov::Normal:
    case Aov::GeoNormal:
      for (size_t p = 0; p < n; ++p) {
        for (int c = 0; c < 3; ++c) out.rgba[p * 4 + size_t(c)] = 0.5f * raw.rgba[p * 4 + size_t(c)] + 0.5f;
      }
      break;
    case Aov::Depth:
    case Aov::ReservoirM:
    case Aov::ReservoirW:
    case Aov::GiReservoirM:
    case Aov::GiReservoirW:
    case Aov::GiSampleDistance:
    case Aov::GiSampleRadiance:
    case Aov::Variance: {  // normalised by the image's maximum
      float maxDepth = 0.0f;
      for (size_t p = 0; p < n; ++p) maxDepth = std::max(maxDepth, raw.rgba[p * 4]);
      for (size_t p = 0; p < n; ++p) {
        float d = maxDepth > 0.0f ? raw.rgba[p * 4] / maxDepth : 0.0f;
        for (int c = 0; c < 3; ++c) out.rgba[p * 4 + size_t(c)] = d;
      }
      break;
    }
    case Aov::Motion:
      for (size_t p = 0; p < n; ++p) {
        out.rgba[p * 4 + 0] = 0.5f + raw.rgba[p * 4 + 0] / 16.0f;
        out.rgba[p * 4 + 1] = 0.5f + raw.rgba[p * 4 + 1] / 16.0f;
        out.rgba[p * 4 + 2] = 0.5f;
      }
      break;
    case Aov::Position: {
      scene::Bounds b;
      for (size_t p = 0; p < n; ++p) {
        if (raw.rgba[p * 4 + 3] != 0.0f) b.extend(glm::vec3(raw.rgba[p * 4], raw.rgba[p * 4 + 1], raw.rgba[p * 4 + 2]));
      }
      glm::vec3 ext = b.valid() ? glm::max(b.extent(), glm::vec3(1e-6f)) : glm::vec3(1.0f);
      for (size_t p = 0; p < n; ++p) {
        for (int c = 0; c < 3; ++c) {
          out.rgba[p * 4 + size_t(c)] = b.valid() ? (raw.rgba[p * 4 + size_t(c)] - b.min[c]) / ext[c] : 0.0f;
        }
      }
      break;
    }
    default: break;
  }
  for (size_t p = 0; p < n; ++p) out.rgba[p * 4 + 3] = 1.0f;
  return out;
}

}  // namespace restir::render
