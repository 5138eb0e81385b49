// Frame recording and AOV readback.
#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "core/error.h"
#include "vk/check.h"

namespace restir::render {
namespace {

struct AovInfo {
  const char* name;
  Aov aov;
  passes::GBufferTarget target;
};

const AovInfo kAovs[] = {
    {"color", Aov::Color, passes::GBufferTarget::Color},
    {"position", Aov::Position, passes::GBufferTarget::Position},
    {"albedo", Aov::Albedo, passes::GBufferTarget::Albedo},
    {"normal", Aov::Normal, passes::GBufferTarget::Normal},
    {"geonormal", Aov::GeoNormal, passes::GBufferTarget::GeoNormal},
    {"roughness", Aov::Roughness, passes::GBufferTarget::Normal},
    {"metalness", Aov::Metalness, passes::GBufferTarget::GeoNormal},
    {"depth", Aov::Depth, passes::GBufferTarget::Position},
    {"motion", Aov::Motion, passes::GBufferTarget::Motion},
    {"emission", Aov::Emission, passes::GBufferTarget::Emission},
    {"direct", Aov::Direct, passes::GBufferTarget::Count},
    {"shadowed", Aov::Shadowed, passes::GBufferTarget::Count},
    {"reservoir-m", Aov::ReservoirM, passes::GBufferTarget::Count},
    {"reservoir-w", Aov::ReservoirW, passes::GBufferTarget::Count},
    {"indirect", Aov::Indirect, passes::GBufferTarget::Count},
    {"variance", Aov::Variance, passes::GBufferTarget::Count},
    {"denoised", Aov::Denoised, passes::GBufferTarget::Count},
};

const AovInfo& info(Aov aov) {
  for (const auto& a : kAovs) {
    if (a.aov == aov) return a;
  }
  return kAovs[0];
}

// The R2 low-discrepancy sequence (Roberts 2018), centred on zero.
glm::vec2 jitterOf(uint32_t frameIndex) {
  const double g = 1.32471795724474602596;
  double x = std::fmod(0.5 + double(frameIndex) / g, 1.0);
  double y = std::fmod(0.5 + double(frameIndex) / (g * g), 1.0);
  return glm::vec2(float(x) - 0.5f, float(y) - 0.5f);
}

}  // namespace

Aov parseAov(const std::string& name) {
  for (const auto& a : kAovs) {
    if (name == a.name) return a.aov;
  }
  std::string all;
  for (const auto& a : kAovs) all += std::string(all.empty() ? "" : ", ") + a.name;
  throw Error(fmt::format("--aov: unknown AOV '{}' (one of: {})", name, all), 2);
}

std::vector<std::string> aovNames() {
  std::vector<std::string> names;
  for (const auto& a : kAovs) names.push_back(a.name);
  return names;
}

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

Renderer::Renderer(const vk::Context& ctx, const scene::Scene& scene, const RendererSettings& settings)
    : m_ctx(ctx),
      m_settings(settings),
      m_scene(ctx, scene),
      m_timer(ctx),
      m_gbuffer(ctx, m_scene, settings.width, settings.height),
      m_composite(ctx, m_gbuffer),
      m_direct(ctx, m_scene, m_gbuffer, m_composite.lightingImage()),
      m_indirect(ctx, m_scene, m_gbuffer, m_direct, m_composite.lightingImage()) {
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

void Renderer::prepareDenoiser() {
  const passes::DenoiseMode mode = m_settings.denoise.mode;
  if (mode == passes::DenoiseMode::Bilateral && !m_bilateral) {
    m_bilateral = std::make_unique<passes::BilateralPass>(m_ctx, m_gbuffer, m_composite.lightingImage());
  }
  if (mode == passes::DenoiseMode::Svgf && !m_svgf) {
    m_svgf = std::make_unique<passes::SvgfPass>(m_ctx, m_gbuffer, m_composite.lightingImage());
  }
  if (m_svgf && mode != passes::DenoiseMode::Svgf) m_svgf->resetHistory();  // its history went stale
}

bool Renderer::cameraCut(const shared::CameraData& previous, const shared::CameraData& current) const {
  const float cosAngle = glm::dot(previous.forward, current.forward);
  return glm::length(current.position - previous.position) > m_settings.denoise.cutDistance * m_sceneDiagonal ||
         cosAngle < std::cos(glm::radians(m_settings.denoise.cutAngleDegrees));
}

Renderer::~Renderer() {
  vkDeviceWaitIdle(m_ctx.device());
  vkDestroyFence(m_ctx.device(), m_fence, nullptr);
  vkDestroyCommandPool(m_ctx.device(), m_pool, nullptr);
}

void Renderer::recordSceneAndGBuffer(const FrameInput& input, const shared::FrameConstants& frame) {
  vk::check(vkResetCommandBuffer(m_cmd, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  vk::check(vkBeginCommandBuffer(m_cmd, &begin), "vkBeginCommandBuffer");
  m_timer.beginFrame(m_cmd);
  m_timer.begin(m_cmd, "tlas");
  m_scene.recordUpdate(m_cmd, input.frame);
  m_timer.end(m_cmd);
  m_timer.begin(m_cmd, "gbuffer");
  m_gbuffer.record(m_cmd, frame);
  m_timer.end(m_cmd);
}

void Renderer::submitAndCollect() {
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &m_cmd;
  vk::check(vkResetFences(m_ctx.device(), 1, &m_fence), "vkResetFences");
  vk::check(vkQueueSubmit(m_ctx.queue(), 1, &submit, m_fence), "vkQueueSubmit");
  vk::check(vkWaitForFences(m_ctx.device(), 1, &m_fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  m_timer.collect();
}

void Renderer::applySettings(const RendererSettings& settings) {
  if (settings.width != m_settings.width || settings.height != m_settings.height) {
    throw Error("Renderer::applySettings: the size cannot change (make a new Renderer)");
  }
  m_settings = settings;
  m_accumulated = 0;
  m_accumulationHistory = false;  // accumulated under the old settings
}

void Renderer::render(const FrameInput& input) {
  if (m_settings.mode == RenderMode::Reference) {
    renderReference(input, referenceBatchSize());
    return;
  }
  prepareDenoiser();
  shared::FrameConstants frame{};
  frame.camera = toCameraData(input.camera, m_settings.width, m_settings.height);
  frame.prevCamera = toCameraData(input.prevCamera, m_settings.width, m_settings.height);
  frame.resolution = glm::vec2(float(m_settings.width), float(m_settings.height));
  frame.jitter = m_settings.jitter ? jitterOf(input.frameIndex) : glm::vec2(0.0f);
  frame.frameIndex = input.frameIndex;
  frame.environment = m_scene.scene().environment;

  recordSceneAndGBuffer(input, frame);

  // Accumulate while nothing moves (same camera, no animated instances): a running mean;
  // while something moves: reprojected exponential accumulation. Camera cuts and
  // resetHistory() drop every history.
  // (The first frame is still when it says its camera did not move.)
  const bool still = (!m_rendered || std::memcmp(&frame.camera, &m_lastCamera, sizeof(m_lastCamera)) == 0) &&
                     std::memcmp(&frame.prevCamera, &frame.camera, sizeof(m_lastCamera)) == 0 && !m_scene.hasMotion();
  const bool cut = m_resetHistory || (m_rendered && cameraCut(m_lastCamera, frame.camera));
  m_resetHistory = false;
  if (!m_settings.accumulate || !still) m_accumulated = 0;
  shared::CompositeConstants accumulation{};
  if (m_settings.accumulate && still) {
    accumulation.accumulateMode = shared::kAccumulateMean;
    accumulation.accumulatedFrames = m_accumulated;
  } else if (m_settings.accumulate && m_settings.historyWeight > 0.0f) {
    const float w = std::clamp(m_settings.historyWeight, 0.0f, 0.99f);
    accumulation.accumulateMode = shared::kAccumulateReprojected;
    accumulation.historyValid = m_accumulationHistory && m_gbuffer.hasPrevious() && !cut ? 1u : 0u;
    accumulation.maxHistory = 1.0f / (1.0f - w);
    accumulation.depthTolerance = m_settings.denoise.svgf.depthTolerance;
    accumulation.normalCosTolerance = std::cos(m_settings.denoise.svgf.normalToleranceDegrees * 3.14159265358979f / 180.0f);
  }
  if (m_settings.direct.mode != passes::DirectMode::Preview) {
    // With indirect paths, direct lighting combines light sampling (shade) with the first BRDF
    // ray of the indirect pass by MIS.
    passes::DirectLightingSettings direct = m_settings.direct;
    direct.bsdfMis = m_settings.indirect.active();
    m_direct.record(m_cmd, m_timer, input.frameIndex, direct);
    const shared::DirectLightingConstants directConstants = m_direct.constantsFor(direct);
    if (m_settings.indirect.active()) m_timer.begin(m_cmd, "indirect");
    m_indirect.record(m_cmd, input.frameIndex, m_settings.indirect,
                      m_settings.direct.lambertOnly ? shared::kLobeDiffuse : shared::kLobesAll, m_settings.seed,
                      direct.bsdfMis ? directConstants.source : shared::kInvalidLight, directConstants.misLightBoost);
    if (m_settings.indirect.active()) m_timer.end(m_cmd);
    const vk::Image* lighting = &m_composite.lightingImage();
    const passes::DenoiseMode denoise = m_settings.denoise.mode;
    if (denoise == passes::DenoiseMode::Bilateral) {
      m_timer.begin(m_cmd, "denoise");
      m_bilateral->record(m_cmd, m_settings.denoise.bilateral);
      m_timer.end(m_cmd);
      lighting = &m_bilateral->output();
    } else if (denoise == passes::DenoiseMode::Svgf) {
      if (cut) m_svgf->resetHistory();
      m_timer.begin(m_cmd, "svgf");
      m_svgf->record(m_cmd, m_settings.denoise.svgf);
      m_timer.end(m_cmd);
      lighting = &m_svgf->output();
    }
    m_timer.begin(m_cmd, "composite");
    m_composite.record(m_cmd, *lighting, accumulation);
    m_timer.end(m_cmd);
  }
  m_accumulationHistory = accumulation.accumulateMode != shared::kAccumulateOff &&
                          m_settings.direct.mode != passes::DirectMode::Preview;
  m_lastCamera = frame.camera;
  m_rendered = true;
  vk::check(vkEndCommandBuffer(m_cmd), "vkEndCommandBuffer");

  submitAndCollect();
  if (accumulation.accumulateMode == shared::kAccumulateMean) ++m_accumulated;
}

uint32_t Renderer::referenceBatchSize() const {
  const uint64_t pixels = uint64_t(m_settings.width) * m_settings.height;
  return uint32_t(std::clamp<uint64_t>(shared::kReferencePathsPerDispatch / std::max<uint64_t>(pixels, 1), 1,
                                       shared::kMaxReferenceBatch));
}

void Renderer::renderReference(const FrameInput& input, uint32_t samples) {
  if (!m_reference) m_reference = std::make_unique<passes::ReferencePass>(m_ctx, m_scene, m_gbuffer, m_direct);
  shared::FrameConstants frame{};
  frame.camera = toCameraData(input.camera, m_settings.width, m_settings.height);
  frame.prevCamera = frame.camera;
  frame.resolution = glm::vec2(float(m_settings.width), float(m_settings.height));
  frame.frameIndex = input.frameIndex;
  frame.environment = m_scene.scene().environment;
  if (m_rendered && std::memcmp(&frame.camera, &m_lastCamera, sizeof(m_lastCamera)) != 0) m_reference->reset();
  recordSceneAndGBuffer(input, frame);  // the G-buffer also gives the reference pass its frame constants
  m_timer.begin(m_cmd, "reference");
  m_reference->record(m_cmd, samples, m_settings.indirect,
                      m_settings.direct.lambertOnly ? shared::kLobeDiffuse : shared::kLobesAll, m_settings.seed);
  m_timer.end(m_cmd);
  vk::check(vkEndCommandBuffer(m_cmd), "vkEndCommandBuffer");
  submitAndCollect();
  m_lastCamera = frame.camera;
  m_rendered = true;
}

ImageF Renderer::readbackTarget(passes::GBufferTarget target) const { return readbackImage(m_gbuffer.target(target)); }

ImageF Renderer::readbackImage(const vk::Image& image) const {
  const uint32_t w = image.width(), h = image.height();
  vk::Buffer staging(m_ctx, VkDeviceSize(w) * h * 16, VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUsage::Readback,
                     "readback");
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
  ImageF raw(w, h);
  std::memcpy(raw.rgba.data(), staging.mapped(), raw.rgba.size() * sizeof(float));
  return raw;
}

ImageF Renderer::readback(Aov aov) const {
  if (aov == Aov::Variance || aov == Aov::Denoised) {
    const passes::DenoiseMode mode = m_settings.denoise.mode;
    const bool bilateral = mode == passes::DenoiseMode::Bilateral && m_bilateral;
    const bool svgf = mode == passes::DenoiseMode::Svgf && m_svgf;
    const vk::Image& denoised = bilateral ? m_bilateral->output()
                                : svgf    ? m_svgf->output()
                                          : m_composite.lightingImage();
    ImageF raw = aov == Aov::Denoised ? readbackImage(denoised)
                 : svgf               ? readbackImage(m_svgf->varianceImage())
                                      : ImageF(m_settings.width, m_settings.height);
    for (size_t p = 0; p < size_t(raw.width) * raw.height; ++p) {
      if (aov == Aov::Variance) raw.rgba[p * 4 + 1] = raw.rgba[p * 4 + 2] = raw.rgba[p * 4 + 0];
      raw.rgba[p * 4 + 3] = 1.0f;
    }
    return raw;
  }
  if (info(aov).target == passes::GBufferTarget::Count) {
    ImageF raw = readbackImage(aov == Aov::Direct     ? m_direct.directImage()
                               : aov == Aov::Indirect ? m_indirect.indirectImage()
                                                      : m_direct.debugImage());
    const int channel = aov == Aov::Shadowed ? 0 : aov == Aov::ReservoirM ? 1 : aov == Aov::ReservoirW ? 2 : -1;
    for (size_t p = 0; p < size_t(raw.width) * raw.height; ++p) {
      if (channel >= 0) {
        const float v = raw.rgba[p * 4 + size_t(channel)];
        raw.rgba[p * 4 + 0] = raw.rgba[p * 4 + 1] = raw.rgba[p * 4 + 2] = v;
      }
      raw.rgba[p * 4 + 3] = 1.0f;
    }
    return raw;
  }
  ImageF raw = readbackTarget(info(aov).target);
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
