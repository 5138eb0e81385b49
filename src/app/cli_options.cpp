// Lighting and denoiser flags for the rendering subcommands.
#include "app/cli_options.h"

#include "passes/denoise/denoise_io.h"

namespace restir::app {
namespace {

template <typename E>
std::map<std::string, E> toMap(const EnumNames<E>& names) {
  return std::map<std::string, E>(names.begin(), names.end());
}

template <typename E>
std::string choices(const EnumNames<E>& names) {
  std::string s;
  for (const auto& [n, v] : names) s += (s.empty() ? "" : "|") + n;
  return s;
}

}  // namespace

void addIndirectOptions(CLI::App* cmd, RenderOptions& o, bool spp) {
  auto& g = o.indirect;
  cmd->add_option("--mode", o.renderMode,
                  "realtime (G-buffer, direct, indirect, composite) or reference (unbiased progressive path "
                  "tracer: --spp samples per pixel, --bounces, --lambert, --seed): " + choices(kRenderModes))
      ->transform(CLI::CheckedTransformer(toMap(kRenderModes), CLI::ignore_case))
      ->default_str(enumName(kRenderModes, o.renderMode));
  cmd->add_option("--indirect", g.enabled, "on|off: indirect lighting (paths of 2 or more reflections)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, bool>{{"on", true}, {"off", false}}))
      ->default_str("on");
  cmd->add_option("--bounces", g.bounces,
                  "Longest path in reflections, direct lighting included (1 = direct only; pbrt's maxdepth)")
      ->capture_default_str()->check(CLI::Range(1u, 64u));
  cmd->add_option("--indirect-candidates", g.candidates, "RIS light candidates of each indirect next-event estimate")
      ->capture_default_str()->check(CLI::Range(1u, 256u));
  cmd->add_option("--rr-start", g.rrStart,
                  "Russian roulette on the path throughput when continuing from this reflection on (>= 2)")
      ->capture_default_str()->check(CLI::Range(2u, 1000u));
  cmd->add_option("--clamp", g.clamp, "Clamp each indirect contribution's largest channel to this (0 = off)")
      ->capture_default_str()->check(CLI::Range(0.0f, 1e30f));
  cmd->add_option("--seed", o.seed, "Seed of the path tracers' random streams (same seed, same image)")
      ->capture_default_str();
  if (spp) {
    cmd->add_option("--spp", o.spp, "Reference mode: samples per pixel")
        ->capture_default_str()->check(CLI::Range(1u, 1u << 24));
  }
}

void addLightingOptions(CLI::App* cmd, RenderOptions& o) {
  auto& d = o.direct;
  cmd->add_option("--environment", o.environment,
                  "Constant environment radiance from every direction: one value (grey) or R,G,B; it lights "
                  "the scene (a light of its own) and is the background")
      ->delimiter(',')
      ->expected(1, 3)
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--direct", d.mode,
                  "Direct lighting: preview (no lighting), uniform / power (one light sample), ris (RIS, no "
                  "reuse), restir (RIS + reuse): " + choices(kDirectModes))
      ->transform(CLI::CheckedTransformer(toMap(kDirectModes), CLI::ignore_case))
      ->default_str(enumName(kDirectModes, d.mode));
  cmd->add_option("--reuse", d.reuse, "ReSTIR reuse: " + choices(kReuseModes))
      ->transform(CLI::CheckedTransformer(toMap(kReuseModes), CLI::ignore_case))
      ->default_str(enumName(kReuseModes, d.reuse));
  cmd->add_option("--light-source", d.source, "Candidate distribution of ris/restir: " + choices(kLightSources))
      ->transform(CLI::CheckedTransformer(toMap(kLightSources), CLI::ignore_case))
      ->default_str(enumName(kLightSources, d.source));
  cmd->add_option("--bias", d.bias,
                  "Reservoir combination (balance heuristic in temporal, pairwise MIS in spatial reuse): biased "
                  "(weights from unshadowed targets) or unbiased (with visibility, shadow rays per input, when "
                  "--visibility-reuse is on): " + choices(kBiasModes))
      ->transform(CLI::CheckedTransformer(toMap(kBiasModes), CLI::ignore_case))
      ->default_str(enumName(kBiasModes, d.bias));
  cmd->add_option("--candidates", d.candidates, "Initial RIS candidates per pixel (M)")
      ->capture_default_str()->check(CLI::Range(1u, 1024u));
  cmd->add_option("--visibility-reuse", d.visibilityReuse,
                  "on|off: shadow ray on the initial pick, occluded picks get W = 0 (restir only)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, bool>{{"on", true}, {"off", false}}))
      ->default_str("on");
  cmd->add_option("--temporal-cap", d.temporalCap, "History M is capped at this times the current M")
      ->capture_default_str()->check(CLI::Range(0.0f, 1e6f));
  cmd->add_option("--depth-threshold", d.depthThreshold, "Reuse: maximum relative depth difference (0.1 = 10 %)")
      ->capture_default_str()->check(CLI::Range(0.0f, 1e6f));
  cmd->add_option("--normal-threshold", d.normalThresholdDegrees, "Reuse: maximum normal difference (degrees)")
      ->capture_default_str()->check(CLI::Range(0.0f, 180.0f));
  cmd->add_option("--spatial-neighbors", d.spatialNeighbors, "Spatial reuse: neighbours per iteration (k)")
      ->capture_default_str()->check(CLI::Range(0u, shared::kMaxSpatialNeighbors));
  cmd->add_option("--spatial-radius", d.spatialRadius, "Spatial reuse: radius in pixels")
      ->capture_default_str()->check(CLI::Range(0.0f, 4096.0f));
  cmd->add_option("--spatial-iterations", d.spatialIterations, "Spatial reuse: iterations")
      ->capture_default_str()->check(CLI::Range(1u, 8u));
  cmd->add_flag("--spatial-feedback", d.spatialFeedback, "Feed the spatial output into next frame's temporal history");
  cmd->add_option("--spatial-pattern", d.neighborPattern,
                  "spiral|random: spatial neighbours on a per-pixel rotated golden-angle spiral, or independent points")
      ->transform(CLI::CheckedTransformer(std::map<std::string, passes::NeighborPattern>{
          {"spiral", passes::NeighborPattern::Spiral}, {"random", passes::NeighborPattern::Random}}))
      ->default_str(d.neighborPattern == passes::NeighborPattern::Spiral ? "spiral" : "random");
  cmd->add_option("--disocclusion-neighbors", d.disocclusionNeighbors,
                  "Spatial neighbours where temporal reuse found no history (0 = --spatial-neighbors)")
      ->capture_default_str()->check(CLI::Range(0u, shared::kMaxSpatialNeighbors));
  cmd->add_option("--material-threshold", d.materialThreshold,
                  "Reuse: maximum roughness, metalness or base-colour channel difference (>= 1: off)")
      ->capture_default_str()->check(CLI::Range(0.0f, 1.0f));
  cmd->add_option("--boiling-filter", d.boilingFilterStrength,
                  "Boiling filter strength on the temporal output, 0 (off) to 1; 0.2 drops reservoirs above 41x "
                  "their 16x16 group's mean")
      ->capture_default_str()->check(CLI::Range(0.0f, 1.0f));
  cmd->add_option("--neighbor-confidence", d.neighborConfidence,
                  "Spatial reuse: factor on each neighbour's confidence in the pairwise MIS weights (0.001-1)")
      ->capture_default_str()->check(CLI::Range(0.001f, 1.0f));
  cmd->add_option("--temporal-mis", d.temporalMis,
                  "balance|confidence: temporal weights in biased mode (balance heuristic of unshadowed targets, or 1/M)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, passes::TemporalMis>{
          {"balance", passes::TemporalMis::Balance}, {"confidence", passes::TemporalMis::Confidence}}))
      ->default_str(d.temporalMis == passes::TemporalMis::Balance ? "balance" : "confidence");
  cmd->add_option("--light-tiles", d.lightTiles,
                  "auto|on|off: presample candidates into light tiles each frame (coherent light reads; restir_io.h); "
                  "auto: only when the lights outnumber the tile entries")
      ->transform(CLI::CheckedTransformer(std::map<std::string, passes::LightTiles>{
          {"auto", passes::LightTiles::Auto}, {"on", passes::LightTiles::On}, {"off", passes::LightTiles::Off}}))
      ->default_str("auto");
  cmd->add_option("--light-tile-count", d.lightTileCount, "Light tiles per frame")
      ->capture_default_str()->check(CLI::Range(1u, 1024u));
  cmd->add_option("--light-tile-size", d.lightTileSize, "Lights per tile (count x size <= 131072)")
      ->capture_default_str()->check(CLI::Range(1u, 131072u));
  cmd->add_flag("--lambert", d.lambertOnly, "Diffuse lobe only (analytic comparisons with Lambertian references)");
  cmd->add_flag("--accumulate", o.accumulate,
                "Accumulate frames: a running mean while camera and scene are still, reprojected exponential "
                "accumulation (--history-weight) while they move");
  cmd->add_option("--history-weight", o.historyWeight,
                  "--accumulate while moving: weight of the reprojected history (0 = restart every frame; "
                  "a frame's weight settles at 1 - w)")
      ->capture_default_str()->check(CLI::Range(0.0f, 0.99f));
}

void addDenoiseOptions(CLI::App* cmd, RenderOptions& o) {
  auto& d = o.denoise;
  cmd->add_option("--denoise", d.mode,
                  "Denoiser of the lighting before composite: none, bilateral (joint bilateral), svgf "
                  "(spatiotemporal variance-guided filtering): " + choices(kDenoiseModes))
      ->transform(CLI::CheckedTransformer(toMap(kDenoiseModes), CLI::ignore_case))
      ->default_str(enumName(kDenoiseModes, d.mode));
  auto& b = d.bilateral;
  cmd->add_option("--bilateral-radius", b.radius, "Bilateral: window half-width in pixels ((2r+1)^2 taps)")
      ->capture_default_str()->check(CLI::Range(0u, shared::kBilateralMaxRadius));
  cmd->add_option("--bilateral-sigma-spatial", b.sigmaSpatial, "Bilateral: Gaussian sigma of the pixel distance (pixels)")
      ->capture_default_str()->check(CLI::Range(0.0f, 1e3f));
  cmd->add_option("--bilateral-sigma-position", b.sigmaPosition,
                  "Bilateral: Gaussian sigma of the world-space distance, relative to the pixel's linear depth "
                  "(0.02 = 2 % of the depth)")
      ->capture_default_str()->check(CLI::Range(0.0f, 1e3f));
  cmd->add_option("--bilateral-normal-power", b.normalPower, "Bilateral: exponent of max(0, n.nq); 0 ignores normals")
      ->capture_default_str()->check(CLI::Range(0.0f, 1e4f));
  auto& s = d.svgf;
  cmd->add_option("--svgf-alpha", s.temporalAlpha, "SVGF: temporal blend factor of colour (Eq. 1)")
      ->capture_default_str()->check(CLI::Range(0.0f, 1.0f));
  cmd->add_option("--svgf-moments-alpha", s.momentsAlpha, "SVGF: temporal blend factor of the luminance moments")
      ->capture_default_str()->check(CLI::Range(0.0f, 1.0f));
  cmd->add_option("--svgf-iterations", s.iterations, "SVGF: a-trous levels (step 2^i)")
      ->capture_default_str()->check(CLI::Range(1u, shared::kSvgfMaxIterations));
  cmd->add_option("--svgf-sigma-luminance", s.sigmaLuminance, "SVGF: sigma_l of the luminance edge-stopping (Eq. 5)")
      ->capture_default_str()->check(CLI::Range(0.0f, 1e4f));
  cmd->add_option("--svgf-normal-power", s.normalPower, "SVGF: sigma_n, exponent of the normal edge-stopping (Eq. 4)")
      ->capture_default_str()->check(CLI::Range(0.0f, 1e4f));
  cmd->add_option("--svgf-sigma-depth", s.sigmaDepth, "SVGF: sigma_z of the depth edge-stopping (Eq. 3)")
      ->capture_default_str()->check(CLI::Range(0.0f, 1e4f));
}

}  // namespace restir::app
