// ReSTIR direct-lighting settings (RendererSettings::direct): every field declared once in
// visit() with its flag name, help, unit and range (core/settings.h).
#pragma once

#include <algorithm>
#include <cstdint>

#include "core/settings.h"
#include "passes/restir/restir_io.h"
#include "shared/rng.h"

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
enum class NeighborPattern { Random, Spiral };   // restir_io.h kNeighborPattern*
enum class TemporalMis { Confidence, Balance };  // restir_io.h kTemporalMis*

inline constexpr settings::Choice<DirectMode> kDirectModeChoices[] = {{"preview", DirectMode::Preview},
                                                                       {"uniform", DirectMode::Uniform},
                                                                       {"power", DirectMode::Power},
                                                                       {"ris", DirectMode::Ris},
                                                                       {"restir", DirectMode::Restir}};
inline constexpr settings::Choice<ReuseMode> kReuseModeChoices[] = {{"none", ReuseMode::None},
                                                                     {"temporal", ReuseMode::Temporal},
                                                                     {"spatial", ReuseMode::Spatial},
                                                                     {"spatiotemporal", ReuseMode::Spatiotemporal}};
inline constexpr settings::Choice<LightSource> kLightSourceChoices[] = {{"uniform", LightSource::Uniform},
                                                                         {"power", LightSource::Power}};
inline constexpr settings::Choice<BiasMode> kBiasModeChoices[] = {{"biased", BiasMode::Biased},
                                                                   {"unbiased", BiasMode::Unbiased}};
inline constexpr settings::Choice<LightTiles> kLightTilesChoices[] = {
    {"auto", LightTiles::Auto}, {"on", LightTiles::On}, {"off", LightTiles::Off}};
inline constexpr settings::Choice<NeighborPattern> kNeighborPatternChoices[] = {
    {"spiral", NeighborPattern::Spiral}, {"random", NeighborPattern::Random}};
inline constexpr settings::Choice<TemporalMis> kTemporalMisChoices[] = {{"balance", TemporalMis::Balance},
                                                                         {"confidence", TemporalMis::Confidence}};

struct DirectLightingSettings {
  DirectMode mode = DirectMode::Restir;
  ReuseMode reuse = ReuseMode::Spatiotemporal;
  LightSource source = LightSource::Power;  // candidate distribution of ris / restir
  BiasMode bias = BiasMode::Biased;
  uint32_t candidates = 32;                 // M of initial sampling
  bool visibilityReuse = true;              // shadow ray on the initial pick (restir only)
  // Final-visibility reuse (RTXDI): shade skips its shadow ray where the final sample's
  // visibility is known from this frame's initial ray or a shadow ray of the last
  // finalVisibilityMaxAge frames (shared/reservoir.h). Biased mode only: an approximation where
  // shadows move.
  bool finalVisibilityReuse = false;
  uint32_t finalVisibilityMaxAge = 3;       // frames, at most shared::kVisibilityMaxAge
  float temporalCap = 20.0f;                // history M <= temporalCap x current M
  // Previous-frame pixels tried around the reprojected one when it fails the similarity tests
  // (RTXDI's temporal search); 0 = none (docs/quality.md, "The moving-camera error at 1M lights").
  uint32_t temporalSearch = 0;
  float depthThreshold = 0.1f;              // relative depth difference for reuse (0.1 = 10 %)
  float normalThresholdDegrees = 25.0f;     // normal difference for reuse
  uint32_t spatialNeighbors = 5;            // k, at most kMaxSpatialNeighbors
  // Radius of the neighbour disk in pixels; 0 = scaled with the image (spatialRadiusPixels).
  float spatialRadius = 0.0f;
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
  bool lambertOnly = false;                 // diffuse lobe only, in target and shading (indirect paths too)
  LightTiles lightTiles = LightTiles::Auto;  // presample candidates into light tiles (restir_io.h)
  uint32_t lightTileCount = 128;            // tiles per frame
  uint32_t lightTileSize = 1024;            // lights per tile

  bool operator==(const DirectLightingSettings&) const = default;

  template <typename V>
  void visit(V& v) {
    using settings::Range;
    v(mode, {"direct", "Direct lighting: preview (no lighting), uniform / power (one light sample), ris (RIS, no "
                       "reuse), restir (RIS + reuse)"},
      settings::Choices<DirectMode>(kDirectModeChoices));
    v(reuse, {"reuse", "ReSTIR reuse"}, settings::Choices<ReuseMode>(kReuseModeChoices));
    v(source, {"light-source", "Candidate distribution of ris/restir"}, settings::Choices<LightSource>(kLightSourceChoices));
    v(bias, {"bias", "Reservoir combination (balance heuristic in temporal, pairwise MIS in spatial reuse): biased "
                     "(weights from unshadowed targets) or unbiased (with visibility, shadow rays per input, when "
                     "--visibility-reuse is on)"},
      settings::Choices<BiasMode>(kBiasModeChoices));
    v(candidates, {"candidates", "Initial RIS candidates per pixel (M)"}, Range<uint32_t>{1, 1024});
    v(visibilityReuse, {"visibility-reuse", "Shadow ray on the initial pick, occluded picks get W = 0 (restir only)"});
    v(finalVisibilityReuse, {"final-visibility-reuse", "Shade reuses the final sample's visibility when the initial "
                                                       "ray or a recent frame's shadow ray found it (biased mode only)"});
    v(finalVisibilityMaxAge, {"final-visibility-age", "Final-visibility reuse: oldest visibility reused", "frames"},
      Range<uint32_t>{0, 3});
    v(temporalCap, {"temporal-cap", "History M is capped at this times the current M", "x M"}, Range<float>{0.0f, 1e6f});
    v(temporalSearch, {"temporal-search", "Temporal reuse: other previous-frame pixels tried within 2 px when the "
                                          "reprojected one fails the similarity tests (0 = none)"},
      Range<uint32_t>{0, shared::kMaxTemporalSearch});
    v(depthThreshold, {"depth-threshold", "Reuse: maximum relative depth difference (0.1 = 10 %)"},
      Range<float>{0.0f, 1e6f});
    v(normalThresholdDegrees, {"normal-threshold", "Reuse: maximum normal difference", "degrees"},
      Range<float>{0.0f, 180.0f});
    v(spatialNeighbors, {"spatial-neighbors", "Spatial reuse: neighbours per iteration (k)"},
      Range<uint32_t>{0, shared::kMaxSpatialNeighbors});
    v(spatialRadius, {"spatial-radius", "Spatial reuse: radius of the neighbour disk; 0 = 4 px at 1920 px wide, "
                                        "scaled with the image width, at least 2 px",
                      "px"},
      Range<float>{0.0f, 4096.0f});
    v(spatialIterations, {"spatial-iterations", "Spatial reuse: iterations"}, Range<uint32_t>{1, kMaxSpatialIterations});
    v(spatialFeedback, {"spatial-feedback", "Feed the spatial output into next frame's temporal history"});
    v(neighborPattern, {"spatial-pattern", "Spatial neighbours on a per-pixel rotated golden-angle spiral, or "
                                           "independent points"},
      settings::Choices<NeighborPattern>(kNeighborPatternChoices));
    v(disocclusionNeighbors, {"disocclusion-neighbors", "Spatial neighbours where temporal reuse found no history "
                                                        "(0 = --spatial-neighbors)"},
      Range<uint32_t>{0, shared::kMaxSpatialNeighbors});
    v(materialThreshold, {"material-threshold", "Reuse: maximum roughness, metalness or base-colour channel "
                                                "difference (>= 1: off)"},
      Range<float>{0.0f, 1.0f});
    v(boilingFilterStrength, {"boiling-filter", "Boiling filter strength on the temporal output, 0 (off) to 1; 0.2 "
                                                "drops reservoirs above 41x their 16x16 group's mean"},
      Range<float>{0.0f, 1.0f});
    v(neighborConfidence, {"neighbor-confidence", "Spatial reuse: factor on each neighbour's confidence in the "
                                                  "pairwise MIS weights"},
      Range<float>{0.001f, 1.0f});
    v(temporalMis, {"temporal-mis", "Temporal weights in biased mode: balance heuristic of unshadowed targets, or "
                                    "confidence (1/M)"},
      settings::Choices<TemporalMis>(kTemporalMisChoices));
    v(lambertOnly, {"lambert", "Diffuse lobe only, in direct and indirect lighting (analytic comparisons with "
                               "Lambertian references)"});
    v(lightTiles, {"light-tiles", "Presample candidates into light tiles each frame (coherent light reads; "
                                  "restir_io.h); auto: only when the lights outnumber the tile entries"},
      settings::Choices<LightTiles>(kLightTilesChoices));
    v(lightTileCount, {"light-tile-count", "Light tiles per frame (count x size <= 131072)"}, Range<uint32_t>{1, 1024});
    v(lightTileSize, {"light-tile-size", "Lights per tile (count x size <= 131072)"}, Range<uint32_t>{1, 131072});
  }

  static constexpr uint32_t kMaxSpatialIterations = 8;
  static_assert(kMaxSpatialIterations <= shared::kMaxSeedSpatialIterations &&
                    shared::kSeedSpatial0 + shared::kMaxSeedSpatialIterations <= shared::kSeedPresample,
                "every spatial iteration needs a random stream of its own (shared/rng.h)");

  // Auto presamples only when the lights outnumber the tile entries: below that the whole light
  // buffer is as cache-friendly as the tiles, and on the H100 tiles made `initial` slower at
  // 1k-100k lights and faster at 1M-3.4M (docs/performance.md).
  bool useLightTiles(uint32_t lightCount) const {
    if (lightTiles == LightTiles::Auto) return lightCount > lightTileCount * lightTileSize;
    return lightTiles == LightTiles::On;
  }

  // The disk the neighbours come from, in pixels of a `width`-wide image. The default keeps it
  // the same part of the image at every resolution: 4 px at 1920 (0.21 % of the width), 2 px
  // (the floor) at 960 and below. In the 1080p quality benchmark (docs/quality.md, 2026-12-22)
  // the error falls from 32 to 16, 8 and 4 px on all five scenes, still and moving camera
  // (32 px, RTXDI's and the paper's 1080p radius: 33 % more still error on many-lights 10k than
  // 4 px); 3 px is even with 4, and 2 px triples small-lights' moving-camera error. A closer
  // neighbour's target is more like the pixel's own. A fixed 32 px is an eighth of a 256 px
  // image, and there neighbours whose lighting differs from the pixel's raised the error above
  // temporal reuse alone (docs/restir.md).
  static constexpr float kReferenceRadius = 4.0f, kReferenceWidth = 1920.0f, kMinAutoRadius = 2.0f;
  float spatialRadiusPixels(uint32_t width) const {
    if (spatialRadius > 0.0f) return spatialRadius;
    return std::max(kMinAutoRadius, kReferenceRadius * float(width) / kReferenceWidth);
  }

  bool temporal() const {
    return mode == DirectMode::Restir && (reuse == ReuseMode::Temporal || reuse == ReuseMode::Spatiotemporal);
  }
  bool spatial() const {
    return mode == DirectMode::Restir && (reuse == ReuseMode::Spatial || reuse == ReuseMode::Spatiotemporal);
  }
  // The candidate source distribution (kSource*): uniform mode draws uniformly, power mode and
  // `source` power by power when some light has power.
  uint32_t sourceDistribution(bool powerAvailable) const {
    if (mode == DirectMode::Uniform) return shared::kSourceUniform;
    const bool power = mode == DirectMode::Power || source == LightSource::Power;
    return power && powerAvailable ? shared::kSourcePower : shared::kSourceUniform;
  }
  // The candidates one pixel's initial RIS draws (the light-sampling modes draw one).
  uint32_t effectiveCandidates() const {
    return mode == DirectMode::Uniform || mode == DirectMode::Power ? 1u : std::max(1u, candidates);
  }
  // The factor on the source density in the MIS weights of shade.rgen and of the indirect pass's
  // first bounce: how many candidates a final sample stands for (M initial candidates,
  // x (1 + k x iterations) with spatial reuse, x (1 + temporal cap) with temporal reuse). RIS and
  // reuse make the sample's density far better than the source's, so the source pdf alone would
  // hand diffuse surfaces to the noisy BRDF rays; any deterministic weights that sum to one keep
  // the estimate unbiased.
  float misLightBoost() const {
    float boost = float(effectiveCandidates());
    if (spatial()) boost *= 1.0f + float(spatialNeighbors * std::max(1u, spatialIterations));
    if (temporal()) boost *= 1.0f + temporalCap;
    return boost;
  }
};

}  // namespace restir::passes
