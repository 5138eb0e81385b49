// Spatiotemporal variance-guided filtering (Schied et al. 2017, "Spatiotemporal Variance-Guided
// Filtering: Real-Time Reconstruction for Path-Traced Global Illumination", HPG 2017) of the
// lighting image, demodulated by albedo. Stages, each a compute dispatch:
//   svgf_reproject  temporal accumulation of colour and luminance moments (Section 4.1)
//   svgf_variance   per-pixel variance, spatial 7x7 estimate for short histories (Section 4.2)
//   svgf_atrous x N edge-avoiding a-trous wavelet levels, step 2^i (Section 4.3); level 0's
//                   output is next frame's colour history, the last level writes output()
// Diffuse and specular are filtered together (the lighting image holds their sum).
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "passes/denoise/denoise_io.h"
#include "passes/denoise/denoise_settings.h"
#include "render/pass.h"

namespace restir::passes {

class SvgfPass : public render::Pass {
 public:
  explicit SvgfPass(const render::PassResources& resources);
  ~SvgfPass() override;

  std::string_view name() const override { return "svgf"; }
  bool enabled(const render::RendererSettings& settings) const override;
  render::PassIo io() const override {
    using render::Resource;
    // The lighting image is also SVGF's scratch (denoise_io.h): it is written as well.
    return {{Resource::GBuffer, Resource::PrevGBuffer, Resource::Lighting}, {Resource::Denoised, Resource::Lighting}};
  }
  // Records the stages (timer scope "svgf"; images and pipelines are made on first use) and points
  // FrameContext::composited at output(). History is used when the previous frame ran SVGF with no
  // camera cut or resetHistory() since and the G-buffer has a previous frame.
  void record(render::FrameContext& frame) override;
  void skipped() override { m_historyValid = false; }  // a frame without SVGF: its history went stale
  void resetHistory() override { m_historyValid = false; }

  // rgba16f, GENERAL layout: the denoised lighting (no emission) of the last frame (the last
  // a-trous level's output image: ping or pong).
  const vk::Image& output() const { return *m_output; }
  // rgba32f: x the luminance variance that guided this frame's filter (after the spatial
  // estimate, before the a-trous levels), y the history length in frames (1 x 1 unless the
  // variance AOV was asked for: render::AovImages).
  const vk::Image& varianceImage() const { return m_variance; }
  bool allocated() const { return m_reproject != nullptr; }

 private:
  // Descriptor sets per history parity: [0] for reprojection and variance, [1 + i] for a-trous
  // level i (input and output differ per level).
  static constexpr size_t kSetsPerParity = 1 + shared::kSvgfMaxIterations;
  void allocate(VkCommandBuffer cmd);
  void writeSet(vk::DescriptorSet& set, uint32_t parity, const vk::Image& atrousIn, const vk::Image& atrousOut);
  const vk::Image& lighting() const { return m_resources.images.lighting(); }
  const vk::Image* levelOutput(uint32_t level) const { return level % 2 ? &m_ping : &lighting(); }

  render::PassResources m_resources;
  std::array<vk::Image, 2> m_color;    // colour history (level 0 output), ping-pong by parity
  std::array<vk::Image, 2> m_moments;  // mu_1, sigma (rg16f, shared/denoise.h), ping-pong by parity
  vk::Image m_variance, m_ping;
  const vk::Image* m_output = &m_ping;  // the last level's output image (ping or the lighting image)
  std::array<std::array<vk::DescriptorSet, kSetsPerParity>, 2> m_sets;
  std::unique_ptr<vk::ComputePipeline> m_reproject, m_varianceEstimate, m_atrous;
  uint32_t m_parity = 0;
  bool m_historyValid = false;
};

}  // namespace restir::passes
