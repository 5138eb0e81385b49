// ReSTIR GI settings (RendererSettings::restirGi), declared once in visit() (core/settings.h).
// They apply while --indirect restir-gi; the path lengths, roulette and clamp are the indirect
// group's (IndirectSettings), shared with the path tracer.
#pragma once

#include <algorithm>
#include <cstdint>

#include "core/settings.h"
#include "passes/restir/direct_lighting_settings.h"
#include "passes/restir_gi/restir_gi_io.h"

namespace restir::passes {

struct RestirGiSettings {
  ReuseMode reuse = ReuseMode::Spatiotemporal;
  BiasMode bias = BiasMode::Biased;  // the unbiased mode's error for half its time at 1080p (docs/quality.md)
  float temporalCap = 20.0f;             // history M <= temporalCap x current M
  float depthThreshold = 0.1f;           // relative depth difference for reuse (0.1 = 10 %)
  float normalThresholdDegrees = 25.0f;  // normal difference for reuse
  uint32_t spatialNeighbors = 5;         // k, at most kGiMaxSpatialNeighbors
  uint32_t disocclusionNeighbors = 0;    // k where temporal reuse found no history (0: spatialNeighbors)
  float spatialRadius = 0.0f;            // pixels; 0 = scaled with the image (spatialRadiusPixels)
  float minDistance = 0.005f;            // shortest reconnection, as a fraction of the scene's bounding-box diagonal
  float grazingDegrees = 85.0f;          // reconnections whose angle to n_s exceeds this are rejected
  float maxJacobian = 10.0f;             // shifts with |J| outside [1 / this, this] are rejected
  float minReuseRoughness = 0.25f;       // smoother receivers (specular lobe on) keep their own path sample
  // Boiling filter on the temporal output (RTXDI's, on GI reservoirs), biased mode only: (0, 1];
  // a reservoir whose pHat W exceeds 10 / strength - 9 times its 16 x 16 group's mean is emptied;
  // 0 = off. 0.1 (multiplier 91): CornellBox's one-frame error at 1080p falls 1.9 x for 0.3 % of
  // the indirect light; RTXDI's 0.2 gives 3.5 x for 1.2 %, and 3 % at 48 x 36 (docs/quality.md,
  // "The GI boiling filter").
  float boilingFilterStrength = 0.1f;

  bool operator==(const RestirGiSettings&) const = default;

  // The disk the neighbours come from, in pixels of a `width`-wide image: by default the same
  // part of the image at every resolution, 30 px at 1920 (Ouyang 2021's value at 1080p), as
  // direct lighting's radius scales (DirectLightingSettings::spatialRadiusPixels). A fixed 30 px
  // is 12 % of a 256 px image (docs/restir.md, "Spatial reuse", measures both at 256 x 144).
  static constexpr float kReferenceRadius = 30.0f, kReferenceWidth = 1920.0f, kMinAutoRadius = 2.0f;
  float spatialRadiusPixels(uint32_t width) const {
    if (spatialRadius > 0.0f) return spatialRadius;
    return std::max(kMinAutoRadius, kReferenceRadius * float(width) / kReferenceWidth);
  }

  bool temporal() const { return reuse == ReuseMode::Temporal || reuse == ReuseMode::Spatiotemporal; }
  bool spatial() const { return reuse == ReuseMode::Spatial || reuse == ReuseMode::Spatiotemporal; }

  template <typename V>
  void visit(V& v) {
    using settings::Range;
    v(reuse, {"gi-reuse", "ReSTIR GI reuse of the first-bounce samples"}, settings::Choices<ReuseMode>(kReuseModeChoices));
    v(bias, {"gi-bias", "ReSTIR GI reuse (balance heuristic in temporal, pairwise MIS in spatial reuse): biased "
                        "(targets without visibility, no rays) or unbiased (a visibility ray per target)"},
      settings::Choices<BiasMode>(kBiasModeChoices));
    v(temporalCap, {"gi-temporal-cap", "ReSTIR GI: history M is capped at this times the current M", "x M"},
      Range<float>{0.0f, 1e6f});
    v(depthThreshold, {"gi-depth-threshold", "ReSTIR GI reuse: maximum relative depth difference (0.1 = 10 %)"},
      Range<float>{0.0f, 1e6f});
    v(normalThresholdDegrees, {"gi-normal-threshold", "ReSTIR GI reuse: maximum normal difference", "degrees"},
      Range<float>{0.0f, 180.0f});
    v(spatialNeighbors, {"gi-spatial-neighbors", "ReSTIR GI spatial reuse: neighbours (k)"},
      Range<uint32_t>{0, shared::kGiMaxSpatialNeighbors});
    v(disocclusionNeighbors, {"gi-disocclusion-neighbors", "ReSTIR GI spatial reuse: neighbours where temporal "
                                                           "reuse found no history (0 = --gi-spatial-neighbors)"},
      Range<uint32_t>{0, shared::kGiMaxSpatialNeighbors});
    v(spatialRadius, {"gi-spatial-radius", "ReSTIR GI spatial reuse: radius of the neighbour disk; 0 = 30 px at 1920 "
                                           "px wide, scaled with the width (at least 2 px)", "px"},
      Range<float>{0.0f, 4096.0f});
    v(minDistance, {"gi-min-distance", "ReSTIR GI: reject reconnections shorter than this fraction of the scene's "
                                       "bounding-box diagonal"},
      Range<float>{0.0f, 1.0f});
    v(grazingDegrees, {"gi-grazing-angle", "ReSTIR GI: reject reconnections more than this far from the sample "
                                           "point's normal", "degrees"},
      Range<float>{0.0f, 90.0f});
    v(maxJacobian, {"gi-max-jacobian", "ReSTIR GI: reject shifts whose Jacobian is above this or below its inverse"},
      Range<float>{1.0f, 1e30f});
    v(minReuseRoughness, {"gi-min-roughness", "ReSTIR GI: receivers smoother than this perceptual roughness keep "
                                              "their own path sample (no reuse; ignored with --lambert)"},
      Range<float>{0.0f, 1.0f});
    v(boilingFilterStrength, {"gi-boiling-filter", "ReSTIR GI, biased mode: boiling filter strength on the temporal "
                                                   "output, 0 (off) to 1: reservoirs above 10 / strength - 9 times their "
                                                   "16 x 16 group's mean weight are emptied (the unbiased mode runs none)"},
      Range<float>{0.0f, 1.0f});
  }
};

}  // namespace restir::passes
