// ReSTIR direct lighting (Bitterli et al. 2020): initial RIS, temporal reuse, spatial reuse and
// shading, with the light buffer and reservoirs they share. Stages that trace are raygen
// shaders; the reuse stages are compute shaders unless unbiased weights need visibility.
#pragma once

#include <memory>

#include "passes/gbuffer/gbuffer_pass.h"
#include "passes/restir/restir_io.h"
#include "render/gpu_timer.h"
#include "scene/light_list.h"

namespace restir::passes {

enum class DirectMode {
  Preview,  // no lighting: the G-buffer's headlight preview
  Uniform,  // one light sample, lights chosen uniformly (f / p)
  Power,    // one light sample, lights chosen by power
  Ris,      // RIS over `candidates` samples, no reuse
  Restir,   // RIS + reuse (`reuse`)
};
enum class ReuseMode { None, Temporal, Spatial, Spatiotemporal };
enum class LightSource { Uniform, Power };
enum class BiasMode { Biased, Unbiased };
enum class LightTiles { Off, On, Auto };
enum class NeighborPattern { Random, Spiral };  // restir_io.h kNeighborPattern*
enum class TemporalMis { Confidence, Balance };  // restir_io.h kTemporalMis*

struct DirectLightingSettings {
  DirectMode mode = DirectMode::Restir;
  ReuseMode reuse = ReuseMode::Spatiotemporal;
  LightSource source = LightSource::Power;  // candidate distribution of ris / restir
  BiasMode bias = BiasMode::Biased;
  uint32_t candidates = 32;                 // M of initial sampling
  bool visibilityReuse = true;              // shadow ray on the initial pick (restir only)
  float temporalCap = 20.0f;                // history M <= temporalCap x current M
  float depthThreshold = 0.1f;              // relative depth difference for reuse (0.1 = 10 %)
  float normalThresholdDegrees = 25.0f;     // normal difference for reuse
  uint32_t spatialNeighbors = 5;            // k, at most kMaxSpatialNeighbors
  float spatialRadius = 32.0f;              // pixels
  uint32_t spatialIterations = 1;
  bool spatialFeedback = false;             // feed the spatial output into next frame's history
  // Spatial neighbour offsets: a golden-angle spiral rotated per pixel and frame (stratified over
  // the disk, shared/resampling.h spiralDiskOffset), or independent uniform points (may clump).
  NeighborPattern neighborPattern = NeighborPattern::Spiral;
  // Spatial neighbours (k) of a pixel whose temporal reuse found no history this frame (its M is
  // no more than `candidates`: disocclusion, screen edge, first frame), at most
  // kMaxSpatialNeighbors; 0 = spatialNeighbors everywhere. Only with temporal reuse.
  uint32_t disocclusionNeighbors = 8;
  // Reuse (temporal and spatial): largest absolute difference of perceptual roughness,
  // metalness and each linear base-colour channel (all in [0,1]) between the surfaces; >= 1 off.
  float materialThreshold = 0.25f;
  // Boiling filter on the temporal output (RTXDI): (0, 1], a reservoir whose pHat W exceeds
  // (10 / strength - 9) x the mean of its 16 x 16 pixel group is replaced by this frame's
  // initial reservoir (0.2 = 41 x); 0 = off.
  float boilingFilterStrength = 0.0f;
  // Temporal weights in biased mode: the balance heuristic of the unshadowed targets, or 1/M.
  // (Unbiased mode always uses the balance heuristic, with visibility when it is traced.)
  TemporalMis temporalMis = TemporalMis::Balance;
  // Spatial: factor (0, 1] on each neighbour's confidence (its M) in the pairwise MIS weights
  // where the pixel's own reservoir has temporal history (M > candidates; without history the
  // neighbours count in full); the canonical reservoir keeps its own. Any factor keeps the
  // weights summing to one (unbiased). 1 weighs a neighbour like the pixel itself; 0.2 makes 5
  // neighbours together count as much as the pixel's own converged reservoir, so it is not
  // outvoted by neighbours whose targets differ (measured: docs/restir.md).
  float neighborConfidence = 0.2f;
  bool lambertOnly = false;                 // diffuse lobe only, in target and shading
  // Set by the renderer when the indirect pass runs: shade weights its light samples by the
  // power heuristic and the indirect pass's first BRDF ray adds the other half (shade.rgen).
  bool bsdfMis = false;
  LightTiles lightTiles = LightTiles::Auto;  // presample candidates into light tiles (restir_io.h)
  uint32_t lightTileCount = 128;            // tiles per frame
  uint32_t lightTileSize = 1024;            // lights per tile

  // Auto presamples only when the lights outnumber the tile entries: below that the whole light
  // buffer is as cache-friendly as the tiles, and on the H100 tiles made `initial` slower at
  // 1k-100k lights and faster at 1M-3.4M (docs/performance.md).
  bool useLightTiles(uint32_t lightCount) const {
    if (lightTiles == LightTiles::Auto) return lightCount > lightTileCount * lightTileSize;
    return lightTiles == LightTiles::On;
  }

  bool temporal() const {
    return mode == DirectMode::Restir && (reuse == ReuseMode::Temporal || reuse == ReuseMode::Spatiotemporal);
  }
  bool spatial() const {
    return mode == DirectMode::Restir && (reuse == ReuseMode::Spatial || reuse == ReuseMode::Spatiotemporal);
  }
};

class DirectLightingPass {
 public:
  // `lighting`: the image the shade stage writes the direct lighting into (CompositePass).
  DirectLightingPass(const vk::Context& ctx, const render::GpuScene& scene, const GBufferPass& gbuffer,
                     const vk::Image& lighting);
  ~DirectLightingPass();

  // Records initial sampling, the enabled reuse stages and shading (each in a timer scope:
  // "initial", "temporal", "spatial", "shade"). The shade stage writes the lighting image.
  void record(VkCommandBuffer cmd, render::GpuTimer& timer, uint32_t frameIndex, const DirectLightingSettings& settings);
  void resetHistory() { m_historyValid = false; }

  const vk::Image& debugImage() const { return m_debug; }    // see kLightBindingDebug
  const vk::Image& directImage() const { return m_direct; }  // see kLightBindingDirect
  // The push constants these settings give (source distribution, MIS boost, ...; frame 0).
  shared::DirectLightingConstants constantsFor(const DirectLightingSettings& s) const { return constants(0, s); }
  // The factor on the source density in the MIS weights of shade.rgen: how many candidates a
  // final sample stands for (M initial candidates, x (1 + k x iterations) with spatial reuse,
  // x (1 + temporal cap) with temporal reuse). RIS and reuse make the sample's density far
  // better than the source's, so the source pdf alone would hand diffuse surfaces to the noisy
  // BRDF rays; any deterministic weights that sum to one keep the estimate unbiased.
  static float misLightBoost(const shared::DirectLightingConstants& c, const DirectLightingSettings& s);
  const scene::LightList& lights() const { return m_lights; }
  // The light and power alias-table buffers (kLightBindingLights / kLightBindingAlias), shared
  // with the path-tracing passes.
  const vk::Buffer& lightBuffer() const { return m_lightBuffer; }
  const vk::Buffer& aliasBuffer() const { return m_aliasBuffer; }

 private:
  shared::DirectLightingConstants constants(uint32_t frameIndex, const DirectLightingSettings& s) const;
  void barrier(VkCommandBuffer cmd) const;

  const vk::Context& m_ctx;
  const GBufferPass& m_gbuffer;
  const render::GpuScene& m_scene;
  scene::LightList m_lights;
  vk::Buffer m_lightBuffer;
  vk::Buffer m_aliasBuffer;
  vk::Buffer m_reservoirs;
  vk::Image m_debug;
  vk::Image m_direct;
  vk::DescriptorSet m_set;
  std::unique_ptr<vk::RayTracingPipeline> m_initial, m_shade, m_temporalVisibility, m_spatialVisibility;
  std::unique_ptr<vk::ComputePipeline> m_temporal, m_spatial, m_presample, m_boilingFilter;
  vk::Buffer m_tiles;
  uint32_t m_tileCapacity = 0;  // entries m_tiles holds
  bool m_historyValid = false;
  uint32_t m_historySlice = shared::kSliceTemporal0;
  uint32_t m_parity = 0;
  bool m_imagesInitialised = false;
};

}  // namespace restir::passes
